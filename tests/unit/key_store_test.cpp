// The fleet key block (firmware/core/key_store.*): round trip, every rejection, a failed
// decode leaves no key behind, read from the host EEPROM at 0x0300.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "board.hpp"
#include "core/key_store.hpp"
#include "hal/host/device.hpp"

using namespace core;

namespace {

KeyStore sample() {
    KeyStore ks{};
    ks.key_index = 1;
    ks.level = 5;
    for (uint8_t i = 0; i < kKeyLength; ++i) ks.key[i] = uint8_t(0xC0 + i);
    return ks;
}

bool key_is_zero(const KeyStore& ks) {
    return ks.key_index == 0 && ks.level == 0 && std::all_of(ks.key, ks.key + kKeyLength, [](uint8_t b) { return b == 0; });
}

}  // namespace

TEST(KeyStore, RoundTripAndLayout) {
    uint8_t block[kKeyStoreSize];
    encode_key_store(sample(), block);
    EXPECT_EQ(block[0], kKeyStoreMagic);
    EXPECT_EQ(block[1], kKeyStoreVersion);
    EXPECT_EQ(block[2], 1);
    EXPECT_EQ(block[3], 5);
    EXPECT_EQ(block[4], 0xC0);
    EXPECT_EQ(block[19], 0xCF);
    KeyStore got{};
    ASSERT_EQ(decode_key_store(block, got), KeyStatus::Ok);
    EXPECT_EQ(got.key_index, 1);
    EXPECT_EQ(got.level, 5);
    EXPECT_EQ(std::memcmp(got.key, sample().key, kKeyLength), 0);
    EXPECT_LE(kKeyStoreAddress + kKeyStoreSize, kKeyStoreRegionEnd);
    EXPECT_EQ(kKeyStoreRegionEnd, 0x0320);
}

TEST(KeyStore, EveryDamagedByteIsRefusedAndLeavesNoKey) {
    uint8_t good[kKeyStoreSize];
    encode_key_store(sample(), good);
    for (uint8_t i = 0; i < kKeyStoreSize; ++i) {
        uint8_t bad[kKeyStoreSize];
        std::copy(good, good + kKeyStoreSize, bad);
        bad[i] ^= 0x10;
        KeyStore got = sample();
        const KeyStatus s = decode_key_store(bad, got);
        EXPECT_NE(s, KeyStatus::Ok) << int(i);
        EXPECT_TRUE(key_is_zero(got)) << int(i);
        EXPECT_EQ(s, i == 0 ? KeyStatus::BadMagic : i == 1 ? KeyStatus::BadVersion : KeyStatus::BadCrc) << int(i);
    }
    uint8_t blank[kKeyStoreSize];
    std::fill(blank, blank + kKeyStoreSize, 0xFF);
    KeyStore got = sample();
    EXPECT_EQ(decode_key_store(blank, got), KeyStatus::Blank);
    EXPECT_TRUE(key_is_zero(got));
}

TEST(KeyStore, FieldsOutsideTheirRangesAreRefused) {
    for (int level = 0; level <= 9; ++level) {
        KeyStore ks = sample();
        ks.level = uint8_t(level);
        uint8_t block[kKeyStoreSize];
        encode_key_store(ks, block);
        KeyStore got{};
        const bool ok = level >= 1 && level <= 7 && level != 4;   // 0: none, 4: ENC without a MIC
        EXPECT_EQ(decode_key_store(block, got), ok ? KeyStatus::Ok : KeyStatus::BadField) << level;
        EXPECT_EQ(key_level_valid(uint8_t(level)), ok) << level;
    }
    KeyStore ks = sample();
    ks.key_index = 0;
    uint8_t block[kKeyStoreSize];
    encode_key_store(ks, block);
    KeyStore got{};
    EXPECT_EQ(decode_key_store(block, got), KeyStatus::BadField);
    EXPECT_TRUE(key_is_zero(got));
    ks.key_index = 255;
    encode_key_store(ks, block);
    EXPECT_EQ(decode_key_store(block, got), KeyStatus::Ok);
}

TEST(KeyStore, ReadFromTheEepromAndNamed) {
    hal::host::Device dev;
    hal::host::Device::Scope scope(dev);
    std::fill(dev.eeprom.begin(), dev.eeprom.end(), 0xFF);
    KeyStore got{};
    EXPECT_EQ(read_key_store<board::Host::Eeprom>(got), KeyStatus::Blank);
    uint8_t block[kKeyStoreSize];
    encode_key_store(sample(), block);
    std::copy(block, block + kKeyStoreSize, dev.eeprom.begin() + kKeyStoreAddress);
    ASSERT_EQ(read_key_store<board::Host::Eeprom>(got), KeyStatus::Ok);
    EXPECT_EQ(got.key[15], 0xCF);
    dev.eeprom[kKeyStoreAddress + 22] ^= 1;
    EXPECT_EQ(read_key_store<board::Host::Eeprom>(got), KeyStatus::BadCrc);
    EXPECT_STREQ(key_status_name(KeyStatus::Ok).p, "ok");
    EXPECT_STREQ(key_status_name(KeyStatus::Blank).p, "blank");
    EXPECT_STREQ(key_status_name(KeyStatus::BadMagic).p, "bad-magic");
    EXPECT_STREQ(key_status_name(KeyStatus::BadVersion).p, "bad-version");
    EXPECT_STREQ(key_status_name(KeyStatus::BadCrc).p, "bad-crc");
    EXPECT_STREQ(key_status_name(KeyStatus::BadField).p, "bad-field");
}
