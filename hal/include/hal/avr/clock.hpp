#pragma once
// Monotonic clock on Timer3 (16-bit, normal mode, F_CPU/64: 115200 ticks/s at
// 7.3728 MHz, 8.68 us per tick) extended to 32 bits by the overflow interrupt.
// One-shot wake-ups use output compare 3A: tickless, the CPU sleeps until the
// deadline; only the overflow wakes it every 0.57 s to extend the count.
// Timer3 is free on the robot board: the motors use Timer1.
#include <avr/io.h>
#include <stdint.h>
#include "hal/avr/irq.hpp"
#include "hal/events.hpp"

namespace hal {
namespace avr {

struct Clock {
    static constexpr uint32_t kPrescaler = 64;
    static constexpr uint32_t kTicksPerSecond = F_CPU / kPrescaler;
    static_assert(F_CPU % kPrescaler == 0, "clock tick is not a whole number of CPU cycles");

    static void init() {
        TCCR3A = 0;
        TCCR3B = (1 << CS31) | (1 << CS30);  // clk/64, normal mode
        TCNT3 = 0;
        ETIFR = (1 << TOV3) | (1 << OCF3A);
        ETIMSK |= (1 << TOIE3);
    }

    static uint32_t now() {
        Irq::Critical cs;
        return now_unlocked();
    }

    // Arms the one-shot wake-up. A deadline already due raises the event at once.
    static void set_alarm(uint32_t deadline) {
        Irq::Critical cs;
        detail::alarm_deadline = deadline;
        detail::alarm_armed = 1;
        OCR3A = uint16_t(deadline);
        // No ETIFR = OCF3A here: a stale compare flag only runs on_compare() early, which
        // re-checks the deadline. simavr 1.6 writes the whole byte on ETIFR writes, so it
        // would also wipe a pending TOV3 and lose an overflow (the clock a period behind).
        ETIMSK |= (1 << OCIE3A);
        // The compare unit only fires when TCNT3 passes OCR3A: a deadline this
        // close may be passed before OCR3A is written.
        if (int32_t(deadline - now_unlocked()) <= 2) fire_unlocked();
    }

    static void cancel_alarm() {
        Irq::Critical cs;
        detail::alarm_armed = 0;
        ETIMSK &= uint8_t(~(1 << OCIE3A));
    }

    // Called from the compare ISR with interrupts off.
    static void on_compare() {
        if (detail::alarm_armed && int32_t(now_unlocked() - detail::alarm_deadline) >= 0)
            fire_unlocked();
    }

    static uint32_t now_unlocked() {
        union {
            uint32_t ticks;
            uint16_t half[2];   // little-endian: [0] TCNT3, [1] the overflows
        } t;
        t.half[1] = detail::clock_overflows;
        t.half[0] = TCNT3;
        if ((ETIFR & (1 << TOV3)) && t.half[0] < 0x8000) ++t.half[1];  // overflow not yet serviced
        return t.ticks;   // (not (hi << 16) | lo: avr-gcc shuffles all four bytes for it)
    }

private:
    static void fire_unlocked() {
        detail::alarm_armed = 0;
        ETIMSK &= uint8_t(~(1 << OCIE3A));
        detail::pending_events |= kEventAlarm;
    }
};

}  // namespace avr
}  // namespace hal
