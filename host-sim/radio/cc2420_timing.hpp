#pragma once
// The CC2420 model's time units (nanoseconds), shared by its .cpp files (cc2420_model.hpp).
#include <cstdint>

#include "drivers/cc2420_definitions.hpp"

namespace sim::cc2420_timing {
constexpr uint64_t kUs = 1000;
constexpr uint64_t kTurnaroundNs = cc2420::kTurnaroundUs * kUs;   // 12 symbols of calibration
constexpr uint64_t kByteNs = cc2420::kByteUs * kUs;               // 32 us per byte on air
}  // namespace sim::cc2420_timing
