// Native robots in the alley world (host-sim/run/alley_run.hpp): several alleys of native
// nodes in one process give each the trace it gives alone, so no firmware state is shared
// between nodes (a driver or the application keeping a global would mix the robots' data:
// ranger samples, slot clocks, radio queues, game memory).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run/alley_run.hpp"
#include "scenario/scenario.hpp"
#include "fleet/simulation.hpp"

namespace {

// Two different games: other seeds, levels, group sizes, ids and channels.
const char* kAlleyA = R"(
name = "A"
seed = 2
[network]
beacon_runner = "native"
[[robot]]
id = 1
group = "E"
level = "TYPES"
runner = "native"
[[robot]]
id = 2
group = "W"
level = "TYPES"
runner = "native"
)";

const char* kAlleyB = R"(
name = "B"
seed = 7
[network]
channel = 15
beacon_id = 250
beacon_runner = "native"
[[robot]]
id = 11
group = "E"
level = "RANDOM-C"
runner = "native"
[[robot]]
id = 12
group = "E"
level = "RANDOM-C"
runner = "native"
[[robot]]
id = 13
group = "W"
level = "RANDOM-C"
runner = "native"
)";

sim::AlleyRunOptions quiet() {
    sim::AlleyRunOptions o;
    o.progress = false;
    return o;
}

}  // namespace

TEST(NativeAlleys, SideBySideInOneProcessEachGivesItsOwnTrace) {
    const sim::Scenario a = sim::parse_scenario(kAlleyA, "A.toml");
    const sim::Scenario b = sim::parse_scenario(kAlleyB, "B.toml");
    const sim::AlleyRunResult alone_a = sim::run_alley(a, quiet());
    const sim::AlleyRunResult alone_b = sim::run_alley(b, quiet());
    ASSERT_TRUE(alone_a.all_escaped);
    ASSERT_TRUE(alone_b.all_escaped);
    ASSERT_NE(alone_a.trace_csv, alone_b.trace_csv);
    const auto both = sim::run_alleys({a, b}, quiet());
    ASSERT_EQ(both.size(), 2u);
    EXPECT_EQ(both[0].trace_csv, alone_a.trace_csv);
    EXPECT_EQ(both[1].trace_csv, alone_b.trace_csv);
    for (size_t i = 0; i < both[1].robots.size(); ++i) {
        EXPECT_EQ(both[1].robots[i].runner, "native");
        EXPECT_EQ(both[1].robots[i].elapsed, alone_b.robots[i].elapsed) << "robot " << both[1].robots[i].id;
    }
    EXPECT_EQ(both[0].position_mismatches + both[1].position_mismatches, 0);
}

TEST(NativeAlleys, NodeIdsMustDifferAcrossAlleys) {
    const sim::Scenario a = sim::parse_scenario(kAlleyA, "A.toml");
    EXPECT_THROW(sim::run_alleys({a, a}, quiet()), sim::SimError);
}
