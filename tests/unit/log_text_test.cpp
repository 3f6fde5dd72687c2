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
