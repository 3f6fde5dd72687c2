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
// call, in steps of about 10 ms at most (and tau / 8), each the exact solution with
// e^(-dt/tau) taken as the (1,1) Pade approximant (2tau - dt) / (2tau + dt):
// 2e-4 off at 10 ms. Call it before every drive change so each piece is
// integrated with the duty it really had.
//
// It runs at every 10 ms poll of a move, so it has no division (a 32-bit one
// costs ~700 cycles on the AVR): the constants are worked out once in the
// constructor; with u = dt / 2tau <= 1/16 and q = u / (1 + u) (a short series),
// 1 - e = 2q and tau (1 - e) = dt (1 - q); speed is kept in 2^-14 um per tick
// so travel needs no unit conversion, and it is accumulated exactly (whole um
// plus a Q16 fraction).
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
    // Speed unit: 2^-kSpeedShift um per clock tick.
    static constexpr uint8_t kSpeedShift = 14;

    explicit DeadReckoning(const MotorModel& m)
        : tau_ticks_(uint16_t(uint32_t(m.tau_ms) * m.ticks_per_s / 1000u)),
          max_step_(uint16_t(m.ticks_per_s / 100u < tau_ticks_ / 8u ? m.ticks_per_s / 100u : tau_ticks_ / 8u)),
          inv_two_tau_q24_(uint16_t(((1ul << 24) + tau_ticks_) / (2ul * tau_ticks_))),
          // 1 mm/s = 2^14 x 1000 / ticks_per_s speed units; slope and offset in Q8 of them.
          slope_q8_(uint16_t((uint32_t(m.no_load_mm_s) * unit_q8(m.ticks_per_s) + 127u) / 255u)),
          load_q8_(uint32_t(m.load_mm_s) * unit_q8(m.ticks_per_s)),
          mm_s_q20_(uint16_t((m.ticks_per_s * 64u + 500u) / 1000u)) {}

    // At rest, distance zero, from `now`.
    void reset(uint32_t now) {
        at_ = now;
        v_ = 0;
        um_ = 0;
        frac_ = 0;
        v_frac_ = 0;
    }

    // `direction`: +1 forward, -1 backward, 0 coasting.
    __attribute__((noinline)) void advance(uint32_t now, uint8_t duty, int8_t direction) {
        int32_t target = int32_t(uint32_t(duty) * slope_q8_ - load_q8_) >> 8;
        if (target < 0 || direction == 0) target = 0;
        if (direction < 0) target = -target;
        while (int32_t(now - at_) > 0) {
            uint32_t dt = now - at_;
            // A remainder of up to 1/16 step joins the step before it: a poll comes a few
            // ticks after 10 ms, and one step costs half of two (u stays <= 1/15).
            if (dt > max_step_ + (max_step_ >> 4)) dt = max_step_;
            at_ += dt;
            const uint16_t d = uint16_t(dt);
            // u = d / 2tau and q = u / (1 + u), both Q16: q = u (1 - q) converges as the
            // series u - u^2 + u^3 ..., four rounds leave u^5 < 2e-6.
            // (Polls come every 10 ms: the last step's length and its q are kept.)
            if (d != last_d_) {
                const uint16_t u = uint16_t((uint32_t(d) * inv_two_tau_q24_ + 128u) >> 8);
                uint16_t q = u;
                for (uint8_t i = 0; i < 4; ++i) q = uint16_t(u - uint16_t((uint32_t(u) * q) >> 16));
                last_d_ = d;
                last_q_ = q;
            }
            const uint16_t q = last_q_;
            // 1 - e = 2q;  tau (1 - e) = d / (1 + u) = d (1 - q).
            // v(t) = target + dv e;  x(t) = target t + dv tau (1 - e) = v0 t - dv d q
            const int32_t dv = v_ - target;
            const int32_t x14 = v_ * int32_t(d) - ((dv * int32_t((uint32_t(d) * q + 128u) >> 8) + 128) >> 8);
            // The speed's change in Q30, its fraction carried over: many short steps add up.
            const int32_t dec = dv * int32_t(2u * q) + int32_t(v_frac_);
            v_ -= dec >> 16;
            v_frac_ = uint16_t(dec);
            const int32_t acc = int32_t(frac_) + x14 * 4;   // Q16 um
            um_ += acc >> 16;
            frac_ = uint16_t(acc);
        }
    }

    // A bump: the body stops dead.
    void stop_dead() { v_ = 0; }

    // Displacement since reset(), forward positive.
    int32_t travelled_um() const { return um_; }
    // What a coasting body still covers from its present speed: v tau (signed).
    int32_t coast_um() const { return (v_ * int32_t(tau_ticks_)) >> kSpeedShift; }
    // Truncated towards zero, as the speed in whole mm/s.
    int16_t speed_mm_s() const {
        const int32_t s = int32_t((uint32_t(v_ < 0 ? -v_ : v_) * mm_s_q20_) >> 20);
        return int16_t(v_ < 0 ? -s : s);
    }

private:
    static constexpr uint32_t unit_q8(uint32_t ticks_per_s) {
        return (16384000ul * 256u + ticks_per_s / 2u) / ticks_per_s;
    }

    uint16_t tau_ticks_;
    uint16_t max_step_;
    uint16_t inv_two_tau_q24_;   // 2^24 / 2tau
    uint16_t slope_q8_;          // speed units x 256 per duty step at no load
    uint32_t load_q8_;           // speed units x 256 lost to rolling resistance
    uint16_t mm_s_q20_;          // mm/s per speed unit, Q20
    uint32_t at_ = 0;
    int32_t v_ = 0;              // 2^-14 um per tick
    int32_t um_ = 0;
    uint16_t frac_ = 0;          // of um_, Q16
    uint16_t v_frac_ = 0;        // of v_, Q16
    uint16_t last_d_ = 0, last_q_ = 0;   // the last step's length in ticks and its q (Q16)
};

}  // namespace drivers
