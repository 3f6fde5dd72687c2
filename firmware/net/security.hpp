#pragma once
// 802.15.4-2006 security for alley frames (7.6, CCM*): the auxiliary security header the
// alley writes and the CCM* nonce. The AES work itself is the CC2420's (drivers/
// cc2420_security.hpp); this is the byte layout, host-testable.
//   auxiliary header (6 B, after the 9-byte MAC header):
//     security control: level (bits 0-2) | key identifier mode 1 (bits 3-4) = 0x08 | level
//     frame counter (u32 LE), the sender's, a new one for every frame it sends
//     key index (1 B)
//   nonce (13 B): sender's EUI-64 (MSB first) | frame counter (MSB first) | level
// An alley node's EUI-64 is A1:00:00:00:00:00:HH:LL, HH:LL its short address.
// Plain logic, no HAL.
#include <stdint.h>

namespace net {

constexpr uint8_t kAuxHeaderSize = 6;
constexpr uint8_t kNonceSize = 13;
constexpr uint8_t kKeyIdMode1 = 0x08;        // key identifier mode 1 (key index only), bits 3-4
constexpr uint8_t kSecLevelMask = 0x07;
constexpr uint8_t kSecControlReserved = 0xE0;
constexpr uint8_t kDefaultSecLevel = 5;      // ENC-MIC-32
constexpr uint32_t kCounterExhausted = 0xFFFFFFFFu;   // 7.5.8.2.1: never sent

struct AuxHeader {
    uint8_t level;       // 1-7 (0: no security, never written)
    uint32_t counter;
    uint8_t key_index;
};

// MIC bytes for a level: 0, 4, 8, 16 for levels 0/4, 1/5, 2/6, 3/7.
inline uint8_t mic_size(uint8_t level) {
    const uint8_t m = uint8_t(level & 3);
    return m == 0 ? 0 : uint8_t(2u << m);
}
inline bool level_encrypts(uint8_t level) { return (level & 4) != 0; }
// Levels the alley sends and accepts: a MIC of at least 4 bytes, with or without ENC.
inline bool level_supported(uint8_t level) { return level >= 1 && level <= 7 && level != 4; }

inline void write_aux(const AuxHeader& a, uint8_t* out) {
    out[0] = uint8_t(kKeyIdMode1 | (a.level & kSecLevelMask));
    out[1] = uint8_t(a.counter);
    out[2] = uint8_t(a.counter >> 8);
    out[3] = uint8_t(a.counter >> 16);
    out[4] = uint8_t(a.counter >> 24);
    out[5] = a.key_index;
}

enum class AuxError : uint8_t { Ok = 0, KeyIdMode, Reserved };

inline AuxError read_aux(const uint8_t* in, AuxHeader& a) {
    if (in[0] & kSecControlReserved) return AuxError::Reserved;
    if ((in[0] & 0x18) != kKeyIdMode1) return AuxError::KeyIdMode;
    a.level = uint8_t(in[0] & kSecLevelMask);
    a.counter = uint32_t(in[1]) | (uint32_t(in[2]) << 8) | (uint32_t(in[3]) << 16) | (uint32_t(in[4]) << 24);
    a.key_index = in[5];
    return AuxError::Ok;
}

// An alley node's EUI-64, most significant octet first (as the nonce carries it).
inline void eui64_of(uint16_t short_addr, uint8_t (&out)[8]) {
    out[0] = 0xA1;
    for (uint8_t i = 1; i < 6; ++i) out[i] = 0;
    out[6] = uint8_t(short_addr >> 8);
    out[7] = uint8_t(short_addr);
}

// The CCM* nonce of a frame from `src` with counter and level (7.6.3.2).
inline void make_nonce(uint16_t src, uint32_t counter, uint8_t level, uint8_t (&out)[kNonceSize]) {
    uint8_t eui[8];
    eui64_of(src, eui);
    for (uint8_t i = 0; i < 8; ++i) out[i] = eui[i];
    out[8] = uint8_t(counter >> 24);
    out[9] = uint8_t(counter >> 16);
    out[10] = uint8_t(counter >> 8);
    out[11] = uint8_t(counter);
    out[12] = uint8_t(level & kSecLevelMask);
}

}  // namespace net
