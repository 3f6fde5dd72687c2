#pragma once
// The model's parameters and basic vocabulary (docs/game-model.md).
// All times are kept in half-slots (2f) so every estimate is an integer.
#include <stdint.h>

#include "game/group.hpp"

namespace game {

enum class Policy : uint8_t { kRandom, kRandomC, kNoComm, kTypes, kState, kCentral };
constexpr uint8_t kPolicyCount = 6;

// Actions as the paper writes them: +1 forward, 0 wait, -1 back.
enum Action : int8_t { kBack = -1, kWait = 0, kForward = 1 };


enum class VehicleType : uint8_t { kUR = 0, kSR = 1 };  // unselfish / selfish region

struct Params {
    int16_t L;     // alley length, cells
    int16_t k;     // collision cost, slots
    int16_t D;     // sensing range, cells
    int16_t tau2;  // 2*tau: end of the utility block, half-slots
    int16_t w2;    // 2*w: width of the triangle leg, half-slots; also the utility scale
    Policy policy;
};

// Contract defaults: L=20, k=10, D=2, tau=3L, w=2L.
inline Params default_params(Policy policy, int16_t L = 20) {
    Params p;
    p.L = L;
    p.k = 10;
    p.D = 2;
    p.tau2 = int16_t(2 * 3 * L);
    p.w2 = int16_t(2 * 2 * L);
    p.policy = policy;
    return p;
}

// Bounds that keep every intermediate of the integer solver inside int32
// (payoffs <= w2 <= 512, see stage_game.cpp) and positions inside int16.
constexpr int16_t kMaxL = 120;
constexpr int16_t kMaxW2 = 512;
constexpr int16_t kMaxK = 1000;
constexpr int16_t kMaxTau2 = 8000;

inline bool params_valid(const Params& p) {
    return p.L >= 2 && p.L <= kMaxL && p.k >= 0 && p.k <= kMaxK && p.D >= 1 && p.D <= p.L &&
           p.tau2 >= 0 && p.tau2 <= kMaxTau2 && p.w2 >= 1 && p.w2 <= kMaxW2 &&
           uint8_t(p.policy) < kPolicyCount;
}

}  // namespace game
