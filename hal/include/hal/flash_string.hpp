#pragma once
// Constant strings and tables off the SRAM. On the AVR, avr-gcc copies plain string
// literals and const tables into SRAM at boot.
// - HAL_FLASH_STR("...") is log text, written only by core::Log: on the AVR its characters go
//   to the ELF section .alley_log, which is not loaded into flash; the pointer is the
//   string's offset there, sent as a token (firmware/core/log_token.hpp) that the host
//   expands from the ELF.
// - HAL_FLASH_CHARS("...") is text the chip reads as characters (console commands): kept in
//   program memory, read back with flash_read().
// - HAL_FLASH_TABLE keeps a const table in program memory, read back with flash_read_*().
// On the host all of these are plain pointers, and the log writes the characters.
#include <stdint.h>
#ifdef __AVR__
#include <avr/pgmspace.h>
#endif

namespace hal {

struct FlashStr {     // log text (a token on the AVR: never read as characters there)
    const char* p;
};
struct FlashChars {   // characters in program memory
    const char* p;
};

#ifdef __AVR__
inline char flash_read(const char* p) { return char(pgm_read_byte(p)); }
inline uint8_t flash_read_u8(const uint8_t* p) { return pgm_read_byte(p); }
inline uint16_t flash_read_u16(const uint16_t* p) { return pgm_read_word(p); }
inline uint32_t flash_read_u32(const uint32_t* p) { return pgm_read_dword(p); }
#else
inline char flash_read(const char* p) { return *p; }
inline uint8_t flash_read_u8(const uint8_t* p) { return *p; }
inline uint16_t flash_read_u16(const uint16_t* p) { return *p; }
inline uint32_t flash_read_u32(const uint32_t* p) { return *p; }
#endif

}  // namespace hal

#ifdef __AVR__
#define HAL_FLASH_TABLE PROGMEM
// A lambda per literal gives each its own static: avr-g++ mis-links several
// PSTR()s (all named __c) in one C++ function.
#define HAL_FLASH_CHARS(s)                                 \
    (::hal::FlashChars{[]() -> const char* {               \
        static const char flash_str_[] PROGMEM = (s);      \
        return flash_str_;                                 \
    }()})
// Log text is program-memory data of its own name, alley_log_text_: cmake/log_section.ld
// moves every such input section of the link into .alley_log, which is not loaded
// (a section attribute would not do: gcc 5 drops it on a static in a template).
#define HAL_FLASH_STR(s)                                   \
    (::hal::FlashStr{[]() -> const char* {                 \
        static const char alley_log_text_[] PROGMEM = (s); \
        return alley_log_text_;                            \
    }()})
#define HAL_LOG_TOKENS 1
#else
#define HAL_FLASH_TABLE
#define HAL_FLASH_STR(s) (::hal::FlashStr{s})
#define HAL_FLASH_CHARS(s) (::hal::FlashChars{s})
#define HAL_LOG_TOKENS 0
#endif
