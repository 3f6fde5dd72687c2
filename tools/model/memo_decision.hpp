#pragma once
// game::decide() with the stage game's solutions memoized per thread (memo_decision.cpp): the
// same decisions and draws as game::decide(), for World::set_decider in the Monte Carlo runner.
#include "game/decision.hpp"

namespace game {

Action memo_decide(const Params& p, const Observation& o, Memory& m, Pcg32& rng);

}  // namespace game
