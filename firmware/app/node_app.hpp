#pragma once
// The node application shared by the robot and the assistance (beacon) image:
// boot (configuration from EEPROM, reset cause, banner), the heartbeat, the
// slot clock (who keeps it: core/clock_keeper.hpp) and the UART console. Later layers (radio, game, motion) hang
// their handlers off the same event loop.
#include <stdint.h>

#include "app/radio_link.hpp"
#include "app/robot_behavior.hpp"
#include "core/clock_keeper.hpp"
#include "core/event_loop.hpp"
#include "core/log.hpp"
#include "core/node_config.hpp"
#include "core/reset_cause.hpp"
#include "core/slot_clock.hpp"
#include "core/timers.hpp"
#include "core/version.hpp"
#include "hal/contract.hpp"
#include "hal/flash_string.hpp"

namespace app {

// The role an image is built for. The AVR images fix it, so the compiler leaves the other
// role's code out; on the host it is chosen at run time (one native build runs every node).
struct RobotImage {
    static constexpr bool kFixed = true;
    static constexpr core::Role kRole = core::Role::Robot;
};
struct BeaconImage {
    static constexpr bool kFixed = true;
    static constexpr core::Role kRole = core::Role::Beacon;
};
struct AnyImage {
    static constexpr bool kFixed = false;
    static constexpr core::Role kRole = core::Role::Robot;   // the constructor's default
};

template <class Board, class Image = AnyImage>
class NodeApp {
    ALLEY_CHECK_BOARD(Board);

public:
    enum TimerId : uint8_t { kHeartbeatTimer = 0, kSlotTimer = 1, kRadioTimer = 2, kRobotTimer = 3, kTimerCount };
    using Timers = core::SoftTimers<kTimerCount>;
    using Clock = typename Board::Clock;
    static constexpr uint32_t kSecond = Clock::kTicksPerSecond;
    static constexpr uint32_t kCommTicks = 1 * kSecond;   // paper: 1 s communication
    static constexpr uint32_t kMoveTicks = 3 * kSecond;   // paper: 3 s movement
    // An assistance node listens this long after boot for a running clock: two slots and 500 ms
    // (robots take over after a whole window without a slot message, so the first stand-in
    // message comes up to two slots after the last one, at up to 400 ms into the window). After
    // a power-on (the fleet starting) it leads at once, its radio on all that time: a running
    // clock heard then (it was powered off alone) is rejoined.
    static constexpr uint32_t kSlotTicks = kCommTicks + kMoveTicks;
    static constexpr uint32_t kRejoinListenTicks = 2 * kSlotTicks + kSecond / 2;
    // A leader's slot message into the window: the assistance node's at 50 ms
    // (RadioLink::kBeaconDelay), a robot's at 100 ms + 10 ms per id rank (ClockKeeper::send_order).
    static constexpr uint32_t kStandInDelay = kSecond / 10;
    static constexpr uint32_t kStandInStep = kSecond / 100;
    // The largest correction a slot message makes to a running clock: a quarter of the window,
    // far beyond a crystal's drift over minutes of holdover, far short of a slot. A message
    // further off is another clock (ClockKeeper: ignored, or adopted after kAdoptAfter windows).
    static constexpr int32_t kMaxCorrection = int32_t(kCommTicks / 4);

    explicit NodeApp(core::Role image_role = Image::kRole)
        : image_role_(image_role), slots_(kCommTicks, kMoveTicks) {}

    void boot() {
        reset_flags_ = Board::Reset::flags();
        Board::LogUart::init();
        Board::Clock::init();
        Board::Irq::enable();

        uint8_t raw[core::kConfigSize];
        Board::Eeprom::read(core::kConfigAddress, raw, core::kConfigSize);
        cfg_status_ = core::decode_config(raw, image_role(), cfg_);
        if (cfg_status_ != core::ConfigStatus::Ok) {
            log_ << HAL_FLASH_STR("cfg: ") << core::status_name(cfg_status_) << HAL_FLASH_STR(" block at ")
                 << core::hex16(core::kConfigAddress) << HAL_FLASH_STR(", using safe defaults (unconfigured, no motion)");
            log_.end();
        }
        banner();
        const uint32_t now = Clock::now();   // before the radio's power-up waits: timers keep whole seconds
        radio_.set_boot_count(core::count_boot<typename Board::Eeprom>());
        radio_.set_robot(image_role() == core::Role::Robot);
        radio_.boot(cfg_);
        if (image_role() == core::Role::Robot) robot_.boot(cfg_, cfg_status_ == core::ConfigStatus::Ok);

        timers_.arm_at(kHeartbeatTimer, now + kSecond);
        const bool assistance = cfg_.role == core::Role::Beacon;
        keeper_.boot(cfg_.node_id, assistance);
        const uint8_t order = keeper_.send_order();
        radio_.set_slot_timing(order ? kStandInDelay + (order - 1u) * kStandInStep : RadioLink<Board>::kBeaconDelay,
                               !assistance);
        boot_at_ = now;
        // The assistance node defines the slots; robots align to its messages. After a reset it
        // listens first: a running clock (a robot's that took over, another assistance node's) is
        // rejoined; only silence starts a fresh one (fresh_clock()). After power-on it starts
        // slot 0 at once and listens on (provisional_). A robot listens until it hears a clock.
        const uint8_t not_power_on = hal::kResetWatchdog | hal::kResetBrownOut | hal::kResetJtag | hal::kResetExternal;
        const bool power_on = (reset_flags_ & hal::kResetPowerOn) && !(reset_flags_ & not_power_on);
        if (assistance) {
            provisional_ = power_on;
            if (power_on) fresh_clock();   // (before the radio is on: slot 0's line as ever)
            timers_.arm_at(kSlotTimer, power_on ? slots_.next_boundary() : now + kRejoinListenTicks);
        }
        radio_.listen();
        rearm_radio();
        rearm_robot();
        Board::Watchdog::enable();
    }

    Timers& timers() { return timers_; }

    void on_events(uint8_t bits) {
        if (bits & hal::kEventUartRx) {
            uint8_t b;
            while (Board::LogUart::read(b)) console_byte(b);
        }
        if (bits & (hal::kEventBumper | hal::kEventBumperRear)) {
            ++bumps_;
            if (image_role() == core::Role::Robot) robot_.on_bumper(Clock::now(), bits);
        }
        if (bits & hal::kEventRadio) {
            on_slot_heard(radio_.on_radio_event(Clock::now()));
            robot_radio();
            rearm_radio();
        }
        rearm_robot();
    }

    void on_timer(uint8_t id) {
        if (id == kHeartbeatTimer) {
            ++heartbeats_;
            log_ << HAL_FLASH_STR("hb ") << heartbeats_;
            log_.end();
            timers_.arm_at(kHeartbeatTimer, timers_.deadline(kHeartbeatTimer) + kSecond);
            radio_.report_security();   // a line only when a drop counter changed (at most one a second)
        } else if (id == kSlotTimer) {
            if (keeper_.state() == core::ClockState::Listen) {
                fresh_clock();
            } else if (slots_.advance() == core::SlotPhase::Comm) {
                log_slot();
                // A robot that moved listened through the movement phase: every robot opens the
                // window from a radio that was off.
                if (image_role() == core::Role::Robot) radio_.sleep();
                radio_comm_start();
                if (image_role() == core::Role::Robot) robot_.on_comm_start(slots_.slot(), slots_.phase_start(), Clock::now());
            } else {
                if (image_role() == core::Role::Robot) robot_.on_comm_end();
                radio_comm_end();
                if (image_role() == core::Role::Robot) robot_.on_move_start(Clock::now());
            }
            timers_.arm_at(kSlotTimer, slots_.next_boundary());
            rearm_radio();
        } else if (id == kRadioTimer) {
            radio_.on_timer(Clock::now());
            announce_take_over();
            robot_radio();
            rearm_radio();
        } else if (id == kRobotTimer) {
            robot_.on_timer(Clock::now());
            if (robot_.take_radio_used()) rearm_radio();
        }
        rearm_robot();
    }

    const core::NodeConfig& config() const { return cfg_; }
    core::ConfigStatus config_status() const { return cfg_status_; }
    uint32_t heartbeats() const { return heartbeats_; }
    const core::SlotClock& slots() const { return slots_; }
    const core::ClockKeeper& clock_keeper() const { return keeper_; }
    const RadioLink<Board>& radio() const { return radio_; }
    const RobotBehavior<Board>& robot() const { return robot_; }

private:
    void banner() {
        log_ << HAL_FLASH_STR("alley ") << core::role_name(image_role()) << HAL_FLASH_STR(" fw " ALLEY_FW_VERSION " id=")
             << cfg_.node_id << HAL_FLASH_STR(" group=") << game::group_letter(cfg_.group) << HAL_FLASH_STR(" role=")
             << core::role_name(cfg_.role) << HAL_FLASH_STR(" ch=") << cfg_.channel << HAL_FLASH_STR(" pan=")
             << core::hex16(cfg_.pan_id) << HAL_FLASH_STR(" level=") << core::level_name(cfg_.level)
             << HAL_FLASH_STR(" reset=") << core::reset_cause_name(reset_flags_) << HAL_FLASH_STR(" cfg=")
             << (cfg_status_ == core::ConfigStatus::Ok ? HAL_FLASH_STR("ok") : HAL_FLASH_STR("default"));
        log_.end();
    }

    // --- robot hooks (app/robot_behavior.hpp) ---------------------------------
    void rearm_robot() {
        uint32_t t = 0;
        if (robot_.next_wake(t)) timers_.arm_at(kRobotTimer, t);
        else timers_.cancel(kRobotTimer);
    }
    void robot_radio() {
        if (image_role() != core::Role::Robot) return;
        net::StateMsg m;
        while (radio_.pop_state(m)) robot_.on_state(m);
        robot_.after_radio(Clock::now());
    }

    // --- radio hooks (app/radio_link.hpp) -------------------------------------
    void rearm_radio() {
        uint32_t t;
        if (radio_.next_wake(t)) timers_.arm_at(kRadioTimer, t);
        else timers_.cancel(kRadioTimer);
    }
    void radio_comm_start() {
        radio_.comm_start(slots_.phase_start(), slots_.slot(), keeper_.leading(), uint16_t(kCommTicks * 1000 / kSecond),
                          uint16_t(kMoveTicks * 1000 / kSecond));
    }
    // Window (re)entered on an adoption: the radio is on already; no slot message of ours in it.
    void radio_comm_start_keep() {
        radio_.comm_start(slots_.phase_start(), slots_.slot(), false, uint16_t(kCommTicks * 1000 / kSecond),
                          uint16_t(kMoveTicks * 1000 / kSecond));
    }
    bool escaped() const { return image_role() == core::Role::Robot && robot_.escaped(); }

    // --- the slot clock (core/clock_keeper.hpp) ----------------------------------
    // Power-on, or nothing heard while listening: slot 0 began at boot (after a reset: the slot
    // spent listening) and the clock goes on from there.
    void fresh_clock() {
        keeper_.fresh();
        source_ = cfg_.node_id;
        slots_.start(boot_at_, 0);
        const uint32_t now = Clock::now();
        while (int32_t(now - slots_.next_boundary()) >= 0) slots_.advance();
        if (!provisional_) {   // (at power-on the same lines as ever: a fault-free run's timing stays)
            log_ << HAL_FLASH_STR("clock fresh slot 0");
            log_.end();
        }
        if (slots_.phase() == core::SlotPhase::Comm) {
            log_slot();
            radio_comm_start();
        } else {
            radio_.comm_end();
        }
    }
    void radio_comm_end() {
        radio_.comm_end();
        if (provisional_) {
            provisional_ = int32_t(Clock::now() - (boot_at_ + kRejoinListenTicks)) < 0;
            if (provisional_) radio_.listen();   // listening on for a running clock
        }
        const uint16_t s = slots_.slot();
        const core::ClockKeeper::WindowEnd e = keeper_.window_end(radio_.ok() && !escaped());
        if (e == core::ClockKeeper::WindowEnd::Resign) {
            log_ << HAL_FLASH_STR("clock resign slot ") << s;
            log_.end();
            return;
        }
        if ((e != core::ClockKeeper::WindowEnd::Holdover && e != core::ClockKeeper::WindowEnd::Missed &&
             e != core::ClockKeeper::WindowEnd::TakeOver) || escaped())
            return;
        if (keeper_.missed() == 1) {
            log_ << HAL_FLASH_STR("clock holdover slot ") << s;
            log_.end();
        }
        log_ << HAL_FLASH_STR("sync lost slot ") << s << HAL_FLASH_STR(": own clock, ") << keeper_.missed()
             << HAL_FLASH_STR(" missed");
        log_.end();
        if (e == core::ClockKeeper::WindowEnd::TakeOver) {
            // It leads from the next window on (its radio is on in its windows), unless a node
            // that outranks it is heard there before its turn (on_slot_heard: it steps down).
            source_ = cfg_.node_id;
            take_over_ = true;
            return;
        }
        radio_.listen();   // listen on until the next slot message: a clock gone astray re-acquires it
    }
    // A slot message heard (from the node that leads the clock, or one standing in for it).
    void on_slot_heard(const SlotHeard& h) {
        if (!h.heard || escaped()) return;
        const core::ClockSource src{h.origin, h.standin};
        int32_t off = 0;
        const bool agrees = slots_.offset(h.at, h.slot, h.elapsed_ticks, off) && off <= kMaxCorrection &&
                            off >= -kMaxCorrection;
        if (agrees && synced_ && synced_slot_ == h.slot && !keeper_.leading()) return;   // taken this window
        if (provisional_ && !agrees) {   // powered on into a running clock: it rejoins it
            provisional_ = false;
            radio_.cancel_slot();
            adopt(h, src, HAL_FLASH_STR(""));
            return;
        }
        switch (keeper_.heard(src, agrees)) {
        case core::ClockKeeper::Heard::Acquire:
            // The lines a robot always logged here: no more (a fault-free run's timing stays).
            source_ = src.id;
            adopt(h, src, HAL_FLASH_STR(" acquired"));
            break;
        case core::ClockKeeper::Heard::Adopt: adopt(h, src, HAL_FLASH_STR(" realigned")); break;
        case core::ClockKeeper::Heard::Rejoin: adopt(h, src, HAL_FLASH_STR(" rejoined")); break;
        case core::ClockKeeper::Heard::StepDown:
            radio_.cancel_slot();
            take_over_ = false;
            correct(h, src, off);
            break;
        case core::ClockKeeper::Heard::Follow: correct(h, src, off); break;
        case core::ClockKeeper::Heard::Ignore:
            if (agrees) break;   // a lower-ranked leader: it steps down when it hears this node
            log_ << HAL_FLASH_STR("clock ignore ") << h.origin << HAL_FLASH_STR(" slot ") << h.slot
                 << HAL_FLASH_STR(": own slot ") << slots_.slot();
            log_.end();
            break;
        }
    }
    // An agreeing message: the boundaries move by `off`, the slot number stays (a boundary
    // moved into the past fires at once: no slot is skipped or repeated).
    void correct(const SlotHeard& h, core::ClockSource src, int32_t off) {
        slots_.shift(off);
        timers_.arm_at(kSlotTimer, slots_.next_boundary());
        noted(h, src);
        const uint32_t us = RadioLink<Board>::ticks_to_us(uint32_t(off < 0 ? -off : off));
        log_ << HAL_FLASH_STR("sync slot ") << h.slot << HAL_FLASH_STR(" corr=") << int32_t(us) * (off < 0 ? -1 : 1)
             << HAL_FLASH_STR("us");
        log_.end();
    }
    // No clock yet (a robot searching, an assistance node listening), or another clock taken
    // after kAdoptAfter windows: the clock is set from the message.
    void adopt(const SlotHeard& h, core::ClockSource src, hal::FlashStr what) {
        slots_.align(h.at, h.slot, h.elapsed_ticks);
        timers_.arm_at(kSlotTimer, slots_.next_boundary());
        const bool first = !synced_ && !keeper_.leading();   // a robot's first clock
        noted(h, src);
        if (keeper_.leading()) {
            log_ << HAL_FLASH_STR("clock rejoin slot ") << h.slot << HAL_FLASH_STR(" from ") << h.origin;
        } else {
            log_ << HAL_FLASH_STR("sync slot ") << h.slot << what;
        }
        log_.end();
        if (slots_.phase() != core::SlotPhase::Comm) {
            radio_.comm_end();
            return;
        }
        if (!first) log_slot();
        radio_comm_start_keep();
        if (image_role() == core::Role::Robot) robot_.on_comm_start(slots_.slot(), slots_.phase_start(), h.at);
    }
    // The first slot message of a node that took over went out: exactly one node says this.
    void announce_take_over() {
        if (!radio_.slot_sent() || !take_over_ || !keeper_.leading()) return;
        take_over_ = false;
        log_ << HAL_FLASH_STR("clock take-over slot ") << slots_.slot();
        log_.end();
    }
    void noted(const SlotHeard& h, core::ClockSource src) {
        synced_ = true;
        synced_slot_ = h.slot;
        if (keeper_.leading()) {
            source_ = cfg_.node_id;   // rejoined: its own clock from now on
            return;
        }
        if (src.id == source_) return;
        source_ = src.id;
        log_ << HAL_FLASH_STR("clock from ") << src.id << HAL_FLASH_STR(" slot ") << h.slot;
        log_.end();
    }

    void log_slot() {
        log_ << HAL_FLASH_STR("slot ") << slots_.slot();
        log_.end();
    }

    // Line console on the log UART: "info", "reboot", "hang".
    void console_byte(uint8_t b) {
        if (b == '\r' || b == '\n') {
            if (line_len_) run_command();
            line_len_ = 0;
            return;
        }
        if (line_len_ < sizeof(line_)) line_[line_len_++] = char(b);
    }

    bool line_is(hal::FlashChars cmd) const {
        uint8_t i = 0;
        for (; i < line_len_; ++i)
            if (hal::flash_read(cmd.p + i) != line_[i]) return false;
        return hal::flash_read(cmd.p + i) == 0;
    }

    void run_command() {
        if (line_is(HAL_FLASH_CHARS("info"))) {
            banner();
        } else if (line_is(HAL_FLASH_CHARS("radio"))) {
            radio_.report();
        } else if (line_is(HAL_FLASH_CHARS("probe"))) {
            radio_.probe(Clock::now());
            rearm_radio();
        } else if (line_is(HAL_FLASH_CHARS("reboot"))) {
            log_ << HAL_FLASH_STR("rebooting");
            log_.end();
            Board::LogUart::flush();
            Board::Watchdog::force_reset();
        } else if (line_is(HAL_FLASH_CHARS("hang"))) {
            // Stops feeding the watchdog, as a firmware bug would: it must reset the node.
            log_ << HAL_FLASH_STR("hanging");
            log_.end();
            for (;;) Board::Power::spin();
        } else {
            log_ << HAL_FLASH_STR("? unknown command");
            log_.end();
        }
    }

    core::Role image_role() const {
        if (Image::kFixed) return Image::kRole;   // (not `?:`: its lvalue would odr-use kRole)
        return image_role_;
    }
    core::Role image_role_;
    core::Log<typename Board::LogUart> log_;
    Timers timers_;
    core::NodeConfig cfg_ = core::default_config(core::Role::Robot);
    core::ConfigStatus cfg_status_ = core::ConfigStatus::Blank;
    core::SlotClock slots_;
    uint8_t reset_flags_ = 0;
    uint32_t heartbeats_ = 0;
    uint16_t bumps_ = 0;
    RadioLink<Board> radio_;
    RobotBehavior<Board> robot_{radio_};
    core::ClockKeeper keeper_;
    uint32_t boot_at_ = 0;
    bool take_over_ = false;   // leading since the last window: says so when its message goes out
    bool provisional_ = false; // an assistance node after power-on: a running clock heard is rejoined
    bool synced_ = false;      // a slot message set the clock; the last one was for synced_slot_
    uint16_t synced_slot_ = 0;
    uint16_t source_ = 0;      // the node it came from
    char line_[16] = {};
    uint8_t line_len_ = 0;
};

}  // namespace app
