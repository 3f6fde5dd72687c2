#pragma once
// The log token: how core::Log sends a HAL_FLASH_STR on the AVR (hal/flash_string.hpp). The
// characters are only in the ELF, in the non-loaded section kSection (cmake/log_section.ld);
// the chip sends kEscape and the string's offset in that section, 7 bits per byte with the
// top bit set, so a token never holds a newline or another control character. The host
// expands it from the ELF (host-sim/avr/log_text.hpp; tools/monitor/log_tokens.py keeps the
// same numbers).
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

}  // namespace log_token
}  // namespace core
