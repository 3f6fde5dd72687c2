// host-sim's physical alley: motors, bodies, queues, the IR ranger's output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "board.hpp"
#include "drivers/gp2y0a21_curve.hpp"
#include "drivers/ir_ranger.hpp"
#include "world/alley_world.hpp"

using namespace world;

namespace {
constexpr double kDt = 0.001;

void drive(Robot& r, int dir, uint8_t duty) {
    r.drive.dir_left = r.drive.dir_right = int8_t(dir);
    r.drive.duty_left = r.drive.duty_right = duty;
}

// Plays the firmware's move profile (board::RobotMechanics) into the world.
void move_one_cell(AlleyWorld& w, int i, int dir) {
    using M = board::RobotMechanics;
    const double step = M::kRampStepMs / 1000.0;
    const double total = M::kCellTravelMs / 1000.0;
    const double cruise = total - (2 * M::kRampSteps - 1) * step;
    auto run = [&](double seconds) {
        for (int k = 0; k < int(std::lround(seconds / kDt)); ++k) w.step(kDt);
    };
    for (int s = 1; s <= M::kRampSteps; ++s) {
        drive(w.robot(i), dir, uint8_t(M::kCruiseDuty * s / M::kRampSteps));
        run(s < M::kRampSteps ? step : step + cruise);
    }
    for (int s = M::kRampSteps - 1; s >= 0; --s) {
        drive(w.robot(i), dir, uint8_t(M::kCruiseDuty * s / M::kRampSteps));
        if (s > 0) run(step);
    }
    run(0.5);  // coast to rest
}
}  // namespace

TEST(AlleyWorld, MotorReachesItsSteadySpeedFirstOrder) {
    AlleyWorld w(WorldParams{});
    const int r = w.add_robot(1, Heading::East);
    // 102 rpm with a 65 mm wheel is 347 mm/s with no load; the load takes 2 %.
    EXPECT_NEAR(w.steady_speed_mm_s(255), 347.2 * (1 - 0.02), 1.0);
    drive(w.robot(r), 1, 255);
    const double tau = w.params().motor.time_constant_s;
    for (int k = 0; k < int(tau / kDt); ++k) w.step(kDt);
    EXPECT_NEAR(w.robot(r).speed_left / w.steady_speed_mm_s(255), 1 - std::exp(-1.0), 0.02);  // 63 % after tau
}

TEST(AlleyWorld, TheFirmwaresCalibratedMoveCoversOneCell) {
    // board::RobotMechanics::kCellTravelMs must move the robot one cell in this motor model.
    AlleyWorld w(WorldParams{});
    const int r = w.add_robot(1, Heading::East);
    w.robot(r).place = Place::InAlley;
    w.robot(r).x_mm = 5 * 450 + 225;
    move_one_cell(w, r, +1);
    EXPECT_NEAR(w.robot(r).x_mm, 6 * 450 + 225, 25) << "recalibrate kCellTravelMs";
    move_one_cell(w, r, -1);
    EXPECT_NEAR(w.robot(r).x_mm, 5 * 450 + 225, 25);
    EXPECT_EQ(w.passed_distance(r), 5);
}

TEST(AlleyWorld, QueuesEntranceAndEscape) {
    WorldParams p;
    p.cells = 3;
    AlleyWorld w(p);
    const int e1 = w.add_robot(1, Heading::East), e2 = w.add_robot(2, Heading::East);
    const int w1 = w.add_robot(3, Heading::West);
    EXPECT_EQ(w.passed_distance(e1), -1);
    EXPECT_EQ(w.passed_distance(e2), -2);
    EXPECT_EQ(w.passed_distance(w1), -1);
    EXPECT_EQ(w.cell_of(w1), 3);  // the virtual cell L outside the west-bound entrance
    move_one_cell(w, e1, +1);
    EXPECT_EQ(w.robot(e1).place, Place::InAlley);
    EXPECT_EQ(w.passed_distance(e1), 0);
    EXPECT_EQ(w.passed_distance(e2), -1);  // now the head of its queue
    move_one_cell(w, e1, -1);               // back out of the entrance
    EXPECT_EQ(w.robot(e1).place, Place::Queued);
    EXPECT_EQ(w.passed_distance(e1), -1);
    for (int c = 0; c < 4; ++c) move_one_cell(w, w1, +1);
    EXPECT_EQ(w.robot(w1).place, Place::Escaped);
    EXPECT_EQ(w.passed_distance(w1), 3);
}

TEST(AlleyWorld, RangerSeesTheNearestBodyAheadOnlyInTheAlley) {
    AlleyWorld w(WorldParams{});
    const int a = w.add_robot(1, Heading::East), b = w.add_robot(2, Heading::West);
    EXPECT_LT(w.gap_ahead_mm(a), 0);  // b waits in its bay: out of view
    w.robot(a).place = w.robot(b).place = Place::InAlley;
    w.robot(a).x_mm = 10 * 450 + 225;
    w.robot(b).x_mm = 12 * 450 + 225;  // two cells ahead, facing
    EXPECT_NEAR(w.gap_ahead_mm(a), 600, 1e-9);
    EXPECT_NEAR(w.gap_ahead_mm(b), 600, 1e-9);
    EXPECT_EQ(w.ir_millivolts(a), drivers::gp2y0a21::millivolts_at(600));
    // What the firmware's ranger makes of it: the object two cells ahead.
    using M = board::RobotMechanics;
    const auto r = drivers::range_from_millivolts(w.ir_millivolts(a));
    EXPECT_EQ(drivers::cells_ahead(r, M::kCellMm, M::kBodyLengthMm), 2);
    w.robot(b).x_mm = 11 * 450 + 225;
    EXPECT_EQ(drivers::cells_ahead(drivers::range_from_millivolts(w.ir_millivolts(a)), M::kCellMm, M::kBodyLengthMm), 1);
    // Behind is not ahead.
    EXPECT_LT(w.gap_ahead_mm(a) , 1000);
    w.robot(b).x_mm = 5 * 450;
    EXPECT_LT(w.gap_ahead_mm(a), 0);
    EXPECT_LT(w.ir_millivolts(a), drivers::gp2y0a21::millivolts_at(800));  // reads as "nothing within 80 cm"
}

TEST(AlleyWorld, NoiseIsSeededAndBounded) {
    WorldParams p;
    p.ir_noise_mv = 20;
    AlleyWorld a(p), b(p);
    for (AlleyWorld* w : {&a, &b}) {
        w->add_robot(1, Heading::East);
        w->add_robot(2, Heading::West);
        w->robot(0).place = w->robot(1).place = Place::InAlley;
        w->robot(0).x_mm = 1000;
        w->robot(1).x_mm = 1700;
    }
    double sum = 0;
    for (int k = 0; k < 2000; ++k) {
        const uint16_t va = a.ir_millivolts(0);
        EXPECT_EQ(va, b.ir_millivolts(0));  // same seed, same noise
        sum += va;
    }
    EXPECT_NEAR(sum / 2000, drivers::gp2y0a21::millivolts_at(400), 3);
}

TEST(AlleyWorld, BodiesBumpAndStop) {
    AlleyWorld w(WorldParams{});
    const int a = w.add_robot(1, Heading::East), b = w.add_robot(2, Heading::West);
    w.robot(a).place = w.robot(b).place = Place::InAlley;
    w.robot(a).x_mm = 10 * 450 + 225;
    w.robot(b).x_mm = 12 * 450 + 225;
    drive(w.robot(a), 1, 200);
    drive(w.robot(b), 1, 200);  // head on, into the same cell
    bool bumped = false;
    for (int k = 0; k < 3000 && !bumped; ++k) {
        w.step(kDt);
        bumped = w.robot(a).bumper;
    }
    ASSERT_TRUE(bumped);
    EXPECT_TRUE(w.robot(b).bumper);
    EXPECT_NEAR(w.robot(b).x_mm - w.robot(a).x_mm, 300, 1e-6);  // touching, not overlapping
    EXPECT_EQ(w.robot(a).contacts, 1u);
    EXPECT_TRUE(w.robot(a).bumper_front && w.robot(b).bumper_front);   // head on: both fronts
    EXPECT_FALSE(w.robot(a).bumper_rear || w.robot(b).bumper_rear);
}

// Touching without closing in holds nobody: a robot driving off with the one behind it
// touching its rear (both at the same speed) moves on. (Both used to stop every step.)
TEST(AlleyWorld, ARobotDrivingOffIsNotHeldByTheOneTouchingItsRear) {
    AlleyWorld w(WorldParams{});
    const int front = w.add_robot(1, Heading::East), back = w.add_robot(2, Heading::East);
    for (int i : {front, back}) w.robot(i).place = Place::InAlley;
    w.robot(front).x_mm = 8 * 450 + 225;
    w.robot(back).x_mm = w.robot(front).x_mm - 300;   // touching
    drive(w.robot(front), 1, 255);
    drive(w.robot(back), 1, 255);
    for (int k = 0; k < 500; ++k) w.step(kDt);
    EXPECT_GT(w.robot(front).x_mm - (8 * 450 + 225), 100.0);
    EXPECT_GT(w.robot(back).x_mm - (8 * 450 + 225 - 300), 100.0);
}

// The contract counts a collision per end: a robot backing into a mate that comes forward,
// while the mate in front backs into it, is hit at both ends and must see both bumpers.
TEST(AlleyWorld, EachEndHasItsBumper) {
    AlleyWorld w(WorldParams{});
    const int front = w.add_robot(1, Heading::East), mid = w.add_robot(2, Heading::East),
              back = w.add_robot(3, Heading::East);
    for (int i : {front, mid, back}) w.robot(i).place = Place::InAlley;
    w.robot(front).x_mm = 8 * 450 + 225;
    w.robot(mid).x_mm = 7 * 450 + 225;
    w.robot(back).x_mm = 5 * 450 + 225;
    drive(w.robot(front), -1, 255);   // backs into mid's cell
    drive(w.robot(mid), -1, 255);     // backs into the empty cell 6
    drive(w.robot(back), 1, 255);     // comes forward into cell 6
    bool mid_front = false, mid_rear = false, front_front = false, front_rear = false, back_front = false,
         back_rear = false;
    for (int k = 0; k < 3000; ++k) {
        w.step(kDt);
        mid_front |= w.robot(mid).bumper_front;
        mid_rear |= w.robot(mid).bumper_rear;
        front_front |= w.robot(front).bumper_front;
        front_rear |= w.robot(front).bumper_rear;
        back_front |= w.robot(back).bumper_front;
        back_rear |= w.robot(back).bumper_rear;
    }
    EXPECT_TRUE(mid_front && mid_rear);
    EXPECT_TRUE(front_rear && !front_front);
    EXPECT_TRUE(back_front && !back_rear);
}

TEST(AlleyWorld, AQueueHeadStoppedJustOutOfItsBayIsMetByARobotBackingOut) {
    // The contract's entrance swap: the head starts in, stops on its ranger 20 mm out of its bay;
    // the robot in the entrance cell backs out into it. They must touch, not pass through.
    AlleyWorld w(WorldParams{});
    const int leaving = w.add_robot(1, Heading::East);
    w.robot(leaving).place = Place::InAlley;
    w.robot(leaving).x_mm = 225;   // cell 0
    const int head = w.add_robot(2, Heading::East);   // queued: bay 0, one cell outside
    ASSERT_EQ(w.passed_distance(head), -1);
    w.robot(head).x_mm += 20;      // stopped 20 mm out, drive off
    EXPECT_TRUE(w.on_track(head));
    EXPECT_FALSE(w.on_track(w.add_robot(3, Heading::West)));   // the other queue's head, in its bay
    bool touched = false;
    drive(w.robot(leaving), -1, 200);
    for (int k = 0; k < 1000 && !touched; ++k) {
        w.step(kDt);
        touched = w.robot(head).bumper && w.robot(leaving).bumper;
    }
    EXPECT_TRUE(touched);
    EXPECT_GT(w.robot(leaving).x_mm - w.robot(head).x_mm, 299.0);
}

TEST(AlleyWorld, AWorldAtRestStillSeesWhatIsChangedFromOutside) {
    // A step from the state the last one left at rest is skipped; a robot moved by hand since
    // (robot(i) for writing) must be stepped again: here into its neighbour, so both bumpers close.
    AlleyWorld w(WorldParams{});
    const int a = w.add_robot(1, Heading::East), b = w.add_robot(2, Heading::West);
    w.robot(a).place = w.robot(b).place = Place::InAlley;
    w.robot(a).x_mm = 5 * 450 + 225;
    w.robot(b).x_mm = 9 * 450 + 225;
    for (int k = 0; k < 10; ++k) w.step(kDt);
    ASSERT_TRUE(w.resting());
    EXPECT_FALSE(w.robot(a).bumper);
    w.robot(b).x_mm = w.robot(a).x_mm + 200;   // overlapping by 100 mm
    EXPECT_FALSE(w.resting());
    w.step(kDt);
    EXPECT_TRUE(w.robot(a).bumper);
    EXPECT_TRUE(w.robot(b).bumper);
    EXPECT_NEAR(w.robot(b).x_mm - w.robot(a).x_mm, 300, 1e-6);
}

TEST(AlleyWorld, ACoastingRobotComesToRestWhereItsRunOutEnds) {
    // Below 1e-3 mm/s a coasting side stops and the rest of its exponential run-out is added at
    // once: the body ends where stepping on for ever would take it, within a micrometre.
    AlleyWorld w(WorldParams{});
    const int a = w.add_robot(1, Heading::East);
    w.robot(a).place = Place::InAlley;
    w.robot(a).x_mm = 2 * 450 + 225;
    w.robot(a).speed_left = w.robot(a).speed_right = 300.0;   // coasting: no drive
    const double tau = WorldParams{}.motor.time_constant_s;
    const double ahead = w.robot(a).x_mm + 300.0 * tau;   // the run-out of v e^(-t/tau)
    int steps = 0;
    while (!w.resting() && steps < 100000) {
        w.step(kDt);
        ++steps;
    }
    ASSERT_TRUE(w.resting());
    EXPECT_EQ(w.robot(a).speed_left, 0.0);
    // The discrete steps' run-out, sum of v (1-a)^n dt, differs from v tau by under 1 %.
    EXPECT_NEAR(w.robot(a).x_mm, ahead, 0.01 * 300.0 * tau);
}

namespace {
// A new drive for one of the five robots of both worlds: forwards half the time.
void drive_at_random(std::mt19937& rng, AlleyWorld& a, AlleyWorld& b) {
    const int i = int(rng() % 5);
    const int pick = int(rng() % 10);
    const int dir = pick < 5 ? 1 : pick < 8 ? -1 : 0;
    const uint8_t duty = uint8_t(rng() % 256);
    drive(a.robot(i), dir, duty);
    drive(b.robot(i), dir, duty);
}

// The end of a run: W backs out of the way, E drives out at the east end.
void drive_out(AlleyWorld& a, AlleyWorld& b) {
    for (int i = 0; i < 5; ++i)
        for (AlleyWorld* w : {&a, &b}) drive(w->robot(i), i < 3 ? 1 : -1, 200);
}

// Robot i of two worlds, bit for bit: position, speeds, place, contacts and bumpers.
void expect_same_body(const AlleyWorld& w, const AlleyWorld& v, int i, int step) {
    const Robot& a = w.robot(i);
    const Robot& b = v.robot(i);
    ASSERT_EQ(a.x_mm, b.x_mm) << "robot " << i << " step " << step;
    ASSERT_EQ(a.speed_left, b.speed_left) << "robot " << i << " step " << step;
    ASSERT_EQ(a.speed_right, b.speed_right) << "robot " << i << " step " << step;
    ASSERT_EQ(a.place, b.place) << "robot " << i << " step " << step;
    ASSERT_EQ(a.contacts, b.contacts) << "robot " << i << " step " << step;
    ASSERT_EQ(w.bumper_switches(i), v.bumper_switches(i)) << "robot " << i << " step " << step;
}
}  // namespace

TEST(AlleyWorld, LooksSkippedWhileNoContactOrLineCanComeGiveTheSameBodies) {
    // Contacts and place changes are looked for only when a body may have come within reach;
    // random drives (one every 64 ms, the last 9.6 s driving out) for 40 simulated s in a 5-cell alley (heads-on meetings, queues entering,
    // escapes, backing out) must give, at every step, the bodies of a world that looks every step.
    WorldParams p;
    p.cells = 5;
    AlleyWorld skipping(p), looking(p);
    looking.look_every_step(true);
    for (AlleyWorld* w : {&skipping, &looking})
        for (int k = 0; k < 5; ++k) w->add_robot(k + 1, k < 3 ? Heading::East : Heading::West);
    std::mt19937 rng(7);
    const double dt = 160e-6;
    unsigned contacts = 0, escapes = 0, place_changes = 0;
    for (int step = 0; step < 250000; ++step) {
        if (step % 400 == 0 && step < 190000) drive_at_random(rng, skipping, looking);
        if (step == 190000) drive_out(skipping, looking);
        std::vector<Place> before;
        for (int i = 0; i < 5; ++i) before.push_back(looking.robot(i).place);
        skipping.step(dt);
        looking.step(dt);
        for (int i = 0; i < 5; ++i) {
            ASSERT_NO_FATAL_FAILURE(expect_same_body(skipping, looking, i, step));
            const Robot& b = std::as_const(looking).robot(i);
            place_changes += b.place != before[size_t(i)] ? 1 : 0;
            escapes += b.place == Place::Escaped && before[size_t(i)] != Place::Escaped ? 1 : 0;
        }
        ASSERT_EQ(skipping.contact(), looking.contact()) << "step " << step;
        contacts += looking.contact() ? 1 : 0;
    }
    // The run has what the looks are for.
    std::printf("%u contact steps, %u place changes, %u escapes\n", contacts, place_changes, escapes);
    EXPECT_GT(contacts, 0u);
    EXPECT_GT(escapes, 0u);
    EXPECT_GT(place_changes, escapes);
}

TEST(AlleyWorld, StepsOwedAndTakenLaterGiveTheBodiesOfStepsTakenAtOnce) {
    // A binding owes the steps no reader could tell (step_later) and the world takes them when
    // one looks, driven bodies in lanes of two (cruise): random drives for 40 simulated s in a
    // 5-cell alley, one robot's wheels slipping (the grip's lanes), read at every drive change
    // and every 997 steps, must give the bodies of a world stepped at once, bit for bit.
    WorldParams p;
    p.cells = 5;
    AlleyWorld at_once(p), later(p);
    for (AlleyWorld* w : {&at_once, &later}) {
        for (int k = 0; k < 5; ++k) w->add_robot(k + 1, k < 3 ? Heading::East : Heading::West);
        BodyFaults slip;
        slip.slip[0] = 0.25;
        w->set_faults(1, slip);
    }
    std::mt19937 rng(11);
    const double dt = 160e-6;
    long owed = 0, compared = 0;
    auto same = [&](int step) {
        for (int i = 0; i < 5; ++i) ASSERT_NO_FATAL_FAILURE(expect_same_body(at_once, later, i, step));
        ++compared;
    };
    for (int step = 0; step < 250000; ++step) {
        if (step % 400 == 0 && step < 190000) {
            same(step);
            drive_at_random(rng, at_once, later);
        }
        if (step == 190000) drive_out(at_once, later);
        at_once.step(dt);
        if (later.step_later(dt)) ++owed;
        else later.step(dt);
        if (step % 997 == 0) same(step);
    }
    same(250000);
    std::printf("%ld of 250000 steps owed, %ld comparisons\n", owed, compared);
    EXPECT_GT(owed, 100000);   // most steps were owed and taken later
}
