// Whole runs: termination of the figure configurations, determinism over thread counts,
// identical traces for a seed, CENTRAL's closed-form makespan.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "monte_carlo.hpp"

using namespace game;

namespace {

model::Config config(uint8_t east, uint8_t west, uint32_t runs, uint64_t seed = 11) {
    model::Config c;
    c.params = default_params(Policy::kNoComm, 20);
    c.east = east;
    c.west = west;
    c.runs = runs;
    c.seed = seed;
    return c;
}

std::string trace_of(const model::Config& c, Policy p, uint32_t run) {
    std::ostringstream s;
    model::run_one(c, p, run, [&](const World& w) {
        for (uint8_t i = 0; i < w.size(); ++i)
            s << w.slot() << ',' << int(i) << ',' << w.vehicle(i).x << ',' << int(w.record(i).action) << ','
              << int(w.record(i).collided) << ',' << w.vehicle(i).t_e << '\n';
    });
    return s.str();
}

}  // namespace

TEST(GameRuns, CentralMakespanIsTwoLPlusAllVehicles) {
    // Eastbound first (tie at the queues: larger group, then lowest id), then westbound.
    for (uint8_t n = 1; n <= 5; ++n) {
        for (uint8_t west : {uint8_t(1), n}) {
            const auto r = model::run_one(config(n, west, 1), Policy::kCentral, 0);
            EXPECT_FALSE(r.deadlock);
            EXPECT_EQ(r.makespan, 2 * 20 + n + west) << int(n) << " vs " << int(west);
            EXPECT_EQ(r.collisions, 0u);
        }
    }
}

TEST(GameRuns, FigureConfigurationsTerminate) {
    // Fig. 5 (1 vs 1, all policies but RANDOM) and Fig. 6 (n vs n, n vs 1, n = 1..5).
    // RANDOM without commit is a recurrent random walk that the cap does cut (reported as
    // deadlocks in the figures, see docs/reproduction.md), so it is not in this list.
    for (Policy p : {Policy::kRandomC, Policy::kNoComm, Policy::kTypes, Policy::kState, Policy::kCentral}) {
        const auto s = model::summarize(p, model::run_batch(config(1, 1, 400), p, 2));
        EXPECT_EQ(s.deadlocks, 0u) << model::policy_name(p);
    }
    for (uint8_t n = 1; n <= 5; ++n)
        for (uint8_t west : {uint8_t(1), n})
            for (Policy p : {Policy::kNoComm, Policy::kTypes, Policy::kState, Policy::kCentral}) {
                const auto s = model::summarize(p, model::run_batch(config(n, west, 200), p, 2));
                EXPECT_EQ(s.deadlocks, 0u) << model::policy_name(p) << ' ' << int(n) << " vs " << int(west);
            }
}

// The bench's totals, summed per chunk as the runs are made, are those of the kept runs
// (a batch that is not a whole number of chunks, on 1 and on several threads).
TEST(GameRuns, BatchTotalsAreTheSumsOfTheRuns) {
    const auto c = config(1, 1, 1000, 5);
    for (Policy p : {Policy::kNoComm, Policy::kCentral}) {
        uint64_t slots = 0;
        for (const auto& r : model::run_batch(c, p, 1)) slots += r.slots;
        EXPECT_GT(slots, 1000u);
        for (unsigned t : {1u, 3u}) {
            const model::BatchTotals totals = model::run_batch_totals(c, p, t);
            EXPECT_EQ(totals.runs, c.runs) << model::policy_name(p) << ' ' << t;
            EXPECT_EQ(totals.slots, slots) << model::policy_name(p) << ' ' << t;
        }
    }
}

TEST(GameRuns, SameSeedSameResultsOnOneAndManyThreads) {
    const auto c = config(3, 3, 700, 99);
    for (Policy p : {Policy::kRandomC, Policy::kNoComm, Policy::kTypes}) {
        const auto one = model::run_batch(c, p, 1);
        for (unsigned t : {2u, 3u, 5u}) {
            const auto many = model::run_batch(c, p, t);
            ASSERT_EQ(one.size(), many.size());
            for (size_t i = 0; i < one.size(); ++i) {
                EXPECT_EQ(one[i].run_seed, many[i].run_seed);
                EXPECT_EQ(one[i].makespan, many[i].makespan);
                EXPECT_EQ(one[i].mean_elapsed, many[i].mean_elapsed);
                EXPECT_EQ(one[i].collisions, many[i].collisions);
            }
        }
    }
}

TEST(GameRuns, SameSeedSameTraceDifferentSeedDifferentTrace) {
    const auto c = config(2, 2, 1, 5);
    EXPECT_EQ(trace_of(c, Policy::kNoComm, 3), trace_of(c, Policy::kNoComm, 3));
    bool differs = false;
    for (uint32_t r = 4; r < 10 && !differs; ++r) differs = trace_of(c, Policy::kNoComm, 3) != trace_of(c, Policy::kNoComm, r);
    EXPECT_TRUE(differs);
}

TEST(GameRuns, CapIsReportedAsDeadlock) {
    auto c = config(1, 1, 1);
    c.cap = 5;
    const auto r = model::run_one(c, Policy::kNoComm, 0);
    EXPECT_TRUE(r.deadlock);
    EXPECT_EQ(r.slots, 5);
}
