#include "avr/watchdog_fix.hpp"


extern "C" {
#include <avr_watchdog.h>
#include <sim_avr.h>
#include <sim_io.h>
}

namespace sim {

namespace {
// ATmega128 data-space addresses (iom128.h + 0x20) and bits.
constexpr uint16_t kMcucsr = 0x54, kWdtcr = 0x41;
constexpr uint8_t kPorf = 0x01, kWdrf = 0x08, kResetFlags = 0x1F;
constexpr uint8_t kWde = 0x08, kWdce = 0x10;

// Every WDR instruction is an avr_ioctl, which asks each module in the list in turn; the
// watchdog's is near the end of it. This module at the head passes WDR straight to the
// watchdog (the only module that answers it) and answers nothing else: the same result
// without the walk (the robot kicks the watchdog at each wake-up).
struct WdrFirst {
    avr_io_t io{};
    avr_io_t* watchdog = nullptr;
};

int wdr_first_ioctl(avr_io_t* io, uint32_t ctl, void* param) {
    if (ctl != AVR_IOCTL_WATCHDOG_RESET) return -1;
    avr_io_t* watchdog = reinterpret_cast<WdrFirst*>(io)->watchdog;
    return watchdog->ioctl ? watchdog->ioctl(watchdog, ctl, param) : -1;
}
}  // namespace

// A module of our own, linked into simavr's list right after the watchdog's, so that its
// reset runs after the watchdog's own (simavr calls the modules' resets in list order).
struct WatchdogFix::Module {
    avr_io_t io{};
    WatchdogFix* self = nullptr;
    WdrFirst wdr_first;
};

WatchdogFix::WatchdogFix(avr_t* avr, uint8_t efuse, uint8_t power_on_flags)
    : avr_(avr), module_(std::make_unique<Module>()), wdton_(!(efuse & 0x01)) {
    watchdog_ = find_io_module(avr_, "watchdog");
    if (!watchdog_) return;   // not a part with simavr's watchdog: nothing to fix
    module_->self = this;
    module_->io.kind = "alley-watchdog-fix";
    module_->io.avr = avr_;
    module_->io.reset = &WatchdogFix::on_reset;
    module_->io.next = watchdog_->next;
    watchdog_->next = &module_->io;
    module_->wdr_first.io.kind = "alley-wdr-first";
    module_->wdr_first.io.ioctl = &wdr_first_ioctl;
    module_->wdr_first.watchdog = watchdog_;
    avr_register_io(avr_, &module_->wdr_first.io);   // at the list's head

    wdtcr_before_ = wrap_io_write(avr_, kWdtcr, &WatchdogFix::wdtcr_write, this);
    auto& mcucsr = avr_->io[AVR_DATA_TO_IO(kMcucsr)].w;
    if (!mcucsr.c) {   // simavr 1.6 keeps MCUCSR as plain memory
        mcucsr.c = &WatchdogFix::mcucsr_write;
        mcucsr.param = this;
    }
    avr_->data[kMcucsr] = power_on_flags;
    mcucsr_ = power_on_flags;
    if (wdton_) start_watchdog();   // the power-on reset ran in avr_init, before this existed
}

WatchdogFix::~WatchdogFix() = default;

void WatchdogFix::on_reset(avr_io_t* io) { reinterpret_cast<Module*>(io)->self->after_any_reset(); }

// Every reset: simavr has cleared the I/O registers and, for a watchdog reset, set WDRF and
// re-armed the watchdog at 16 ms.
void WatchdogFix::after_any_reset() {
    before_reset_ = mcucsr_;
    uint8_t* d = avr_->data;
    if (d[kMcucsr] & kWdrf) d[kMcucsr] = uint8_t(before_reset_ | kWdrf);   // the earlier flags stay
    mcucsr_ = d[kMcucsr];
    if (wdton_) start_watchdog();
    else stop_watchdog();
}

void WatchdogFix::after_reset(uint8_t flags) {
    // A power-on clears the other flags; every other reset only adds its own.
    avr_->data[kMcucsr] = (flags & kPorf) ? flags : uint8_t(before_reset_ | flags);
    mcucsr_ = avr_->data[kMcucsr];
}

// WDTCR at its reset value 0 and no watchdog timeout pending (its cycle timers have the module as param).
void WatchdogFix::stop_watchdog() {
    avr_->data[kWdtcr] = 0;
    for (avr_cycle_timer_slot_t* t = avr_->cycle_timers.timer; t;) {
        avr_cycle_timer_slot_t* next = t->next;
        if (t->param == watchdog_) avr_cycle_timer_cancel(avr_, t->timer, t->param);
        t = next;
    }
}

// WDTON programmed: the watchdog runs from every reset (safety level 2), armed by simavr's own
// WDTCR write (WDE written 1 enables it without a timed sequence).
void WatchdogFix::start_watchdog() {
    for (const avr_cycle_timer_slot_t* t = avr_->cycle_timers.timer; t; t = t->next)
        if (t->param == watchdog_ && (avr_->data[kWdtcr] & kWde)) return;   // running already
    avr_->data[kWdtcr] &= uint8_t(~kWde);
    if (wdtcr_before_.fn) wdtcr_before_(avr_, kWdtcr, uint8_t(avr_->data[kWdtcr] | kWde));
}

void WatchdogFix::wdtcr_write(avr_t* avr, uint16_t addr, uint8_t v, void* param) {
    auto* self = static_cast<WatchdogFix*>(param);
    const bool timed = avr->data[kWdtcr] & kWdce;
    self->wdtcr_before_(avr, addr, v);
    if (self->wdton_) {   // always on: WDE reads 1 and cannot be cleared
        if (!(avr->data[kWdtcr] & kWde)) self->start_watchdog();
    } else if (timed && !(v & kWde) && (avr->data[kWdtcr] & kWde)) {
        // The timed sequence disables the watchdog whatever WDRF says (doc2467, WDTCR: WDE).
        const uint8_t wdp = uint8_t(v & 0x07);
        self->stop_watchdog();
        avr->data[kWdtcr] = wdp;
    }
}

// The reset flags are cleared by writing 0 and never set by a write; JTD (bit 7) is plain.
void WatchdogFix::mcucsr_write(avr_t* avr, uint16_t addr, uint8_t v, void* param) {
    auto* self = static_cast<WatchdogFix*>(param);
    avr->data[addr] = uint8_t((v & ~kResetFlags) | (avr->data[addr] & v & kResetFlags));
    self->mcucsr_ = avr->data[addr];
}

}  // namespace sim
