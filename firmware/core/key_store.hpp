#pragma once
// The fleet key block in EEPROM: written by `alley flash --keys` and `alley-sim --keys`
// (host-sim/provision, which uses this same code) and read at every boot. It holds the
// one AES-128 key the whole fleet shares (every alley frame is a broadcast, so a key per
// link would buy nothing) and how frames are secured with it.
//
// Layout, 24 bytes at EEPROM address 0x0300 (the key store's region is 0x0300..0x031F),
// little endian:
//   0  magic 0x5E          1  version (1)
//   2  key index 1..255 (the 802.15.4 auxiliary header's key index, key id mode 1)
//   3  security level: 1, 2, 3 (MIC-32/64/128) or 5, 6, 7 (ENC-MIC-32/64/128); 0 (none)
//      and 4 (ENC without a MIC: nothing authenticated) are refused
//   4  key (16 B, as the CC2420's KEY0/KEY1 take it: byte 0 first)
//  20  reserved, 0 (2 B)   22  CRC-16/CCITT-FALSE of bytes 0-21 (u16)
// A block that fails any check is never used: the node runs with security off and says why
// at boot. The key itself is never printed: key_status_name() and the fields above only.
#include <stdint.h>

#include "hal/flash_string.hpp"

namespace core {

struct KeyStore {
    uint8_t key_index;
    uint8_t level;
    uint8_t key[16];
};

enum class KeyStatus : uint8_t { Ok = 0, Blank, BadMagic, BadVersion, BadCrc, BadField };

constexpr uint16_t kKeyStoreAddress = 0x0300;
constexpr uint16_t kKeyStoreRegionEnd = 0x0320;   // one past the region
constexpr uint8_t kKeyStoreSize = 24;
constexpr uint8_t kKeyStoreMagic = 0x5E;
constexpr uint8_t kKeyStoreVersion = 1;
constexpr uint8_t kKeyLength = 16;

// Levels with a MIC (4, 8 or 16 bytes): 1-3 and 5-7.
inline bool key_level_valid(uint8_t level) { return level >= 1 && level <= 7 && level != 4; }
bool key_store_fields_valid(const KeyStore& ks);

void encode_key_store(const KeyStore& ks, uint8_t (&out)[kKeyStoreSize]);
// On any failure `out` is all zero (no stale key is left behind).
KeyStatus decode_key_store(const uint8_t (&in)[kKeyStoreSize], KeyStore& out);

// Reads the block at kKeyStoreAddress. The raw copy on the stack is wiped before returning.
template <class Eeprom>
KeyStatus read_key_store(KeyStore& out) {
    uint8_t raw[kKeyStoreSize];
    Eeprom::read(kKeyStoreAddress, raw, kKeyStoreSize);
    const KeyStatus s = decode_key_store(raw, out);
    volatile uint8_t* v = raw;
    for (uint8_t i = 0; i < kKeyStoreSize; ++i) v[i] = 0;
    return s;
}

// "ok", "blank", "bad-magic", "bad-version", "bad-crc", "bad-field" (kept in flash on the AVR).
hal::FlashStr key_status_name(KeyStatus s);

}  // namespace core
