// The contract's world rules: sensing, every move-resolution rule, queues and escape.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "game/world.hpp"

using namespace game;

namespace {

// L = 10, k = 10; ids: east 0..ne-1, west ne..; vehicles are then placed by cell.
struct Alley {
    World w;
    Action act[kMaxVehicles] = {};
    Alley(uint8_t ne, uint8_t nw) {
        Params p = default_params(Policy::kRandom, 10);
        EXPECT_TRUE(w.reset(p, ne, nw, 1));
    }
    // Puts vehicle i at a cell (east: x = cell, west: x = L-1-cell).
    void at_cell(uint8_t i, int cell) {
        const Vehicle& v = w.vehicle(i);
        w.place(i, int16_t(v.group == Group::kEast ? cell : 9 - cell), 0);
    }
    int cell(uint8_t i) const { return w.cell_of(w.vehicle(i)); }
    int x(uint8_t i) const { return w.vehicle(i).x; }
    int32_t t_e(uint8_t i) const { return w.vehicle(i).t_e; }
    void go() { w.resolve(act); }
};

}  // namespace

TEST(GameWorld, ResetQueuesEveryone) {
    World w;
    ASSERT_TRUE(w.reset(default_params(Policy::kNoComm), 3, 2, 5));
    EXPECT_EQ(w.vehicle(0).x, -1);
    EXPECT_EQ(w.vehicle(2).x, -3);
    EXPECT_EQ(w.vehicle(3).group, Group::kWest);
    EXPECT_EQ(w.vehicle(3).x, -1);
    EXPECT_EQ(w.cell_of(w.vehicle(3)), 20);  // a west queue head sits at virtual cell L
    EXPECT_FALSE(w.reset(default_params(Policy::kNoComm), 0, 0, 5));
    EXPECT_TRUE(w.reset(default_params(Policy::kNoComm), kMaxVehicles / 2, kMaxVehicles - kMaxVehicles / 2, 5));
    EXPECT_FALSE(w.reset(default_params(Policy::kNoComm), kMaxVehicles / 2 + 1, kMaxVehicles - kMaxVehicles / 2, 5));
    Params bad = default_params(Policy::kNoComm);
    bad.w2 = 0;
    EXPECT_FALSE(w.reset(bad, 1, 1, 5));
}

TEST(GameWorld, SensingNearestAheadWithinRangeNotQueued) {
    Alley a(2, 2);  // E0 E1 W2 W3
    a.at_cell(0, 3);
    a.at_cell(1, 0);
    a.at_cell(2, 5);
    uint8_t d;
    EXPECT_EQ(a.w.sense(0, d), 2);  // E0 at 3 sees W2 at 5
    EXPECT_EQ(d, 2);
    EXPECT_EQ(a.w.sense(1, d), World::kNone);  // E0 is 3 cells ahead: beyond D = 2
    EXPECT_EQ(d, 0);
    a.at_cell(1, 2);
    EXPECT_EQ(a.w.sense(1, d), 0);  // the nearest: its mate, not the west vehicle behind it
    EXPECT_EQ(d, 1);
    EXPECT_EQ(a.w.sense(2, d), 0);  // W2 at 5 heading west sees E0 at 3
    // W3 is queued (virtual cell 10): nobody senses it, and it senses W2? no: 5 cells away
    a.at_cell(0, 9);
    EXPECT_EQ(a.w.sense(0, d), World::kNone);
    EXPECT_EQ(a.w.sense(3, d), World::kNone);
    // a queue head senses the alley's first D cells
    Alley b(1, 1);
    b.at_cell(1, 1);
    EXPECT_EQ(b.w.sense(0, d), 1);
    EXPECT_EQ(d, 2);
}

TEST(GameWorld, SwapCollides) {
    Alley a(1, 1);
    a.at_cell(0, 4);
    a.at_cell(1, 5);
    a.act[0] = a.act[1] = kForward;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.cell(1), 5);
    EXPECT_EQ(a.t_e(0), 11);  // 1 slot + k
    EXPECT_EQ(a.t_e(1), 11);
    EXPECT_EQ(a.w.collision_events(), 1u);
}

TEST(GameWorld, TwoMoversIntoAnEmptyCellCollide) {
    Alley a(1, 1);
    a.at_cell(0, 4);
    a.at_cell(1, 6);
    a.act[0] = a.act[1] = kForward;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.cell(1), 6);
    EXPECT_EQ(a.t_e(0), 11);
    EXPECT_EQ(a.w.record(1).collided, 1);
}

TEST(GameWorld, ForwardIntoAWaiterIsBlockedAtNoCost) {
    Alley a(1, 1);
    a.at_cell(0, 4);
    a.at_cell(1, 5);
    a.act[0] = kForward;
    a.act[1] = kWait;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.t_e(0), 1);
    EXPECT_EQ(a.t_e(1), 1);
    EXPECT_EQ(a.w.collision_events(), 0u);
    EXPECT_FALSE(a.w.record(0).moved);
}

TEST(GameWorld, BackwardIntoTheVehicleBehindIsABump) {
    Alley a(2, 0);
    a.at_cell(0, 4);
    a.at_cell(1, 3);
    a.act[0] = kBack;
    a.act[1] = kWait;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.cell(1), 3);
    EXPECT_EQ(a.t_e(0), 11);
    EXPECT_EQ(a.t_e(1), 11);  // a collision for both
}

TEST(GameWorld, ChainsMoveWhenTheHeadMoves) {
    Alley a(3, 0);
    a.at_cell(0, 4);
    a.at_cell(1, 3);
    a.at_cell(2, 2);
    a.act[0] = a.act[1] = a.act[2] = kForward;
    a.go();
    EXPECT_EQ(a.cell(0), 5);
    EXPECT_EQ(a.cell(1), 4);
    EXPECT_EQ(a.cell(2), 3);
    // backward chain
    a.act[0] = a.act[1] = a.act[2] = kBack;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.cell(2), 2);
    EXPECT_EQ(a.w.collision_events(), 0u);
}

TEST(GameWorld, ChainBehindABlockedHeadIsBlocked) {
    Alley a(2, 1);
    a.at_cell(0, 4);
    a.at_cell(1, 3);
    a.at_cell(2, 5);  // west vehicle waiting in front
    a.act[0] = a.act[1] = kForward;
    a.act[2] = kWait;
    a.go();
    EXPECT_EQ(a.cell(0), 4);
    EXPECT_EQ(a.cell(1), 3);
    EXPECT_EQ(a.w.collision_events(), 0u);
}

// The chain rule (docs/game-model.md): E0 backs into E1, which backs into cell 4 as E2 comes
// forward into it, while W3 comes forward into the cell E0 leaves. E1 is in two collisions (the
// shared cell with E2, E0's bump), E0 and E2 in one each; W3's move is blocked at no cost, so
// it is no collision for E0 either.
TEST(GameWorld, ChainOfThreeCountsEachCollisionForBothAndTheBlockedMoverForNone) {
    Alley a(3, 1);
    a.at_cell(0, 6);
    a.at_cell(1, 5);
    a.at_cell(2, 3);
    a.at_cell(3, 7);
    a.act[0] = a.act[1] = kBack;
    a.act[2] = a.act[3] = kForward;
    a.go();
    const int cells[] = {6, 5, 3, 7}, collided[] = {1, 2, 1, 0};
    for (uint8_t i = 0; i < 4; ++i) {
        EXPECT_EQ(a.cell(i), cells[i]) << "vehicle " << int(i);
        EXPECT_EQ(a.w.record(i).collided, collided[i]) << "vehicle " << int(i);
        EXPECT_EQ(a.t_e(i), 1 + 10 * collided[i]) << "vehicle " << int(i);
    }
    EXPECT_EQ(a.w.collision_events(), 2u);
}

// A longer chain backing into a waiter: every link is one bump, for the two bodies it joins,
// so no vehicle is in more than two collisions in a slot.
TEST(GameWorld, ChainOfFourBackingIntoAWaiterIsOneBumpPerLink) {
    Alley a(4, 1);
    for (uint8_t i = 0; i < 4; ++i) a.at_cell(i, 6 - i);
    a.at_cell(4, 7);
    a.act[0] = a.act[1] = a.act[2] = kBack;
    a.act[3] = kWait;
    a.act[4] = kForward;
    a.go();
    const int collided[] = {1, 2, 2, 1, 0};
    for (uint8_t i = 0; i < 5; ++i) {
        EXPECT_EQ(a.cell(i), i < 4 ? 6 - i : 7) << "vehicle " << int(i);
        EXPECT_EQ(a.w.record(i).collided, collided[i]) << "vehicle " << int(i);
    }
    EXPECT_EQ(a.w.collision_events(), 3u);
}

TEST(GameWorld, ForwardBehindACollidingVehicleIsBlocked) {
    Alley a(2, 1);
    a.at_cell(0, 4);
    a.at_cell(1, 3);
    a.at_cell(2, 6);
    a.act[0] = a.act[1] = a.act[2] = kForward;  // E0 and W2 collide in cell 5
    a.go();
    EXPECT_EQ(a.cell(1), 3);
    EXPECT_EQ(a.t_e(1), 1);
    EXPECT_EQ(a.t_e(0), 11);
}

TEST(GameWorld, QueueEntryAndTheNextMovesUp) {
    Alley a(2, 0);
    a.act[0] = kForward;  // head enters cell 0
    a.go();
    EXPECT_EQ(a.x(0), 0);
    EXPECT_EQ(a.x(1), -1);
    EXPECT_EQ(a.t_e(1), 1);  // queued vehicles age too
    // the new head follows its mate (chain through the entrance)
    a.act[0] = a.act[1] = kForward;
    a.go();
    EXPECT_EQ(a.x(0), 1);
    EXPECT_EQ(a.x(1), 0);
}

TEST(GameWorld, ReturnToTheQueueHead) {
    Alley a(2, 0);
    a.at_cell(0, 0);
    a.w.place(1, -1, 0);
    a.act[0] = kBack;
    a.act[1] = kWait;
    a.go();
    EXPECT_EQ(a.x(0), -1);
    EXPECT_EQ(a.x(1), -2);
    EXPECT_EQ(a.w.collision_events(), 0u);
}

TEST(GameWorld, HeadEnteringWhileTheOccupantLeavesThroughTheEntranceCollides) {
    Alley a(2, 0);
    a.at_cell(0, 0);
    a.w.place(1, -1, 0);
    a.act[0] = kBack;
    a.act[1] = kForward;
    a.go();
    EXPECT_EQ(a.x(0), 0);
    EXPECT_EQ(a.x(1), -1);
    EXPECT_EQ(a.t_e(0), 11);
    EXPECT_EQ(a.t_e(1), 11);
    // an opponent escaping through our entrance while our head enters: the same
    Alley b(1, 1);
    b.at_cell(1, 0);  // west vehicle at cell 0 (x = 9)
    b.act[0] = kForward;
    b.act[1] = kForward;
    b.go();
    EXPECT_EQ(b.x(0), -1);
    EXPECT_EQ(b.x(1), 9);
    EXPECT_EQ(b.w.collision_events(), 1u);
}

TEST(GameWorld, EscapeFreesTheCellAndStopsTheClock) {
    Alley a(1, 1);
    a.at_cell(1, 0);  // west vehicle about to escape; east head waits
    a.act[0] = kWait;
    a.act[1] = kForward;
    a.go();
    EXPECT_TRUE(a.w.vehicle(1).escaped);
    EXPECT_EQ(a.t_e(1), 1);
    a.act[0] = kForward;
    a.go();
    EXPECT_EQ(a.x(0), 0);
    EXPECT_EQ(a.t_e(1), 1);  // no ageing after escape
    EXPECT_EQ(a.t_e(0), 2);
}

TEST(GameWorld, QueueHeadHasNoBack) {
    Alley a(1, 0);
    a.act[0] = kBack;
    a.go();
    EXPECT_EQ(a.x(0), -1);
    EXPECT_EQ(a.w.record(0).action, kWait);
}

TEST(GameWorld, LoneVehicleEscapesAtLPlusOne) {
    World w;
    ASSERT_TRUE(w.reset(default_params(Policy::kNoComm, 20), 1, 0, 3));
    while (!w.done()) w.step();
    EXPECT_EQ(w.vehicle(0).t_e, 21);
    EXPECT_EQ(w.slot(), 21);
}

namespace {

// What a vehicle's game state is: place, clock, collisions, memory and random stream.
auto state_of(const Vehicle& v) {
    return std::make_tuple(v.x, v.t_e, v.collisions, v.escaped, v.memory.flags, v.memory.game_x,
                           v.memory.yield_x, v.rng.state());
}

auto fields_of(const SlotRecord& r) {
    return std::make_tuple(r.active, r.acted, r.action, r.sensed_d, r.collided, r.moved);
}

// The same game state: slot, clocks, places, memories and random streams of every vehicle.
void expect_same_states(const World& a, const World& b) {
    ASSERT_EQ(a.slot(), b.slot());
    ASSERT_EQ(a.done(), b.done());
    ASSERT_EQ(a.collision_events(), b.collision_events());
    for (uint8_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(state_of(a.vehicle(i)), state_of(b.vehicle(i))) << "vehicle " << int(i);
}

// The same state and the same record of the last slot played.
void expect_same_worlds(const World& a, const World& b) {
    expect_same_states(a, b);
    for (uint8_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(fields_of(a.record(i)), fields_of(b.record(i))) << "record of vehicle " << int(i);
}

}  // namespace

TEST(GameWorld, StepManyIsStepRepeated) {
    // The free-flow shortcut must change nothing: final states, clocks, streams, memories.
    const Policy policies[] = {Policy::kRandom, Policy::kRandomC, Policy::kNoComm,
                               Policy::kTypes,  Policy::kState,   Policy::kCentral};
    const uint8_t sizes[][2] = {{1, 1}, {2, 2}, {3, 1}, {1, 4}, {5, 5}, {2, 0}};
    for (Policy pol : policies)
        for (const auto& n : sizes)
            for (int16_t D : {1, 2, 3})
                for (int16_t L : {7, 20})
                    for (uint64_t seed = 0; seed < 12; ++seed) {
                        Params p = default_params(pol, L);
                        p.D = D;
                        World a, b;
                        ASSERT_TRUE(a.reset(p, n[0], n[1], seed));
                        ASSERT_TRUE(b.reset(p, n[0], n[1], seed));
                        while (!a.done() && a.slot() < 600) a.step();
                        b.step_many(600);
                        expect_same_states(a, b);  // step_many() keeps no records
                    }
}


TEST(GameWorld, PairPathResolvesAsTheGeneralRules) {
    // Every place of the two (queue head, alley, escaped) and every pair of actions.
    Params p = default_params(Policy::kRandom, 6);
    p.k = 4;
    for (bool collision_in_elapsed : {true, false})
        for (int16_t xe = -1; xe <= p.L; ++xe)
            for (int16_t xw = -1; xw <= p.L; ++xw)
                for (int ae = -1; ae <= 1; ++ae)
                    for (int aw = -1; aw <= 1; ++aw) {
                        World pair, general;
                        general.set_pair_path(false);
                        for (World* w : {&pair, &general}) {
                            ASSERT_TRUE(w->reset(p, 1, 1, 3));
                            Readings r;
                            r.collision_in_elapsed = collision_in_elapsed;
                            w->set_readings(r);
                            w->place(0, xe, 7);
                            w->place(1, xw, 9);
                        }
                        if (p.L - 1 - xe - xw < 1 && xe < p.L && xw < p.L) continue;  // one cell, or passed: no such place
                        const Action act[2] = {Action(ae), Action(aw)};
                        pair.resolve(act);
                        general.resolve(act);
                        SCOPED_TRACE(testing::Message() << xe << ' ' << xw << ' ' << ae << ' ' << aw);
                        expect_same_worlds(pair, general);
                    }
}

TEST(GameWorld, PairPathRunsAsTheGeneralRules) {
    // Whole one-vs-one runs, slot by slot and in free-flow steps, under every policy and reading.
    const Policy policies[] = {Policy::kRandom, Policy::kRandomC, Policy::kNoComm,
                               Policy::kTypes,  Policy::kState,   Policy::kCentral};
    for (Policy pol : policies)
        for (int16_t D : {1, 2, 3})
            for (int readings = 0; readings < 4; ++readings)
                for (uint64_t seed = 0; seed < 40; ++seed) {
                    Params p = default_params(pol, 12);
                    p.D = D;
                    Readings r;
                    r.stall_rule = readings != 1;
                    r.commit_rule = readings != 2;
                    r.collision_in_elapsed = readings != 3;
                    World pair, general, pair_many, general_many;
                    general.set_pair_path(false);
                    general_many.set_pair_path(false);
                    for (World* w : {&pair, &general, &pair_many, &general_many}) {
                        ASSERT_TRUE(w->reset(p, 1, 1, seed));
                        w->set_readings(r);
                    }
                    while (!general.done() && general.slot() < 400) {
                        general.step();
                        pair.step();
                        expect_same_worlds(pair, general);
                    }
                    ASSERT_TRUE(pair.done() || pair.slot() == 400);
                    while (!general_many.done() && general_many.slot() < 400) {
                        const uint16_t most = uint16_t(std::min(7, 400 - general_many.slot()));
                        general_many.step_many(most);
                        pair_many.step_many(most);
                        ASSERT_EQ(pair_many.slot(), general_many.slot());
                        ASSERT_EQ(pair_many.vehicle(0).rng.state(), general_many.vehicle(0).rng.state());
                    }
                    for (uint8_t i = 0; i < 2; ++i) {
                        ASSERT_EQ(pair_many.vehicle(i).t_e, pair.vehicle(i).t_e);
                        ASSERT_EQ(pair_many.vehicle(i).x, pair.vehicle(i).x);
                    }
                }
}
