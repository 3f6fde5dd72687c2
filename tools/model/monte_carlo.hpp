#pragma once
// Monte Carlo runs of the narrow-alley model (firmware/game) on the host: one run, a batch
// in parallel (deterministic whatever the thread count), and the batch summary.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "game/run_seed.hpp"
#include "game/world.hpp"

namespace model {

struct Config {
    game::Params params;      // policy is set per batch
    game::Readings readings;  // the contract's unless alley-model's reading options say otherwise
    uint8_t east = 1;
    uint8_t west = 1;
    uint64_t seed = 1;
    uint32_t runs = 1000;
    uint16_t cap = game::kDefaultSlotCap;
};

struct RunResult {
    uint32_t run = 0;
    uint64_t run_seed = 0;
    double mean_elapsed = 0;  // mean escape time per vehicle (t_e so far for a deadlocked one)
    int32_t makespan = 0;     // max escape time (eq. 1's objective)
    uint32_t collisions = 0;  // collision events
    uint16_t slots = 0;
    bool deadlock = false;    // hit the slot cap
};

struct Stat {
    double mean = 0;
    double ci95 = 0;  // half width, normal approximation: 1.96 s / sqrt(n)
    double min = 0;
    double max = 0;
};

struct Summary {
    game::Policy policy;
    uint32_t runs = 0;
    Stat mean_elapsed, makespan, collisions, slots;
    uint32_t deadlocks = 0;
};

// Seed of run r: game::run_seed (firmware/game/run_seed.hpp), shared with the simulator.
using game::run_seed;

const char* policy_name(game::Policy p);
bool parse_policy(const std::string& name, game::Policy& out);

// One run to the end or the cap. trace (may be empty) is called after reset and each slot.
RunResult run_one(const Config& c, game::Policy policy, uint32_t run,
                  const std::function<void(const game::World&)>& trace = {});

// All runs of a batch over `threads` threads; results are in run order, so everything
// derived from them is independent of the thread count. progress(done) is called now and then.
std::vector<RunResult> run_batch(const Config& c, game::Policy policy, unsigned threads,
                                 const std::function<void(uint32_t)>& progress = {});

// What the bench needs of a batch, summed as the runs are made (no per-run results kept).
struct BatchTotals {
    uint32_t runs = 0;
    uint64_t slots = 0;
};
BatchTotals run_batch_totals(const Config& c, game::Policy policy, unsigned threads);

Summary summarize(game::Policy policy, const std::vector<RunResult>& runs);

}  // namespace model
