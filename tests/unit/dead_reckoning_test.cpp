// Dead reckoning (drivers/dead_reckoning.hpp) against the closed-form solution of
// the first-order motor model it integrates, with the robot's constants.
#include <gtest/gtest.h>

#include <cmath>

#include "boards/robot_mechanics.hpp"
#include "drivers/dead_reckoning.hpp"

using drivers::DeadReckoning;
using drivers::MotorModel;
using M = board::RobotMechanics;

namespace {
constexpr uint32_t kHz = 115200;
constexpr double kTau = M::kMotorTauMs / 1000.0;
const MotorModel kModel{M::kNoLoadSpeedMmS, M::kLoadSpeedMmS, M::kMotorTauMs, kHz};

double target_mm_s(uint8_t duty) { return std::max(0.0, duty * double(M::kNoLoadSpeedMmS) / 255 - M::kLoadSpeedMmS); }
// From rest under a constant target, after t seconds: travel (um) and speed (mm/s).
double travel_um(double target, double t) { return 1000 * target * (t - kTau * (1 - std::exp(-t / kTau))); }
double speed_mm_s(double target, double t) { return target * (1 - std::exp(-t / kTau)); }

// Advances `dr` from `t0` to `t1` in calls `step` ticks apart (the robot polls every
// ~10 ms, a few ticks late: each call leaves a short remainder step).
void drive(DeadReckoning& dr, uint32_t t0, uint32_t t1, uint32_t step, uint8_t duty, int8_t dir) {
    for (uint32_t t = t0 + step; t < t1; t += step) dr.advance(t, duty, dir);
    dr.advance(t1, duty, dir);
}
}  // namespace

TEST(DeadReckoning, ReachesTheModelsSpeedAtEachDuty) {
    for (uint8_t duty : {uint8_t(100), M::kCruiseDuty, M::kReturnDuty}) {
        DeadReckoning dr(kModel);
        dr.reset(0);
        drive(dr, 0, kHz, 1152, duty, +1);
        EXPECT_NEAR(dr.speed_mm_s(), target_mm_s(duty), 1.0) << int(duty);
        drive(dr, kHz, 2 * kHz, 1152, duty, -1);   // reversed: the same speed backwards
        EXPECT_NEAR(dr.speed_mm_s(), -target_mm_s(duty), 1.0) << int(duty);
    }
}

TEST(DeadReckoning, TravelFollowsTheClosedFormWhateverThePollTiming) {
    // Steps of 10 ms exactly, 10 ms + a few ticks (a remainder step each time), 1 ms, one call.
    for (uint32_t step : {1152u, 1157u, 1161u, 115u, 2u * kHz}) {
        DeadReckoning dr(kModel);
        dr.reset(1000);
        drive(dr, 1000, 1000 + 2 * kHz, step, M::kCruiseDuty, +1);
        const double target = target_mm_s(M::kCruiseDuty);
        // The Pade step is ~2e-4 off the exponential; within 0.15 mm over 0.5 m.
        EXPECT_NEAR(dr.travelled_um(), travel_um(target, 2.0), 150.0) << step;
        EXPECT_NEAR(dr.speed_mm_s(), speed_mm_s(target, 2.0), 1.0) << step;
    }
}

TEST(DeadReckoning, StepsOfMixedLengthsFollowTheClosedForm) {
    // advance() keeps the last step's length and its factor: runs of one length, lengths that
    // change at every call and lengths that come back must each get their own.
    const uint32_t steps[] = {1152, 1152, 1152, 1157, 115, 115, 1152, 40, 1161, 1152, 3, 1152, 1153, 1152};
    DeadReckoning dr(kModel);
    dr.reset(500);
    uint32_t t = 500;
    for (int round = 0; t < 500 + 2 * kHz; ++round) {
        t += steps[round % (sizeof steps / sizeof steps[0])];
        dr.advance(t, M::kCruiseDuty, +1);
    }
    const double target = target_mm_s(M::kCruiseDuty), secs = double(t - 500) / kHz;
    EXPECT_NEAR(dr.travelled_um(), travel_um(target, secs), 150.0);
    EXPECT_NEAR(dr.speed_mm_s(), speed_mm_s(target, secs), 1.0);
}

TEST(DeadReckoning, CoastCoversWhatTheBodyStillTravelsAfterTheCut) {
    DeadReckoning dr(kModel);
    dr.reset(0);
    drive(dr, 0, kHz / 2, 1157, M::kReturnDuty, -1);   // cut while still accelerating
    const int32_t predicted = dr.travelled_um() + dr.coast_um();
    EXPECT_LT(dr.coast_um(), 0);
    drive(dr, kHz / 2, 3 * kHz, 1157, 0, 0);
    EXPECT_EQ(dr.speed_mm_s(), 0);
    EXPECT_NEAR(dr.travelled_um(), predicted, 50.0);
}

TEST(DeadReckoning, AMoveAndTheSameMoveBackCancel) {
    DeadReckoning dr(kModel);
    dr.reset(0);
    drive(dr, 0, kHz, 1153, M::kCruiseDuty, +1);
    drive(dr, kHz, 3 * kHz, 1153, 0, 0);
    EXPECT_GT(dr.travelled_um(), 200000);
    drive(dr, 3 * kHz, 4 * kHz, 1153, M::kCruiseDuty, -1);
    drive(dr, 4 * kHz, 6 * kHz, 1153, 0, 0);
    EXPECT_NEAR(dr.travelled_um(), 0, 20.0);
}

TEST(DeadReckoning, ABumpStopsTheBodyDead) {
    DeadReckoning dr(kModel);
    dr.reset(0);
    drive(dr, 0, kHz, 1152, M::kCruiseDuty, +1);
    const int32_t at_bump = dr.travelled_um();
    dr.stop_dead();
    EXPECT_EQ(dr.speed_mm_s(), 0);
    EXPECT_EQ(dr.coast_um(), 0);
    drive(dr, kHz, 2 * kHz, 1152, 0, 0);
    EXPECT_EQ(dr.travelled_um(), at_bump);
}
