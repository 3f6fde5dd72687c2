#pragma once
// The robot's mechanics, shared by the robot board and the host board (the
// simulated robot is the same machine).
#include <stdint.h>

namespace board {

struct RobotMechanics {
    // Mechanics (paper, Table I: 450 mm cells; 102 rpm, 2.0 kg-cm motors).
    // kCellTravelMs is the move-one-cell calibration constant: the time a whole
    // move (ramps included) takes to cover one cell at kCruiseDuty; measure it
    // on the bench for a real robot (host-sim's motor model is set to match).
    static constexpr uint16_t kCellMm = 450;
    static constexpr uint16_t kBodyLengthMm = 300;
    static constexpr uint16_t kWheelDiameterMm = 65;
    // Full speed: a move that fails late (a chain of robots backing, the one behind bounced
    // back into its cell) needs nearly a whole cell back within the same 3 s phase.
    static constexpr uint8_t kCruiseDuty = 255;
    static constexpr uint8_t kReturnDuty = 255;   // the way back after a failed move
    static constexpr uint16_t kCellTravelMs = 1502;   // 450.0 mm in host-sim's motor model (at duty 200: 1876)
    static constexpr uint8_t kRampSteps = 8;
    static constexpr uint16_t kRampStepMs = 25;
    static constexpr uint16_t kSafetyStopMm = 120;   // stop if the front ranger reads closer while driving forward
    // The motor model dead reckoning uses (drivers/dead_reckoning.hpp): 102 rpm no-load
    // with the 65 mm wheel, rolling resistance 2 % of the stall torque, first-order
    // response ~80 ms. Measure them on the bench for a real robot.
    static constexpr int16_t kNoLoadSpeedMmS = 347;
    static constexpr int16_t kLoadSpeedMmS = 7;
    static constexpr uint16_t kMotorTauMs = 80;
};

}  // namespace board
