#pragma once
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

namespace hal {
namespace avr {

struct Irq {
    static void enable() { sei(); }
    static void disable() { cli(); }
    // Saves SREG and disables interrupts for the scope; restores SREG after.
    // Always inline: out of line, -Os called a constructor that stored SREG through a
    // pointer into the caller's frame (a frame even in Clock::now); inline it is 3 words.
    class Critical {
    public:
        __attribute__((always_inline)) Critical() : sreg_(SREG) { cli(); }
        __attribute__((always_inline)) ~Critical() { SREG = sreg_; }
        Critical(const Critical&) = delete;
        Critical& operator=(const Critical&) = delete;
    private:
        uint8_t sreg_;
    };
};

namespace detail {
// ISR glue state: the only mutable globals of the firmware (see isr.cpp).
extern volatile uint8_t pending_events;
extern volatile uint16_t clock_overflows;
extern volatile uint32_t alarm_deadline;
extern volatile uint8_t alarm_armed;
extern uint8_t reset_flags;
}  // namespace detail

struct Events {
    static uint8_t take() {
        Irq::Critical cs;
        uint8_t e = detail::pending_events;
        detail::pending_events = 0;
        return e;
    }
    static void raise(uint8_t bits) {
        Irq::Critical cs;
        detail::pending_events |= bits;
    }
    // Any event raised and not yet taken (one byte read: no critical section needed).
    static bool pending() { return detail::pending_events != 0; }
};

}  // namespace avr
}  // namespace hal
