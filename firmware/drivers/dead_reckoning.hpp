#pragma once
// Own travel estimated from the drive alone (the board has no wheel encoders):
// a first-order motor model. Under a duty the speed tends to
//   target = direction x (duty / 255 x no-load speed - rolling-resistance speed, >= 0)
// with time constant tau; cut off, it coasts down with the same tau and covers
// v x tau more. Travel is signed, in the robot's frame (forward positive), so a
// move and the way back sum to the displacement from where it started. This is the model the robot's calibration constants describe
// (board::RobotMechanics) and the one host-sim's motors follow.
//
// advance() integrates up to `now` with the duty that applied since the last
// call, in steps of at most 10 ms, each the exact solution with e^(-dt/tau)
// taken as the (1,1) Pade approximant (2tau - dt) / (2tau + dt): 2e-4 off at
// 10 ms, integers only. Speed is kept in 1/16 mm/s. Call it before every drive
// change so each piece is integrated with the duty it really had.
#include <stdint.h>

namespace drivers {

struct MotorModel {
    int16_t no_load_mm_s;    // speed at duty 255 with no load
    int16_t load_mm_s;       // lost to rolling resistance at any duty
    uint16_t tau_ms;         // first-order time constant
    uint32_t ticks_per_s;    // the clock's rate
};

class DeadReckoning {
public:
    explicit DeadReckoning(const MotorModel& m) : m_(m) {}

    // At rest, distance zero, from `now`.
    void reset(uint32_t now) {
        at_ = now;
        v_ = 0;
        um_ = 0;
    }

    // `direction`: +1 forward, -1 backward, 0 coasting.
    __attribute__((noinline)) void advance(uint32_t now, uint8_t duty, int8_t direction) {
        int32_t target = int32_t(duty) * m_.no_load_mm_s * 16 / 255 - int32_t(m_.load_mm_s) * 16;
        if (target < 0 || direction == 0) target = 0;
        if (direction < 0) target = -target;
        const uint32_t max_step = m_.ticks_per_s / 100u;
        const int32_t two_tau = int32_t(2u * m_.tau_ms * m_.ticks_per_s / 1000u);
        while (int32_t(now - at_) > 0) {
            uint32_t dt = now - at_;
            if (dt > max_step) dt = max_step;
            at_ += dt;
            const int32_t dv = v_ - target, d = int32_t(dt);
            // v(t) = target + dv e;  x(t) = target t + dv tau (1 - e), tau (1 - e) = 2 tau t / (2 tau + t)
            const int32_t decay_ticks = two_tau * d / (two_tau + d);
            v_ = target + dv * (two_tau - d) / (two_tau + d);
            um_ += to_um(target * d + dv * decay_ticks);
        }
    }

    // A bump: the body stops dead.
    void stop_dead() { v_ = 0; }

    // Displacement since reset(), forward positive.
    int32_t travelled_um() const { return um_; }
    // What a coasting body still covers from its present speed: v tau (signed).
    int32_t coast_um() const { return v_ * int32_t(m_.tau_ms) / 16; }
    int16_t speed_mm_s() const { return int16_t(v_ / 16); }

private:
    // (1/16 mm/s) x ticks -> um; |q| stays below 1.7e7 (5552 x 2 x 1152), so q x 125 fits.
    int32_t to_um(int32_t q) const { return q * 125 / int32_t(2u * m_.ticks_per_s); }

    MotorModel m_;
    uint32_t at_ = 0;
    int32_t v_ = 0;    // 1/16 mm/s
    int32_t um_ = 0;
};

}  // namespace drivers
