// The readings other than the contract's (game::Readings, alley-model --stall-rule,
// --commit-rule, --collision-cost-in; docs/reproduction.md): each does what it says, and only that.
#include <gtest/gtest.h>

#include <vector>

#include "monte_carlo.hpp"

using namespace game;

namespace {

model::Config config(const Readings& r, uint32_t runs = 300) {
    model::Config c;
    c.params = default_params(Policy::kNoComm, 20);
    c.readings = r;
    c.runs = runs;
    c.seed = 5;
    return c;
}

// One slot of one vehicle, as the trace callback sees it.
struct Row {
    int16_t x;
    int32_t t_e;
    uint8_t d, collided;
    Action action;
    bool active;
};

// Per run, per vehicle, its rows from slot 1 on.
std::vector<std::vector<Row>> rows_of(const model::Config& c, Policy p, uint32_t run) {
    std::vector<std::vector<Row>> rows(2);
    model::run_one(c, p, run, [&](const World& w) {
        if (w.slot() == 0) return;
        for (uint8_t i = 0; i < w.size(); ++i) {
            const auto& rec = w.record(i);
            rows[i].push_back(Row{w.vehicle(i).x, w.vehicle(i).t_e, rec.sensed_d, rec.collided, rec.action, rec.active});
        }
    });
    return rows;
}

// Slots in which a vehicle in the alley waits in the game where it waited in its previous slot at
// the same x, sensing the object at the same distance: the standstill R1 is there to break.
int repeated_standstills(const model::Config& c) {
    int n = 0;
    for (uint32_t run = 0; run < c.runs; ++run)
        for (const auto& v : rows_of(c, Policy::kNoComm, run))
            for (size_t s = 1; s < v.size(); ++s) {
                const Row &a = v[s - 1], &b = v[s];
                // x is after the slot's move: a waited at b's x (a stay), then b decided there
                if (a.action == kWait && a.d != 0 && b.d == a.d && b.x == a.x && s >= 2 && v[s - 2].x == a.x &&
                    a.x >= 0 && b.action == kWait)
                    ++n;
            }
    return n;
}

}  // namespace

TEST(GameReadings, TheDefaultIsTheContract) {
    const Readings r;
    EXPECT_TRUE(r.stall_rule && r.commit_rule && r.collision_in_elapsed);
}

TEST(GameReadings, CollisionCostInThePayoffsOnlyCountsSlots) {
    Readings only_payoffs;
    only_payoffs.collision_in_elapsed = false;
    int collisions = 0;
    for (const bool contract : {true, false}) {
        const model::Config c = config(contract ? Readings{} : only_payoffs, 100);
        for (uint32_t run = 0; run < c.runs; ++run)
            for (const auto& v : rows_of(c, Policy::kRandomC, run))
                for (size_t s = 1; s < v.size(); ++s) {
                    if (!v[s].active) break;
                    const int k = contract ? c.params.k : 0;
                    ASSERT_EQ(v[s].t_e - v[s - 1].t_e, 1 + k * v[s].collided) << "run " << run << " slot " << s;
                    collisions += contract ? 0 : v[s].collided;
                }
    }
    EXPECT_GT(collisions, 0) << "no collision seen: the test would not notice k in the elapsed time";
}

TEST(GameReadings, WithoutTheStallRuleStandstillsRepeat) {
    Readings no_stall;
    no_stall.stall_rule = false;
    EXPECT_EQ(repeated_standstills(config(Readings{})), 0);
    EXPECT_GT(repeated_standstills(config(no_stall)), 0);
}

TEST(GameReadings, CommitRuleOffLeavesRandomCAlone) {
    Readings no_commit;
    no_commit.commit_rule = false;
    const auto contract = model::summarize(Policy::kRandomC, model::run_batch(config(Readings{}), Policy::kRandomC, 2));
    const auto off = model::summarize(Policy::kRandomC, model::run_batch(config(no_commit), Policy::kRandomC, 2));
    EXPECT_EQ(contract.mean_elapsed.mean, off.mean_elapsed.mean);
    const auto game_on = model::summarize(Policy::kNoComm, model::run_batch(config(Readings{}), Policy::kNoComm, 2));
    const auto game_off = model::summarize(Policy::kNoComm, model::run_batch(config(no_commit), Policy::kNoComm, 2));
    EXPECT_GT(game_off.mean_elapsed.mean, game_on.mean_elapsed.mean);   // the game's yields no longer hold
}
