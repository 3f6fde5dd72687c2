// decide() for the Monte Carlo runner: firmware/game/decision.cpp compiled a second time, with
// the stage game (build_stage_game) and its equilibria (pure_equilibria, first_mixed_equilibrium)
// looked up in a memo instead of built and solved again each slot. The same source, so the same decisions and the same draws,
// and no second copy of the rules to keep in step; the robot image keeps the plain build.
// A game is a function of the params, both players' views and the available actions, its
// solutions of the game alone, so a game met before is taken from the memo: in a one-vs-one
// run most games repeat.
#include "memo_decision.hpp"

#include <cstring>

#include "game/decision.hpp"
#include "game/stage_game.hpp"

namespace game {
namespace {

// A per-thread direct-mapped table of stage games, by what build_stage_game() makes them from
// (the params, both views, the available actions), with their solutions.
class SolutionMemo {
public:
    struct Solution {
        uint16_t pure;
        bool has_mixed;
        MixedEquilibrium mixed;
    };

    // The game (build_stage_game's) and its solution, remembered as the last one looked up.
    const StageGame& game(const Params& p, const View& i, const View& j, uint8_t rows, uint8_t cols) {
        if (!same_params(p)) clear(p);
        const Key key = key_of(i, j, rows, cols);
        Entry& e = table_[hash(key) & (kEntries - 1)];
        if (!e.holds(key)) {
            e.i = key.i;
            e.j = key.j;
            e.actions = key.actions;
            e.game = build_stage_game(p, i, j, rows, cols);
            e.solution.pure = pure_equilibria(e.game);
            e.solution.has_mixed = first_mixed_equilibrium(e.game, e.solution.mixed);
        }
        last_ = &e;
        return e.game;
    }

    // The solution of g: the last game's (decision.cpp solves the game it just built), else solved.
    Solution solution(const StageGame& g) const {
        if (last_ && std::memcmp(&last_->game, &g, sizeof g) == 0) return last_->solution;
        Solution s;
        s.pure = pure_equilibria(g);
        s.has_mixed = first_mixed_equilibrium(g, s.mixed);
        return s;
    }

private:
    // 8192 entries of 96 bytes: in a 1 MiB L2 with room to spare; a one-vs-one batch meets
    // some 8,500 games, most of them rarely.
    static constexpr uint32_t kEntries = 1u << 13;
    static_assert(sizeof(StageGame) == 38, "StageGame has no padding: games are compared bytewise");

    // The inputs packed into words: compared and hashed without padding bytes. actions is
    // never 0 for a game (each player has an action): 0 marks an unused entry.
    struct Key {
        uint64_t i, j;
        uint16_t actions;
    };
    static uint64_t word(const View& v) {
        return uint64_t(uint32_t(v.t_e)) | uint64_t(uint16_t(v.x)) << 32 | uint64_t(uint16_t(v.x_opp_rear)) << 48;
    }
    static Key key_of(const View& i, const View& j, uint8_t rows, uint8_t cols) {
        return Key{word(i), word(j), uint16_t(rows | cols << 8)};
    }
    struct Entry {  // every member initialized: the memo is constant-initialized (below)
        uint64_t i = 0, j = 0;  // the key, its actions between the game and the solution: no padding
        StageGame game{};
        uint16_t actions = 0;
        Solution solution{};
        bool holds(const Key& k) const { return i == k.i && j == k.j && actions == k.actions; }
    };
    static_assert(sizeof(Entry) <= 96, "entries stay small: the table is meant to fit the L2 cache");

    static uint32_t hash(const Key& k) {
        uint64_t h = k.i * 0x9E3779B97F4A7C15ULL;
        h = (h ^ (h >> 29) ^ k.j) * 0xBF58476D1CE4E5B9ULL;
        h = (h ^ (h >> 31) ^ k.actions) * 0x94D049BB133111EBULL;
        return uint32_t(h >> 32);
    }

    bool same_params(const Params& p) const {
        return has_params_ && p.L == params_.L && p.k == params_.k && p.D == params_.D && p.tau2 == params_.tau2 &&
               p.w2 == params_.w2 && p.policy == params_.policy;
    }

    void clear(const Params& p) {
        for (Entry& e : table_) e.actions = 0;
        params_ = p;
        has_params_ = true;
        last_ = nullptr;
    }

    Entry table_[kEntries];
    Params params_{};
    bool has_params_ = false;
    const Entry* last_ = nullptr;
};

SolutionMemo& memo() {
    // One per thread: no locks, and results do not depend on it. Constant-initialized (zeros),
    // so reaching it is a TLS address, with no first-use guard on every call.
    static thread_local SolutionMemo m;
    return m;
}

StageGame memo_build_stage_game(const Params& p, const View& i, const View& j, uint8_t rows, uint8_t cols) {
    return memo().game(p, i, j, rows, cols);
}

uint16_t memo_pure_equilibria(const StageGame& g) { return memo().solution(g).pure; }

bool memo_first_mixed_equilibrium(const StageGame& g, MixedEquilibrium& out) {
    const SolutionMemo::Solution s = memo().solution(g);
    if (s.has_mixed) out = s.mixed;
    return s.has_mixed;
}

}  // namespace

// The names decision.cpp defines get a memo_ prefix here (game::memo_decide and the rest), so
// both builds link into one program; the calls it makes to the solver go to the memo above.
uint8_t memo_select_action(const StageGame& g, const Selection& s, Pcg32& rng);
VehicleType memo_own_type(const Params& p, const Observation& o);

}  // namespace game

#define build_stage_game memo_build_stage_game
#define pure_equilibria memo_pure_equilibria
#define first_mixed_equilibrium memo_first_mixed_equilibrium
#define select_action memo_select_action
#define own_type memo_own_type
#define decide memo_decide
#include "game/decision.cpp"  // NOLINT(bugprone-suspicious-include): the point of this file
#undef build_stage_game
#undef pure_equilibria
#undef first_mixed_equilibrium
#undef select_action
#undef own_type
#undef decide
