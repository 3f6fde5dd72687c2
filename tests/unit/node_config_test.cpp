#include <gtest/gtest.h>

#include <cstring>

#include "core/crc16.hpp"
#include "core/node_config.hpp"

using namespace core;

namespace {
NodeConfig sample() {
    NodeConfig c = default_config(Role::Robot);
    c.node_id = 3;
    c.group = game::Group::kWest;
    c.channel = 15;
    c.level = InfoLevel::State;
    c.pan_id = 0x1234;
    c.tx_power = 7;
    return c;
}
}  // namespace

TEST(Crc16, CheckValue) {
    const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    EXPECT_EQ(crc16_ccitt(msg, sizeof msg), 0x29B1);  // CRC-16/CCITT-FALSE catalogue check
}

TEST(Crc16, ByteAtATimeIsTheBitwiseCrcForEveryStateAndByte) {
    // The polynomial 0x1021 shifted in a bit at a time, as the CRC is defined.
    const auto bitwise = [](uint16_t crc, uint8_t byte) {
        crc = uint16_t(crc ^ (byte << 8));
        for (int i = 0; i < 8; ++i) crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
        return crc;
    };
    uint32_t wrong = 0;
    for (uint32_t crc = 0; crc <= 0xFFFF; ++crc)
        for (uint32_t b = 0; b <= 0xFF; ++b) wrong += crc16_ccitt_update(uint16_t(crc), uint8_t(b)) != bitwise(uint16_t(crc), uint8_t(b));
    EXPECT_EQ(wrong, 0u);
}

TEST(NodeConfig, RoundTrip) {
    uint8_t block[kConfigSize];
    encode_config(sample(), block);
    NodeConfig out;
    ASSERT_EQ(decode_config(block, Role::Beacon, out), ConfigStatus::Ok);
    EXPECT_EQ(out.node_id, 3);
    EXPECT_EQ(out.group, game::Group::kWest);
    EXPECT_EQ(out.role, Role::Robot);
    EXPECT_EQ(out.channel, 15);
    EXPECT_EQ(out.level, InfoLevel::State);
    EXPECT_EQ(out.pan_id, 0x1234);
    EXPECT_EQ(out.tx_power, 7);
}

TEST(NodeConfig, LayoutIsLittleEndianWithVersion) {
    uint8_t block[kConfigSize];
    encode_config(sample(), block);
    EXPECT_EQ(block[0], kConfigMagic);
    EXPECT_EQ(block[1], kConfigVersion);
    EXPECT_EQ(block[2], 3);
    EXPECT_EQ(block[3], 0);
    EXPECT_EQ(block[8], 0x34);
    EXPECT_EQ(block[9], 0x12);
    const uint16_t crc = crc16_ccitt(block, 14);
    EXPECT_EQ(block[14], crc & 0xFF);
    EXPECT_EQ(block[15], crc >> 8);
}

TEST(NodeConfig, EveryFlippedBitIsRejectedWithDefaults) {
    uint8_t good[kConfigSize];
    encode_config(sample(), good);
    for (unsigned byte = 0; byte < kConfigSize; ++byte) {
        for (unsigned bit = 0; bit < 8; ++bit) {
            uint8_t bad[kConfigSize];
            std::memcpy(bad, good, sizeof bad);
            bad[byte] ^= uint8_t(1u << bit);
            NodeConfig out;
            const ConfigStatus st = decode_config(bad, Role::Robot, out);
            EXPECT_NE(st, ConfigStatus::Ok) << "byte " << byte << " bit " << bit;
            EXPECT_EQ(out.node_id, kUnconfiguredId);
        }
    }
}

TEST(NodeConfig, BlankAndForeignBlocks) {
    uint8_t blank[kConfigSize];
    std::memset(blank, 0xFF, sizeof blank);
    NodeConfig out;
    EXPECT_EQ(decode_config(blank, Role::Beacon, out), ConfigStatus::Blank);
    EXPECT_EQ(out.role, Role::Beacon);  // the image's own role is the fallback
    uint8_t zeros[kConfigSize] = {};
    EXPECT_EQ(decode_config(zeros, Role::Robot, out), ConfigStatus::BadMagic);
    uint8_t block[kConfigSize];
    encode_config(sample(), block);
    block[1] = 2;
    EXPECT_EQ(decode_config(block, Role::Robot, out), ConfigStatus::BadVersion);
}

TEST(NodeConfig, OutOfRangeFieldsWithGoodCrcAreRejected) {
    const auto with = [](auto mutate) {
        NodeConfig c = sample();
        mutate(c);
        uint8_t block[kConfigSize];
        encode_config(c, block);  // a correct CRC over bad content
        NodeConfig out;
        return decode_config(block, Role::Robot, out);
    };
    EXPECT_EQ(with([](NodeConfig& c) { c.channel = 10; }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.channel = 27; }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.node_id = 0xFFFF; }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.node_id = 0; }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.group = game::Group(2); }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.level = InfoLevel(5); }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.tx_power = 32; }), ConfigStatus::BadField);
    EXPECT_EQ(with([](NodeConfig& c) { c.pan_id = 0xFFFF; }), ConfigStatus::BadField);
}

TEST(NodeConfig, Names) {
    EXPECT_STREQ(status_name(ConfigStatus::BadCrc).p, "bad-crc");
    EXPECT_STREQ(level_name(InfoLevel::RandomCommit).p, "RANDOM-C");
    EXPECT_EQ(game::group_letter(game::Group::kWest), 'W');
}
