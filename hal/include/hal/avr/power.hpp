#pragma once
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include "hal/avr/irq.hpp"

namespace hal {
namespace avr {

struct Power {
    // Sleeps (idle mode: Timer3 and the UART keep running) until an interrupt,
    // unless an event is already pending. The check and the SLEEP are atomic:
    // SEI delays interrupts by one instruction, so an ISR cannot slip between.
    static void idle() {
        idle_unless([] { return detail::pending_events != 0; });
    }
    // The same for any condition an interrupt makes true: returns whether it already held
    // (then it did not sleep). Interrupts are on again on return.
    template <class Cond>
    static bool idle_unless(Cond done) {
        cli();
        const bool held = done();
        if (!held) {
            set_sleep_mode(SLEEP_MODE_IDLE);
            sleep_enable();
            sei();
            sleep_cpu();
            sleep_disable();
        }
        sei();
        return held;
    }
    // One pass of a busy wait (the CPU keeps running; nothing to do on the chip).
    static void spin() {}
};

struct Reset {
    // MCUCSR as it was at boot (captured in .init3, before anything clears it).
    static uint8_t flags() { return detail::reset_flags; }
};

}  // namespace avr
}  // namespace hal
