// The log tokens of the AVR images (core/log_token.hpp) back to their text (avr/log_text.hpp):
// the expander a simavr node's UART goes through, against a made-up .alley_log section and
// against the robot image's own.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "avr/firmware.hpp"
#include "avr/log_text.hpp"
#include "core/log_token.hpp"

extern "C" {
#include <sim_elf.h>
}

namespace {

std::vector<uint8_t> section(const std::string& nul_separated) { return {nul_separated.begin(), nul_separated.end()}; }

std::string token(uint16_t offset) {
    return {char(core::log_token::kEscape), char(core::log_token::high(offset)), char(core::log_token::low(offset))};
}

// What comes out of the expander for `bytes` (each byte at time = its index), with the time
// of each byte out.
std::pair<std::string, std::vector<uint64_t>> expand(const std::shared_ptr<const sim::LogText>& text,
                                                     const std::string& bytes) {
    sim::LogExpander x(text);
    std::pair<std::string, std::vector<uint64_t>> out;
    uint64_t t = 0;
    for (char c : bytes)
        x.feed(uint8_t(c), t++, [&](uint8_t b, uint64_t at) {
            out.first.push_back(char(b));
            out.second.push_back(at);
        });
    return out;
}

const auto kText = std::make_shared<const sim::LogText>(section(std::string("slot \0sync \0 corr=\0", 19)));
// A format line's string at offset 0, a plain one at 10.
const auto kFormats = std::make_shared<const sim::LogText>(section(std::string("o={} s={}\0hb \0", 14)));

std::string number(uint32_t magnitude, bool negative) {
    uint8_t t[core::log_token::kMaxNumberToken];
    const uint8_t n = core::log_token::encode_number(magnitude, negative, t);
    return std::string(reinterpret_cast<const char*>(t), n);
}

}  // namespace

TEST(LogToken, BytesCarryNoControlCharacterAndRoundTrip) {
    for (uint32_t off = 0; off <= core::log_token::kMaxOffset; ++off) {
        const uint8_t hi = core::log_token::high(uint16_t(off)), lo = core::log_token::low(uint16_t(off));
        ASSERT_GE(hi, 0x80);
        ASSERT_GE(lo, 0x80);
        ASSERT_EQ(core::log_token::offset(hi, lo), off);
    }
}

TEST(LogText, StringsByTheirOffset) {
    EXPECT_EQ(kText->size(), 3u);
    ASSERT_NE(kText->at(6), nullptr);
    EXPECT_EQ(*kText->at(6), "sync ");
    EXPECT_EQ(kText->at(1), nullptr);   // inside a string: not a token of this image
}

TEST(LogExpander, TokensBecomeTheirTextNumbersPassThrough) {
    const auto [out, at] = expand(kText, token(0) + "12" + token(12) + "-8us\n");
    EXPECT_EQ(out, "slot 12 corr=-8us\n");
    // A token's text is stamped with the time of its first byte (the escape).
    EXPECT_EQ(at[0], 0u);
    EXPECT_EQ(at[4], 0u);
    EXPECT_EQ(at[5], 3u);   // '1'
    EXPECT_EQ(at[7], 5u);   // ' corr=' began at byte 5
}

TEST(LogExpander, AnUnknownTokenIsSaid) {
    EXPECT_EQ(expand(kText, token(1) + "\n").first, "<log token 0x0001?>\n");
}

TEST(LogExpander, ACutTokenGivesItsBytesAsTheyCame) {
    const std::string cut = std::string(1, char(core::log_token::kEscape)) + char(0x80);
    EXPECT_EQ(expand(kText, cut + "ok\n").first, cut + "ok\n");
}

TEST(LogExpander, WithoutLogTextEveryBytePassesThrough) {   // a foreign image, a HEX without its ELF
    const std::string raw = token(0) + "12\n";
    EXPECT_EQ(expand(nullptr, raw).first, raw);
}

TEST(LogExpander, TheRobotImageHasItsLogTextAndItsHexFindsIt) {
    const std::string dir = ALLEY_FIRMWARE_DIR;
    const auto elf = sim::Firmware::load(dir + "/alley-robot.elf");
    ASSERT_TRUE(elf->log_text);
    EXPECT_GT(elf->log_text->size(), 100u);
    const auto hex = sim::Firmware::load(dir + "/alley-robot.hex");   // X.elf beside X.hex
    ASSERT_TRUE(hex->log_text);
    EXPECT_EQ(hex->log_text->size(), elf->log_text->size());
    // Another image's ELF is not taken for this flash: its text would be the wrong one.
    const auto* robot = static_cast<const elf_firmware_t*>(elf->elf.get());
    const std::vector<uint8_t> flash(robot->flash, robot->flash + robot->flashsize);
    EXPECT_EQ(sim::Firmware::log_text_if_same(dir + "/alley-beacon.elf", flash), nullptr);
    EXPECT_NE(sim::Firmware::log_text_if_same(dir + "/alley-robot.elf", flash), nullptr);
}

TEST(LogToken, NumbersCarryNoControlCharacterButTheirEscapeAndRoundTrip) {
    const uint32_t edges[] = {0u, 1u, 127u, 128u, 16383u, 16384u, 2097151u, 2097152u, 268435455u, 268435456u, 4294967295u};
    for (uint32_t m : edges) {
        for (bool negative : {false, true}) {
            const std::string t = number(m, negative);
            ASSERT_TRUE(core::log_token::is_number_escape(uint8_t(t[0]))) << m;
            ASSERT_EQ(t.size(), 1u + core::log_token::number_bytes(uint8_t(t[0]))) << m;
            for (size_t i = 1; i < t.size(); ++i) ASSERT_GE(uint8_t(t[i]), 0x80) << m;
            const std::string want = (negative ? "-" : "") + std::to_string(m);
            EXPECT_EQ(expand(kFormats, token(0) + t + number(1, false) + "\n").first, "o=" + want + " s=1\n") << m;
        }
    }
    EXPECT_EQ(number(127, false).size(), 2u);   // most numbers of a line: two bytes
    EXPECT_FALSE(core::log_token::is_number_escape('\n'));
    EXPECT_FALSE(core::log_token::is_number_escape(core::log_token::kEscape));
}

TEST(LogExpander, AFormatLineTakesItsNumbersInOrder) {
    const auto [out, at] = expand(kFormats, token(0) + number(6, false) + number(45, true) + "\n");
    EXPECT_EQ(out, "o=6 s=-45\n");
    EXPECT_EQ(at[0], 0u);   // the format's text at its token's first byte
    EXPECT_EQ(at[2], 3u);   // '6': its number token began at byte 3
    // A number outside a format is its digits; a format cut short keeps its placeholders.
    EXPECT_EQ(expand(kFormats, token(10) + number(17, false) + "\n").first, "hb 17\n");
    EXPECT_EQ(expand(kFormats, token(0) + number(6, false) + "\n").first, "o=6 s={}\n");
    EXPECT_EQ(expand(kFormats, token(0) + token(10) + "\n").first, "o={} s={}hb \n");
    // A number token cut short (a reset mid-line) gives its bytes as they came.
    const std::string cut = number(300, false).substr(0, 2);
    EXPECT_EQ(expand(kFormats, token(10) + cut + "ok\n").first, "hb " + cut + "ok\n");
}
