// The EEPROM image generator against the firmware's own reader.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "eeprom_image.hpp"
#include "image/intel_hex.hpp"

using eeprom::ConfigInput;

namespace {
ConfigInput input(const std::string& id) {
    ConfigInput in;
    in.id = id;
    return in;
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }
}  // namespace

TEST(EepromImage, EveryFieldRoundTripsThroughDecodeConfig) {
    const char* levels[] = {"RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"};
    for (unsigned l = 0; l < 5; ++l) {
        ConfigInput in = input(std::to_string(100 + l));
        in.group = l % 2 ? "W" : "e";
        in.role = l == 4 ? "beacon" : "robot";
        in.channel = std::to_string(11 + 3 * l);
        in.pan = l == 2 ? "4660" : "0xBEEF";
        in.level = levels[l];
        in.tx_power = std::to_string(l * 7);
        const core::NodeConfig cfg = eeprom::parse_config(in);
        const eeprom::Decoded d = eeprom::decode_image(ihex::parse(eeprom::to_intel_hex(cfg)));
        ASSERT_EQ(d.status, core::ConfigStatus::Ok);
        EXPECT_EQ(d.config.node_id, 100 + l);
        EXPECT_EQ(d.config.group, l % 2 ? game::Group::kWest : game::Group::kEast);
        EXPECT_EQ(d.config.role, l == 4 ? core::Role::Beacon : core::Role::Robot);
        EXPECT_EQ(d.config.channel, 11 + 3 * l);
        EXPECT_EQ(d.config.pan_id, l == 2 ? 4660 : 0xBEEF);
        EXPECT_EQ(unsigned(d.config.level), l);
        EXPECT_EQ(d.config.tx_power, l * 7);
    }
}

TEST(EepromImage, HexHoldsOnlyTheBlockAtItsAddress) {
    const ihex::Image img = ihex::parse(eeprom::to_intel_hex(eeprom::parse_config(input("3"))));
    ASSERT_EQ(img.size(), core::kConfigSize);
    EXPECT_EQ(img.begin()->first, core::kConfigAddress);
    EXPECT_EQ(img.begin()->second, core::kConfigMagic);
}

TEST(EepromImage, RawImageStartsAtZeroErased) {
    const auto raw = eeprom::to_raw(eeprom::parse_config(input("9")));
    ASSERT_EQ(raw.size(), core::kConfigAddress + core::kConfigSize);
    for (unsigned i = 0; i < core::kConfigAddress; ++i) EXPECT_EQ(raw[i], 0xFF);
    const auto d = eeprom::decode_raw(raw);
    EXPECT_EQ(d.status, core::ConfigStatus::Ok);
    EXPECT_EQ(d.config.node_id, 9);
}

TEST(EepromImage, FilesOfBothFormatsDecode) {
    const core::NodeConfig cfg = eeprom::parse_config(input("42"));
    const std::string hex = temp_path("cfg.hex"), bin = temp_path("cfg.bin");
    std::ofstream(hex) << eeprom::to_intel_hex(cfg);
    const auto raw = eeprom::to_raw(cfg);
    std::ofstream(bin, std::ios::binary).write(reinterpret_cast<const char*>(raw.data()), std::streamsize(raw.size()));
    EXPECT_EQ(eeprom::decode_file(hex).config.node_id, 42);
    EXPECT_EQ(eeprom::decode_file(bin).config.node_id, 42);
}

TEST(EepromImage, CorruptedByteIsCaughtByTheFirmwareCrc) {
    auto raw = eeprom::to_raw(eeprom::parse_config(input("5")));
    raw[core::kConfigAddress + 2] ^= 0x01;  // node id
    const auto d = eeprom::decode_raw(raw);
    EXPECT_EQ(d.status, core::ConfigStatus::BadCrc);
    EXPECT_EQ(d.config.node_id, core::kUnconfiguredId);  // safe default
}

TEST(EepromImage, MissingBlockReadsBlank) {
    EXPECT_EQ(eeprom::decode_image({}).status, core::ConfigStatus::Blank);
}

TEST(EepromImage, InvalidInputIsRejectedWithTheFieldNamed) {
    auto rejects = [](ConfigInput in, const std::string& words) {
        try {
            eeprom::parse_config(in);
            ADD_FAILURE() << "accepted: " << words;
        } catch (const eeprom::InputError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    rejects(input(""), "node id is missing");
    rejects(input("0"), "node id '0'");
    rejects(input("65533"), "node id '65533'");
    rejects(input("3x"), "node id '3x'");
    rejects(input("-1"), "node id '-1'");
    ConfigInput g = input("1");
    g.group = "N";
    rejects(g, "group 'N'");
    ConfigInput r = input("1");
    r.role = "referee";
    rejects(r, "role 'referee'");
    for (const char* ch : {"10", "27", "", "eleven"}) {
        ConfigInput c = input("1");
        c.channel = ch;
        rejects(c, "radio channel");
    }
    ConfigInput p = input("1");
    p.pan = "0xFFFF";
    rejects(p, "PAN id '0xFFFF'");
    ConfigInput l = input("1");
    l.level = "ALL";
    rejects(l, "information level 'ALL'");
    ConfigInput t = input("1");
    t.tx_power = "32";
    rejects(t, "TX power '32'");
}

TEST(IntelHex, MalformedFilesAreErrorsNamingTheLine) {
    auto fails = [](const std::string& text, const std::string& words) {
        try {
            ihex::parse(text);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const ihex::Error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    fails(":10002000A101030000001A021EA11F0000003641BB\n:00000001FF\n", "line 1: checksum");
    fails(":10002000A101030000001A021EA11F0000003641BA\n", "no end-of-file");
    fails("hello\n:00000001FF\n", "line 1: does not start");
    fails(":0100000\n:00000001FF\n", "line 1");
    fails(":03000000AABB98\n:00000001FF\n", "byte count");
}

TEST(IntelHex, FormatAndParseAgreeAcross64KiB) {
    ihex::Image img;
    for (uint32_t a = 0xFFF0; a < 0x10010; ++a) img[a] = uint8_t(a * 7);
    img[0x1FFFF] = 0x55;
    EXPECT_EQ(ihex::parse(ihex::format(img)), img);
}
