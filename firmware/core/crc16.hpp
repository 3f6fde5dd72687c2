#pragma once
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection): the check
// value of the node configuration block. check("123456789") == 0x29B1.
#include <stddef.h>
#include <stdint.h>

namespace core {

// A byte at a time without a table: the eight shift-and-xor steps of the polynomial folded
// into shifts of the byte (the same value as bit by bit in half the AVR instructions; a
// moving robot writes a 20-byte journal record every ~200 ms).
inline uint16_t crc16_ccitt_update(uint16_t crc, uint8_t byte) {
    uint8_t x = uint8_t(uint8_t(crc >> 8) ^ byte);
    x = uint8_t(x ^ (x >> 4));
    return uint16_t(uint16_t(crc << 8) ^ uint16_t(uint16_t(x) << 12) ^ uint16_t(uint16_t(x) << 5) ^ x);
}

inline uint16_t crc16_ccitt(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF) {
    for (size_t i = 0; i < n; ++i) crc = crc16_ccitt_update(crc, data[i]);
    return crc;
}

}  // namespace core
