#pragma once
// The firmware's event loop: interrupt events from the HAL and software timer
// deadlines are dispatched to the application, then the CPU sleeps until the
// next deadline or interrupt (tickless). Dispatch is by direct calls on the
// application type (no function-pointer tables: they would sit in SRAM).
//
// An App provides:
//   Timers& timers();                  // a core::SoftTimers<N>
//   void on_events(uint8_t bits);      // hal::EventBit set, kEventAlarm excluded
//   void on_timer(uint8_t id);         // a software timer expired
#include <stdint.h>

#include "hal/contract.hpp"
#include "hal/events.hpp"

namespace core {

template <class Board>
struct EventLoop {
    ALLEY_CHECK_BOARD(Board);

    static constexpr uint8_t kNotKnown = 0xFE;   // dispatch's `first`: no timer known to be first

    // Handles everything pending now and reprograms the alarm for the earliest
    // remaining deadline. Returns the number of handlers run.
    template <class App>
    static uint8_t dispatch(App& app) {
        uint32_t next;
        return dispatch(app, next);
    }

    // The same; `next` is the deadline the alarm is set to, 0 with no timer armed.
    template <class App>
    static uint8_t dispatch(App& app, uint32_t& next) {
        uint8_t first = kNotKnown;
        return dispatch(app, next, first);
    }

    // The same, with `first` the timer the last dispatch left the alarm for (or kNone), kept
    // by the caller between dispatches: with no handler run since, the timers are as they were
    // (only handlers change them), so the wake-up it served needs no pass over them.
    template <class App>
    static uint8_t dispatch(App& app, uint32_t& next, uint8_t& first) {
        uint8_t handled = 0;
        const uint8_t ev = uint8_t(Board::Events::take() & ~hal::kEventAlarm);
        if (ev) {
            app.on_events(ev);
            ++handled;
            first = kNotKnown;
        }
        auto& timers = app.timers();
        // One pass over the timers per handler: it finds the one to run, or else the
        // deadline to sleep to (as pop_expired() until none, then earliest()).
        for (;;) {
            int32_t late = 0;
            const uint32_t now = Board::Clock::now();
            uint8_t id = first;
            if (id == kNotKnown) id = timers.first_due(now, late);
            else if (id != timers.kNone) late = int32_t(now - timers.deadline(id));
            first = id;
            if (id == timers.kNone) {
                Board::Clock::cancel_alarm();
                next = 0;
                break;
            }
            if (late < 0) {
                next = timers.deadline(id);
                Board::Clock::set_alarm(next);
                break;
            }
            first = kNotKnown;
            timers.cancel(id);
            app.on_timer(id);
            ++handled;
        }
        return handled;
    }

    // The firmware's main loop. The watchdog is fed on every wake-up: a handler
    // that never returns lets it expire. Only an event leads to a dispatch: the
    // interrupts that raise none (a UART byte gone out, the clock's overflow)
    // send the CPU back to sleep at once. Every timer deadline comes as the
    // alarm event (set_alarm raises it at once for a deadline already due); the
    // deadline check still serves one whose alarm was lost (seen under simavr until
    // set_alarm stopped writing ETIFR, docs/simavr-workarounds.md). It compares with
    // the alarm's deadline only, as any_expired() would find the same: the timers
    // change only in dispatch (handlers run there, ISRs raise events), and it runs
    // at every UART byte sent.
    template <class App>
    [[noreturn]] static void run_forever(App& app) {
        uint8_t first = kNotKnown;
        for (;;) {
            uint32_t next;
            dispatch(app, next, first);
            const bool armed = app.timers().armed_any();
            do {
                Board::Watchdog::kick();
                Board::Power::idle();
            } while (!Board::Events::pending() && !(armed && int32_t(Board::Clock::now() - next) >= 0));
        }
    }
};

}  // namespace core
