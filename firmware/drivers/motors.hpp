#pragma once
// The robot's four DC motors as two sides (left, right), each an H-bridge
// (IN1/IN2 direction pins on port C) fed by a fast-PWM channel, and the
// move-one-cell primitive built on them.
#include <stdint.h>

namespace drivers {

enum class Direction : int8_t { Backward = -1, Stop = 0, Forward = 1 };

template <class Board>
class Motors {
public:
    void init() {
        Board::MotorLeftIn1::make_output();
        Board::MotorLeftIn2::make_output();
        Board::MotorRightIn1::make_output();
        Board::MotorRightIn2::make_output();
        Board::Pwm::init();
        coast();
    }

    // Both sides in one direction at `duty` (0-255). A reversal passes through
    // zero drive first, so the bridge never switches under full current.
    void drive(Direction d, uint8_t duty) {
        if (d == Direction::Stop || duty == 0) {
            coast();
            return;
        }
        if (d != dir_) {
            set_duty(0);
            set_pins(d);
            dir_ = d;
        }
        set_duty(duty);
    }

    // No drive, both bridge inputs low: the motors coast.
    void coast() {
        set_duty(0);
        set_pins(Direction::Stop);
        dir_ = Direction::Stop;
    }

    Direction direction() const { return dir_; }
    uint8_t duty() const { return duty_; }

private:
    void set_duty(uint8_t duty) {
        Board::Pwm::set(Board::kPwmLeft, duty);
        Board::Pwm::set(Board::kPwmRight, duty);
        duty_ = duty;
    }
    static void set_pins(Direction d) {
        const bool in1 = d == Direction::Forward, in2 = d == Direction::Backward;
        Board::MotorLeftIn1::write(in1);
        Board::MotorLeftIn2::write(in2);
        Board::MotorRightIn1::write(in1);
        Board::MotorRightIn2::write(in2);
    }

    Direction dir_ = Direction::Stop;
    uint8_t duty_ = 0;
};

// Timing of one cell's move: ramp up in `ramp_steps` equal steps, cruise,
// ramp down, all in clock ticks. `travel_ticks` is the calibration constant:
// the whole move's time, chosen (on the bench, or from the motor model) so the
// robot covers one cell.
struct MoveProfile {
    uint8_t cruise_duty;
    uint8_t ramp_steps;
    uint32_t ramp_step_ticks;
    uint32_t travel_ticks;
};

// Runs one move as a sequence of deadlines: start() and each step() return the
// next deadline to wake at (the application arms a software timer with it).
// abort() stops at once (bumper, or an object too close in the direction of
// travel); driven_ticks() tells how long it has been under way, so a bumped
// robot can drive back the same time to the cell it started from.
template <class Board>
class CellMove {
public:
    enum class Phase : uint8_t { Idle, RampUp, Cruise, RampDown, Done, Aborted };

    CellMove(Motors<Board>& motors, const MoveProfile& p) : motors_(motors), p_(p) {}

    uint32_t start(Direction d, uint32_t now) { return start_for(d, now, p_.travel_ticks); }

    // The same move, lasting `travel` ticks, cruising at `duty` (0: the profile's): e.g. the
    // way back after a bump, which the caller cuts where its dead reckoning says.
    uint32_t start_for(Direction d, uint32_t now, uint32_t travel, uint8_t duty = 0) {
        cruise_ = duty ? duty : p_.cruise_duty;
        dir_ = d;
        started_ = now;
        travel_ = travel;
        // A move shorter than the two ramps gets shorter ramp steps, never a longer move.
        const uint32_t waits = 2u * p_.ramp_steps - 1u;
        step_ticks_ = travel / waits < p_.ramp_step_ticks ? travel / waits : p_.ramp_step_ticks;
        step_ = 0;
        phase_ = Phase::RampUp;
        return step(now);
    }

    // Advances the profile at a deadline; returns the next one (0 when done).
    uint32_t step(uint32_t now) {
        // R waits on the way up, R-1 on the way down (the last step is the stop).
        const uint32_t ramps = (2u * p_.ramp_steps - 1u) * step_ticks_;
        const uint32_t cruise = travel_ > ramps ? travel_ - ramps : 0;
        switch (phase_) {
            case Phase::RampUp:
                if (step_ < p_.ramp_steps) {
                    ++step_;
                    motors_.drive(dir_, uint8_t(uint16_t(cruise_) * step_ / p_.ramp_steps));
                    return now + step_ticks_;
                }
                phase_ = Phase::Cruise;
                return now + cruise;
            case Phase::Cruise:
                phase_ = Phase::RampDown;
                step_ = p_.ramp_steps;
                return step(now);
            case Phase::RampDown:
                if (step_ > 0) {
                    --step_;
                    motors_.drive(dir_, uint8_t(uint16_t(cruise_) * step_ / p_.ramp_steps));
                    if (step_ > 0) return now + step_ticks_;
                }
                motors_.coast();
                phase_ = Phase::Done;
                ended_ = now;
                return 0;
            default:
                return 0;
        }
    }

    void abort(uint32_t now) {
        if (!moving()) return;
        motors_.coast();
        phase_ = Phase::Aborted;
        ended_ = now;
    }

    bool moving() const { return phase_ == Phase::RampUp || phase_ == Phase::Cruise || phase_ == Phase::RampDown; }
    Phase phase() const { return phase_; }
    Direction direction() const { return dir_; }
    uint32_t driven_ticks(uint32_t now) const { return (moving() ? now : ended_) - started_; }

private:
    Motors<Board>& motors_;
    MoveProfile p_;
    Direction dir_ = Direction::Stop;
    Phase phase_ = Phase::Idle;
    uint8_t step_ = 0, cruise_ = 0;
    uint32_t started_ = 0, ended_ = 0, travel_ = 0, step_ticks_ = 0;
};

}  // namespace drivers
