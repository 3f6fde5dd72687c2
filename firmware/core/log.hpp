#pragma once
// A small line logger on the board's log UART: strings, decimal and hex numbers. No printf:
// smaller, and identical on host and AVR. On the AVR a string is sent as a 3-byte token whose
// text the host reads from the ELF (core/log_token.hpp); on the host as its characters.
#include <stdint.h>

#include "core/log_token.hpp"
#include "hal/flash_string.hpp"

namespace core {

struct Hex {
    uint32_t value;
    uint8_t digits;
};
inline Hex hex16(uint16_t v) { return Hex{v, 4}; }
inline Hex hex8(uint8_t v) { return Hex{v, 2}; }

// One "{}" of a format line (Log::line): a number as its magnitude and sign.
struct LogNumber {
    uint32_t magnitude;
    bool negative;
};
inline LogNumber log_number(uint32_t v) { return LogNumber{v, false}; }
inline LogNumber log_number(uint16_t v) { return LogNumber{v, false}; }
inline LogNumber log_number(uint8_t v) { return LogNumber{v, false}; }
inline LogNumber log_number(int32_t v) {
    return v < 0 ? LogNumber{uint32_t(-(v + 1)) + 1u, true} : LogNumber{uint32_t(v), false};
}
inline LogNumber log_number(int16_t v) { return log_number(int32_t(v)); }
inline LogNumber log_number(int8_t v) { return log_number(int32_t(v)); }

template <class Uart>
class Log {
public:
    // A whole line from a format with "{}" for each number, in order, and the newline. On the
    // AVR the format goes as one token and each number as a number token (core/log_token.hpp):
    // the host writes the digits. For the lines of every frame: about half the bytes of
    // strings and digits, and no digits worked out on the chip. On the host: the text.
    template <class... Numbers>
    void line(hal::FlashStr format, Numbers... numbers) {
        const LogNumber values[] = {LogNumber{0, false}, log_number(numbers)...};   // [0]: none
        write_line(format, values + 1, uint8_t(sizeof...(Numbers)));
    }

    Log& operator<<(hal::FlashStr s) {
#if HAL_LOG_TOKENS
        const uint16_t offset = uint16_t(reinterpret_cast<uintptr_t>(s.p));
        Uart::write(log_token::kEscape);
        Uart::write(log_token::high(offset));
        Uart::write(log_token::low(offset));
#else
        for (const char* p = s.p;; ++p) {
            const char c = hal::flash_read(p);
            if (!c) break;
            Uart::write(uint8_t(c));
        }
#endif
        return *this;
    }
    Log& operator<<(char c) {
        Uart::write(uint8_t(c));
        return *this;
    }
    // Digits by subtracting powers of ten, from a table in flash: v % 10 and v / 10 are a
    // ~600-cycle library loop per digit on the AVR, and every received frame logs a line.
    Log& operator<<(uint32_t v) {
        uint8_t n = 0;   // the largest power of ten <= v (10^0 for v < 10)
        while (n < kPowersOfTen - 1 && v >= power_of_ten(uint8_t(n + 1))) ++n;
        for (;;) {
            const uint32_t q = power_of_ten(n);
            char d = '0';
            while (v >= q) {
                v -= q;
                ++d;
            }
            Uart::write(uint8_t(d));
            if (n == 0) break;
            --n;
        }
        return *this;
    }
    Log& operator<<(uint16_t v) { return *this << uint32_t(v); }
    Log& operator<<(uint8_t v) { return *this << uint32_t(v); }
    Log& operator<<(int32_t v) {
        if (v < 0) {
            Uart::write('-');
            return *this << uint32_t(-(v + 1)) + 1u;
        }
        return *this << uint32_t(v);
    }
    Log& operator<<(Hex h) {
        Uart::write('0');
        Uart::write('x');
        for (int8_t i = int8_t(h.digits - 1); i >= 0; --i) {
            const uint8_t d = uint8_t((h.value >> (4 * i)) & 0xF);
            Uart::write(uint8_t(d < 10 ? '0' + d : 'a' + d - 10));
        }
        return *this;
    }
    void end() { Uart::write('\n'); }

private:
    void write_line(hal::FlashStr format, const LogNumber* values, uint8_t count) {
#if HAL_LOG_TOKENS
        *this << format;
        for (uint8_t i = 0; i < count; ++i) {
            uint8_t token[log_token::kMaxNumberToken];
            const uint8_t n = log_token::encode_number(values[i].magnitude, values[i].negative, token);
            for (uint8_t j = 0; j < n; ++j) Uart::write(token[j]);
        }
#else
        uint8_t next = 0;
        for (const char* p = format.p;; ++p) {
            const char c = hal::flash_read(p);
            if (!c) break;
            if (c == '{' && hal::flash_read(p + 1) == '}' && next < count) {
                if (values[next].negative) Uart::write('-');
                *this << values[next++].magnitude;
                ++p;
            } else {
                Uart::write(uint8_t(c));
            }
        }
#endif
        end();
    }

    static constexpr uint8_t kPowersOfTen = 10;   // 10^0 .. 10^9: every uint32_t
    static uint32_t power_of_ten(uint8_t n) {
        static const uint32_t kTable[kPowersOfTen] HAL_FLASH_TABLE = {
            1ul, 10ul, 100ul, 1000ul, 10000ul, 100000ul, 1000000ul, 10000000ul, 100000000ul, 1000000000ul};
        return hal::flash_read_u32(&kTable[n]);
    }
};

}  // namespace core
