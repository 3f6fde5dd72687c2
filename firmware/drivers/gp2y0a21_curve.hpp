#pragma once
// The Sharp GP2Y0A21YK0F's typical output voltage against distance to a white
// (90 % reflectance) object, read off the datasheet's "analog output voltage vs
// distance to reflective object" figure (Vcc = 5 V, 25 C). The one place the
// curve is kept: the firmware's ranger inverts it, host-sim's sensor model
// evaluates it. Between points both interpolate linearly.
// Below 10 cm the real output falls again (a near object reads as a far one):
// the ranger reports readings above the 10 cm voltage as "too near".
#include <stdint.h>

#include "hal/flash_string.hpp"

namespace drivers {
namespace gp2y0a21 {

constexpr uint8_t kPoints = 10;
constexpr uint16_t kMinMm = 100;
constexpr uint16_t kMaxMm = 800;

// Distances in mm, rising; voltages in mV, falling.
static const uint16_t kCurveMm[kPoints] HAL_FLASH_TABLE = {100, 150, 200, 250, 300, 400, 500, 600, 700, 800};
static const uint16_t kCurveMv[kPoints] HAL_FLASH_TABLE = {2300, 1650, 1300, 1080, 920, 740, 610, 520, 460, 410};

// Per segment i (points i-1 to i), the interpolation's division as a multiplication: with
// x = v0 - mv in [0, v0 - v1], x (m1 - m0) / (v0 - v1) is ((x << kSlopeShift) kSlopeQ16) >> 16,
// exactly for every x (a unit test checks each one against the division). Entry 0 is unused.
static const uint16_t kSlopeQ16[kPoints] HAL_FLASH_TABLE = {0, 5042, 9363, 14895, 20480, 36409, 50413, 36409, 54614, 32768};
static const uint8_t kSlopeShift[kPoints] HAL_FLASH_TABLE = {0, 0, 0, 0, 0, 0, 0, 1, 1, 2};

inline uint16_t mm_at(uint8_t i) { return hal::flash_read_u16(&kCurveMm[i]); }
inline uint16_t mv_at(uint8_t i) { return hal::flash_read_u16(&kCurveMv[i]); }
// x (m1 - m0) / (v0 - v1) on segment i, rounded down, for x in [0, v0 - v1].
inline uint16_t segment_mm(uint8_t i, uint16_t x) {
    const uint16_t shifted = uint16_t(x << hal::flash_read_u8(&kSlopeShift[i]));
    return uint16_t((uint32_t(shifted) * hal::flash_read_u16(&kSlopeQ16[i])) >> 16);
}

// Output voltage for an object at `mm` (clamped to the 10-80 cm curve).
inline uint16_t millivolts_at(uint16_t mm) {
    if (mm <= kMinMm) return mv_at(0);
    if (mm >= kMaxMm) return mv_at(kPoints - 1);
    uint8_t i = 1;
    while (mm_at(i) < mm) ++i;
    const uint16_t m0 = mm_at(i - 1), m1 = mm_at(i), v0 = mv_at(i - 1), v1 = mv_at(i);
    return uint16_t(v0 - uint32_t(v0 - v1) * (mm - m0) / (m1 - m0));
}

}  // namespace gp2y0a21
}  // namespace drivers
