#pragma once
// The seed of run `run` of a batch seeded `seed`: splitmix64(seed + run). Each vehicle's PCG32
// stream is (run seed, vehicle id). The Monte Carlo runner (tools/model) and the simulator
// (host-sim: a scenario's `--run R`) derive it the same way, so both play the same run.
#include <stdint.h>

namespace game {

inline uint64_t run_seed(uint64_t seed, uint32_t run) {
    uint64_t z = seed + run * 0x9E3779B97F4A7C15ULL + 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

}  // namespace game
