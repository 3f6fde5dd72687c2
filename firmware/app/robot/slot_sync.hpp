#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) on the slot clock: the communication window and
// the movement phase as NodeApp opens and closes them, and the due timers that pace the work
// in between (IR samples, the decision deadline, polls, drive steps, sends).
#include "app/robot_behavior.hpp"

namespace app {

template <class Board>
inline void RobotBehavior<Board>::on_comm_start(uint16_t beacon_slot, uint32_t window_start, uint32_t now) {
    if (!configured_) return;
    if (!resume_checked_) {   // the slot clock heard for the first time since boot
        resume_checked_ = true;
        resume(int32_t(beacon_slot) - int32_t(exp_.start_slot) + 1, window_start);
    }
    if (beacon_slot < exp_.start_slot) return;
    slot_ = uint16_t(beacon_slot - exp_.start_slot + 1);
    window_start_ = window_start;
    if (escaped_) {
        if (!reported_) queue_send(kSendState);
        return;
    }
    if (back_ & kLateBack) return;   // accounted, still on its way back: it senses once back (account_way_back)
    if (phase_ == Phase::Moving || phase_ == Phase::Settling || phase_ == Phase::Returning ||
        phase_ == Phase::Standing) {
        // The last move overran its phase: stop and account for it now.
        log_ << HAL_FLASH_STR("slot ") << uint16_t(slot_ - 1) << HAL_FLASH_STR(": move overran the phase");
        log_.end();
        cut_drive();   // its odometry up to the cut: where it stands carries into the next move
        motors_.coast();
        due_mask_ &= uint8_t(1u << kDueJournal);
        const uint16_t s = slot_;
        slot_ = uint16_t(s - 1);
        finish(now);
        slot_ = s;
    }
    start_sensing(now);
}

template <class Board>
inline void RobotBehavior<Board>::start_sensing(uint32_t now) {
    ranger_.reset();
    phase_ = Phase::Sampling;   // (RANDOM, RANDOM-C, NOCOMM: late in the window, kQuietSenseMs)
    const uint32_t quiet = window_start_ + ticks_ms(kQuietSenseMs);
    arm(kDueWork, !senses_late() || int32_t(now - quiet) > 0 ? now : quiet);
}

// kStandMs into the phase, still on a way back (the move failed): the slot is accounted now,
// and the way back goes on past the phase's end, into the window, where no robot moves; the
// robot senses once back at its centre, or from where it stands kLateBackMs (kQuietLateBackMs)
// into the window.
template <class Board>
inline void RobotBehavior<Board>::account_way_back(uint32_t now) {
    if (back_ & kLateBack) {   // the window's cut-off
        end_return(now);
        return;
    }
    if ((phase_ != Phase::Settling && phase_ != Phase::Returning) || recovering_) return;
    const Phase p = phase_;
    const int32_t offset_um = rec_offset_um_;
    finish(now);
    phase_ = p;
    rec_offset_um_ = offset_um;   // the way back still ends at its start cell's centre
    back_ |= kLateBack;
    arm(kDueLateBack, window_start_ + kSlotTicks + ticks_ms(senses_late() ? kQuietLateBackMs : kLateBackMs));
}

// The way back accounted early ends (back at its centre, or cut off): where it stands is the
// offset its next move starts from; in the window it senses from there at once.
template <class Board>
inline void RobotBehavior<Board>::back_in_window(uint32_t now) {
    back_ &= uint8_t(~kLateBack);
    disarm(kDueLateBack);
    centre_um_ = displacement_um();
    rec_offset_um_ = 0;
    if (now - window_start_ < kSecond) start_sensing(now);
    else phase_ = Phase::Done;   // still the movement phase: the window's opening senses
}

template <class Board>
inline void RobotBehavior<Board>::on_comm_end() {
    if (escaped_ && reported_ && !radio_off_) {
        radio().shutdown();
        radio_off_ = true;
        log_ << HAL_FLASH_STR("radio off for good");
        log_.end();
    }
    pending_send_ = 0;
    due_mask_ &= uint8_t(~(1u << kDueSend));
}

template <class Board>
__attribute__((noinline)) void RobotBehavior<Board>::on_move_start(uint32_t now) {
    if (!configured_ || escaped_ || slot_ == 0) return;

    if (phase_ == Phase::Sampling) finish_sensing(now);   // cannot happen with a 1 s window; safe anyway
    if (phase_ == Phase::Deciding) try_decide(now, true);
    if (phase_ != Phase::Decided) return;
    if (recover_um_) {   // resumed off its cell's centre: this phase drives it back (robot/resume.hpp)
        start_recovery(now);
        return;
    }
    recovering_ = false;
    odo_.reset(now);
    rec_offset_um_ = centre_um_;   // its way back ends at its cell's centre
    result_ = Result::Ok;
    hit_ = 0;
    occupant_back_ = false;
    moved_ = false;
    move_dir_ = acting_ ? int8_t(action_) : int8_t(0);
    queue_move_ = false;
    if (x_ < 0 && queues() && move_dir_ != game::kForward) {
        const int8_t q = queue_shift();
        if (q) {
            move_dir_ = q;
            queue_move_ = true;
        }
    }
    if (move_dir_ == 0) {
        phase_ = Phase::Standing;   // accounted near the phase's end: a bump from behind may still come
        arm(kDueWork, now + ticks_ms(kStandMs));
        return;
    }
    arm(kDueLateBack, stand_end());   // account_way_back
    back_ &= uint8_t(~kFrontTouched);
    dir_ = move_dir_ > 0 ? drivers::Direction::Forward : drivers::Direction::Backward;
    return_bumps_ = 0;
    phase_ = Phase::Moving;
    const uint8_t ahead = dir_ == drivers::Direction::Forward && !queue_move_ ? this->ahead() : 0;
    // Following the robot of the cell ahead into its cell: it listens for that robot's move
    // failing (move_failed_heard), until the window.
    if (ahead & kAheadLeaves) radio().listen();
    const uint8_t touching = Board::Bumper::read() ? 0 : ahead;
    // Going forward from touching the robot of the cell ahead, heard to come at it: the swap's
    // contact is already made (the pressed bumper gives no new edge, and the ranger reads
    // nothing at 0 mm), a collision for both.
    if (touching & kSwaps) {
        hit_ |= hal::kEventBumper;
        stop_and_return(now, Result::Collision, true);
        return;
    }
    // Touching a robot that leaves the cell ahead: it drives once the contact opens, so that a
    // stop of the robot ahead is a new contact (pushing, its odometry would count the cell).
    if (touching & kAheadLeaves) {
        arm(kDueWork, now + ticks_ms(kPollMs));
        return;
    }
    start_drive(now);
}

template <class Board>
__attribute__((noinline)) void RobotBehavior<Board>::start_drive(uint32_t now) {
    gap0_mm_ = gap_now_mm();
    arm(kDueMove, move_.start_for(dir_, now, move_ticks()));
    arm(kDuePoll, now + ticks_ms(kPollMs));
}

// Waiting to drive, touching the robot ahead as it leaves (on_move_start): still touching at
// the accounting, the move is blocked.
template <class Board>
inline void RobotBehavior<Board>::wait_contact_open(uint32_t now) {
    if (Board::Bumper::read()) {
        start_drive(now);
    } else if (int32_t(now - stand_end()) < 0) {
        arm(kDueWork, now + ticks_ms(kPollMs));
    } else {
        result_ = Result::Blocked;
        finish(now);
    }
}

// The due timers in their order, each in its own test rather than a loop over them: avr-gcc
// would hoist every handler's constants out of the loop, worked out at each call (a moving
// robot's every wake-up). A handler may arm a later one, seen in this pass. Inlined into
// NodeApp::on_timer, its one caller: one save of the registers per wake-up, not two.
template <class Board>
__attribute__((always_inline)) inline void RobotBehavior<Board>::on_timer(uint32_t now) {
    uint32_t at;
    if (take_due(kDueWork, now, at)) work(at, now);
    if (take_due(kDuePoll, now, at)) {
        poll(now);
        // After the poll's own work: it must not delay a stop. (Most polls find the last
        // record still going out: the test here saves the call.)
        if (!journal_.busy()) journal_progress();
    }
    if (take_due(kDueMove, now, at)) move_step(at, now);
    if (take_due(kDueSend, now, at)) try_send(now);
    if (take_due(kDueJournal, now, at) && journal_.pump()) arm(kDueJournal, next_journal_byte(now));
    if (take_due(kDueLateBack, now, at)) account_way_back(now);
}

// Disarms `which` and gives its deadline if it is armed and due.
template <class Board>
__attribute__((always_inline)) inline bool RobotBehavior<Board>::take_due(uint8_t which, uint32_t now, uint32_t& at) {
    const uint8_t bit = uint8_t(1u << which);
    if (!(due_mask_ & bit) || int32_t(now - due_[which]) < 0) return false;
    due_mask_ &= uint8_t(~bit);
    at = due_[which];
    return true;
}

template <class Board>
inline bool RobotBehavior<Board>::next_wake(uint32_t& t) const {
    bool any = false;
    uint8_t bit = 1;
    for (uint8_t i = 0; i < kDueCount; ++i, bit = uint8_t(bit << 1))
        if ((due_mask_ & bit) && (!any || int32_t(due_[i] - t) < 0)) {
            t = due_[i];
            any = true;
        }
    return any;
}

// kJournalByteMs after this byte, or with the poll due within a millisecond after that (a
// moving robot's polls are kPollMs apart): the byte and the poll in one wake-up.
template <class Board>
inline uint32_t RobotBehavior<Board>::next_journal_byte(uint32_t now) const {
    const uint32_t at = now + ticks_ms(kJournalByteMs);
    if ((due_mask_ & (1u << kDuePoll)) && due_[kDuePoll] - at <= ticks_ms(kPollMs) - ticks_ms(kJournalByteMs))
        return due_[kDuePoll];
    return at;
}

template <class Board>
inline void RobotBehavior<Board>::arm(uint8_t which, uint32_t at) {
    due_[which] = at;
    due_mask_ |= uint8_t(1u << which);
}

template <class Board>
inline void RobotBehavior<Board>::disarm(uint8_t which) { due_mask_ &= uint8_t(~(1u << which)); }

template <class Board>
inline void RobotBehavior<Board>::work(uint32_t at, uint32_t now) {
    if (phase_ == Phase::Sampling) {
        ranger_.sample();
        if (ranger_.samples() < kSamples) arm(kDueWork, at + ticks_ms(kSampleGapMs));
        else finish_sensing(now);
    } else if (phase_ == Phase::Deciding) {
        try_decide(now, int32_t(now - (window_start_ + ticks_ms(kDecideDeadlineMs))) >= 0);
    } else if (phase_ == Phase::Settling) {
        // Hit at the leading end on the way back: wait while that bumper is still pressed
        // (going on would push the mate it hit off its cell).
        if (leading_pressed()) {
            arm(kDueWork, now + ticks_ms(kPauseMs));
            return;
        }
        // Drive back until the displacement, coast included, is zero.
        disarm(kDuePoll);
        track(now);
        phase_ = Phase::Returning;
        const drivers::Direction back =
            dir_ == drivers::Direction::Forward ? drivers::Direction::Backward : drivers::Direction::Forward;
        arm(kDueMove, move_.start_for(back, now, ticks_ms(Board::kCellTravelMs), Board::kReturnDuty));
        arm(kDuePoll, now + ticks_ms(kPollMs));
    } else if (phase_ == Phase::Moving) {
        if (!move_.moving()) wait_contact_open(now);
    } else if (phase_ == Phase::Standing) {
        finish(now);
    } else if (phase_ == Phase::Returning) {
        end_return(now);   // the cut-off point computed at the last poll
    }
}

}  // namespace app
