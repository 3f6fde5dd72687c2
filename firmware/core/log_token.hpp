#pragma once
// The log token: how core::Log sends a HAL_FLASH_STR on the AVR (hal/flash_string.hpp). The
// characters are only in the ELF, in the non-loaded section kSection (cmake/log_section.ld);
// the chip sends kEscape and the string's offset in that section, 7 bits per byte with the
// top bit set, so a token never holds a newline or another control character. The host
// expands it from the ELF (host-sim/avr/log_text.hpp; tools/monitor/log_tokens.py keeps the
// same numbers). The numbers of a format line come as number tokens (below).
#include <stdint.h>

namespace core {
namespace log_token {

constexpr uint8_t kEscape = 0x1E;               // ASCII record separator: never in log text
constexpr uint16_t kMaxOffset = 0x3FFF;         // 14 bits: a dictionary of up to 16 KiB
constexpr uint8_t kBytes = 3;                   // escape, high 7 bits, low 7 bits
constexpr const char* kSection = ".alley_log";

inline uint8_t high(uint16_t offset) { return uint8_t(0x80 | (offset >> 7)); }
inline uint8_t low(uint16_t offset) { return uint8_t(0x80 | (offset & 0x7F)); }
inline uint16_t offset(uint8_t high_byte, uint8_t low_byte) {
    return uint16_t(((high_byte & 0x7F) << 7) | (low_byte & 0x7F));
}

// A number of a format line (core::Log::line: its string holds "{}" where each goes): on the
// AVR it is sent in binary, and the host writes its digits in the placeholder. kNumber + n
// (kNegative + n: the number is minus its magnitude), n = 1..kMaxNumberBytes, then the
// magnitude in n bytes of 7 bits, most significant first, top bit set. Under 128: 2 bytes.
constexpr uint8_t kNumber = 0x10;
constexpr uint8_t kNegative = 0x18;
constexpr uint8_t kMaxNumberBytes = 5;          // 35 bits: every uint32_t magnitude
constexpr uint8_t kMaxNumberToken = 1 + kMaxNumberBytes;
constexpr const char* kPlaceholder = "{}";

inline bool is_number_escape(uint8_t b) {
    return (b & 0xF0) == 0x10 && (b & 7) >= 1 && (b & 7) <= kMaxNumberBytes;
}
inline uint8_t number_bytes(uint8_t escape) { return uint8_t(escape & 7); }
inline bool number_negative(uint8_t escape) { return (escape & 0x08) != 0; }

// The token of a number into `out`; returns its length.
inline uint8_t encode_number(uint32_t magnitude, bool negative, uint8_t (&out)[kMaxNumberToken]) {
    const uint8_t escape = negative ? kNegative : kNumber;
    if (magnitude < 0x80) {   // most numbers of a line (a shift by 7 is a loop on the AVR)
        out[0] = uint8_t(escape + 1);
        out[1] = uint8_t(0x80 | magnitude);
        return 2;
    }
    uint8_t n = 1;
    for (uint32_t rest = magnitude >> 7; rest; rest >>= 7) ++n;
    out[0] = uint8_t(escape + n);
    for (uint8_t i = n; i >= 1; --i) {   // least significant last
        out[i] = uint8_t(0x80 | (magnitude & 0x7F));
        magnitude >>= 7;
    }
    return uint8_t(n + 1);
}

}  // namespace log_token
}  // namespace core
