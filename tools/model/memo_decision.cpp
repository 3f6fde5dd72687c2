// decide() for the Monte Carlo runner: firmware/game/decision.cpp compiled a second time, with
// the stage game's equilibria (pure_equilibria, first_mixed_equilibrium) looked up in a memo
// instead of solved again each slot. The same source, so the same decisions and the same draws,
// and no second copy of the rules to keep in step; the robot image keeps the plain build.
// The solutions are a function of the game alone (its payoffs and available actions), so a
// game met before gets its stored solution: in a one-vs-one run most games repeat.
#include "memo_decision.hpp"

#include <cstring>

#include "game/decision.hpp"
#include "game/stage_game.hpp"

namespace game {
namespace {

// A per-thread direct-mapped table of stage games and their solutions.
class SolutionMemo {
public:
    struct Solution {
        uint16_t pure;
        bool has_mixed;
        MixedEquilibrium mixed;
    };

    const Solution& of(const StageGame& g) {
        Entry& e = table_[hash(g) & (kEntries - 1)];
        if (!e.used || std::memcmp(&e.game, &g, sizeof g) != 0) {
            e.used = true;
            e.game = g;
            e.solution.pure = pure_equilibria(g);
            e.solution.has_mixed = first_mixed_equilibrium(g, e.solution.mixed);
        }
        return e.solution;
    }

private:
    static constexpr uint32_t kEntries = 1u << 12;
    static_assert(sizeof(StageGame) == 38, "StageGame has no padding: games are compared bytewise");

    struct Entry {
        bool used = false;
        StageGame game;
        Solution solution;
    };

    static uint32_t hash(const StageGame& g) {
        uint64_t w[5] = {0, 0, 0, 0, 0};
        std::memcpy(w, &g, sizeof g);
        uint64_t h = 0;
        for (const uint64_t x : w) h = (h ^ x) * 0x9E3779B97F4A7C15ULL, h ^= h >> 29;
        return uint32_t(h >> 32);
    }

    Entry table_[kEntries];
};

SolutionMemo& memo() {
    static thread_local SolutionMemo m;  // one per thread: no locks, and results do not depend on it
    return m;
}

uint16_t memo_pure_equilibria(const StageGame& g) { return memo().of(g).pure; }

bool memo_first_mixed_equilibrium(const StageGame& g, MixedEquilibrium& out) {
    const SolutionMemo::Solution& s = memo().of(g);
    if (s.has_mixed) out = s.mixed;
    return s.has_mixed;
}

}  // namespace

// The names decision.cpp defines get a memo_ prefix here (game::memo_decide and the rest), so
// both builds link into one program; the calls it makes to the solver go to the memo above.
uint8_t memo_select_action(const StageGame& g, const Selection& s, Pcg32& rng);
VehicleType memo_own_type(const Params& p, const Observation& o);

}  // namespace game

#define pure_equilibria memo_pure_equilibria
#define first_mixed_equilibrium memo_first_mixed_equilibrium
#define select_action memo_select_action
#define own_type memo_own_type
#define decide memo_decide
#include "game/decision.cpp"  // NOLINT(bugprone-suspicious-include): the point of this file
#undef pure_equilibria
#undef first_mixed_equilibrium
#undef select_action
#undef own_type
#undef decide
