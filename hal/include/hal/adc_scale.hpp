#pragma once
// A 10-bit ADC reading in millivolts, rounded: (raw * vref + 511) / 1023, without
// the 32-bit division (a ~600-cycle library loop on the AVR, and the IR ranger
// converts every 10 ms while a robot moves). 1/1023 = 2^-10 (1 + 2^-10 + ...): the
// first two terms give the quotient or one less, the remainder says which. Exact
// for raw <= 1023 and vref <= 5500 mV (checked exhaustively in the unit tests).
#include <stdint.h>

namespace hal {

inline uint16_t adc_millivolts(uint16_t raw, uint16_t vref_mv) {
    const uint32_t x = uint32_t(raw) * vref_mv + 511u;          // < 2^23
    // x >> 10 as a byte move and two 16-bit shifts (a 32-bit shift by 10 is a loop on the AVR).
    const uint32_t s = x + uint16_t(uint16_t(x >> 8) >> 2);      // x + x / 1024
    uint16_t q = uint16_t(uint16_t(s >> 8) >> 2);                // s / 1024
    if (x - uint32_t(q) * 1023u >= 1023u) ++q;
    return q;
}

}  // namespace hal
