#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) and its position journal (core/journal.hpp):
// the records it writes (accounted slots; moves under way with their dead-reckoned
// progress), and the resume after a reset: the newest record read at boot, applied when the
// slot clock is heard again, and the drive back into a cell of a robot cut mid-move.
#include "app/robot_behavior.hpp"

namespace app {

// At boot: the newest record of this experiment (the tag is the experiment block's CRC).
template <class Board>
inline void RobotBehavior<Board>::open_journal(const uint8_t (&raw)[core::kExperimentSize]) {
    exp_tag_ = core::journal_tag(raw, core::kExperimentSize);
    const core::JournalScan s = core::scan_journal([](uint8_t i, uint8_t* buf) {
        Board::Eeprom::read(uint16_t(core::kJournalAddress + uint16_t(i) * core::kJournalRecordSize), buf,
                            core::kJournalRecordSize);
    });
    journal_.start(s);
    have_saved_ = s.found && s.newest.tag == exp_tag_;
    if (!s.found) return;
    saved_ = s.newest;
    log_ << HAL_FLASH_STR("journal: slot ") << saved_.slot << HAL_FLASH_STR(" x=") << int32_t(saved_.x)
         << HAL_FLASH_STR(" te=") << saved_.t_e << HAL_FLASH_STR(" seq=") << saved_.seq;
    if (saved_.flags & core::kJournalMoving)
        log_ << HAL_FLASH_STR(" moving a=") << ((saved_.flags & core::kJournalBack) ? HAL_FLASH_STR("-1") : HAL_FLASH_STR("1"))
             << HAL_FLASH_STR(" at ") << int32_t(saved_.progress_mm) << HAL_FLASH_STR("mm");
    if (!have_saved_) log_ << HAL_FLASH_STR(": another experiment's, ignored");
    log_.end();
}

// The first time the slot clock is heard after boot (game slot: beacon slot - start + 1).
template <class Board>
inline void RobotBehavior<Board>::resume(int32_t game_slot, uint32_t window_start) {
    const uint16_t fresh_slot = uint16_t(game_slot > 1 ? game_slot - 1 : 0);
    if (!have_saved_) {
        journal(0, 0, fresh_slot);   // the run's first record: supersedes any other experiment's
        return;
    }
    // The boot's time into the recorded slot's movement phase (the clock counts from the boot).
    const int32_t back = game_slot - int32_t(saved_.slot);
    const uint32_t phase = window_start - uint32_t(back) * kSlotTicks + kSecond;
    const int32_t boot_ms = back >= 0 && back <= 8 ? int32_t(boot_at_ - phase) / int32_t(kSecond / 1000u)
                                                   : core::kJournalUnknownMs;
    // A record written while driving takes a poll per byte (next_journal_byte), and a poll to start.
    const core::JournalMotion m{uint16_t(core::kJournalRecordSize * kPollMs + kPollMs), Board::kMotorTauMs,
                                int16_t(int32_t(Board::kNoLoadSpeedMmS) * Board::kCruiseDuty / 255 - Board::kLoadSpeedMmS),
                                Board::kCellMm};
    const int16_t cut = core::cut_progress_mm(saved_, boot_ms, m);
    const core::ResumePlan p = core::plan_resume(saved_, game_slot, Board::kCellMm, cut);
    if (!p.resume) {
        log_ << HAL_FLASH_STR("resume: new run (journal slot ") << saved_.slot << HAL_FLASH_STR(", now slot ")
             << game_slot << HAL_FLASH_STR("): starting fresh");
        log_.end();
        journal(0, 0, fresh_slot);
        return;
    }
    x_ = p.x;
    t_e_ = p.t_e;
    collisions_ = p.collisions;
    escaped_ = p.escaped;
    log_ << HAL_FLASH_STR("resume slot ") << game_slot << HAL_FLASH_STR(" x=") << int32_t(x_) << HAL_FLASH_STR(" te=")
         << t_e_ << HAL_FLASH_STR(" from journal (slot ") << saved_.slot << HAL_FLASH_STR(", ") << p.missed
         << HAL_FLASH_STR(" down, ") << int32_t(p.offset_mm) << HAL_FLASH_STR("mm off")
         << (escaped_ ? HAL_FLASH_STR(", escaped)") : HAL_FLASH_STR(")"));
    log_.end();
    if (escaped_) return;
    const int16_t off = p.offset_mm < 0 ? int16_t(-p.offset_mm) : p.offset_mm;
    if (off <= kRecoverMinMm) return;
    recover_um_ = int32_t(p.offset_mm) * 1000;
    rec_finish_ = int8_t(p.x - saved_.x);
    // Off its cell until the drive back: a reset before it must find the offset again.
    journal(uint8_t(core::kJournalMoving | core::kJournalReturning), p.offset_mm, uint16_t(game_slot > 0 ? game_slot : 0));
}

template <class Board>
inline void RobotBehavior<Board>::journal(uint8_t flags, int16_t progress_mm, uint16_t slot) {
    core::JournalRecord r;
    r.seq = 0;
    r.tag = exp_tag_;
    r.slot = slot;
    r.x = int8_t(x_);
    r.flags = uint8_t(flags | (escaped_ ? core::kJournalEscaped : 0));
    r.t_e = uint16_t(t_e_ > 0xFFFF ? 0xFFFF : t_e_);
    r.collisions = collisions_;
    r.progress_mm = progress_mm;
    r.speed_mm_s = odo_.speed_mm_s();
    r.at_ms = (flags & core::kJournalDriving)
                  ? uint16_t((Clock::now() - (window_start_ + kSecond)) / (kSecond / 1000u)) : uint16_t(0);
    journal_.submit(r);
    if (!(due_mask_ & (1u << kDueJournal))) arm(kDueJournal, Clock::now());
}

// While moving, each time the last record is out: where the body would stop if cut now.
template <class Board>
inline void RobotBehavior<Board>::journal_progress() {
    if (journal_.busy() || (phase_ != Phase::Moving && phase_ != Phase::Settling && phase_ != Phase::Returning)) return;
    const bool back = phase_ == Phase::Settling || phase_ == Phase::Returning || recovering_ || result_ != Result::Ok;
    journal(uint8_t(core::kJournalMoving | (dir_ == drivers::Direction::Backward ? core::kJournalBack : 0) |
                    (back ? core::kJournalReturning : 0) | (phase_ != Phase::Settling ? core::kJournalDriving : 0)),
            int16_t((odo_.travelled_um() + rec_offset_um_) / 1000), slot_);
}

// From the start cell's centre (a recovery: from its target cell's), coast included.
template <class Board>
inline int32_t RobotBehavior<Board>::displacement_um() const {
    return odo_.travelled_um() + odo_.coast_um() + rec_offset_um_;
}

// The first movement phase after a resume off its cell's centre: drive back to it, as the
// way back of a failed move does (robot/motion.hpp), from the estimated displacement.
template <class Board>
inline void RobotBehavior<Board>::start_recovery(uint32_t now) {
    result_ = Result::Ok;
    hit_ = 0;
    occupant_back_ = false;
    moved_ = false;
    move_dir_ = 0;
    queue_move_ = false;
    recovering_ = true;
    rec_offset_um_ = recover_um_;
    recover_um_ = 0;
    log_ << HAL_FLASH_STR("slot ") << slot_ << HAL_FLASH_STR(": back into cell x=") << int32_t(x_)
         << HAL_FLASH_STR(" from ") << int32_t(rec_offset_um_ / 1000) << HAL_FLASH_STR("mm");
    log_.end();
    // dir_ is the displacement's sign: the drive goes the other way.
    dir_ = rec_offset_um_ > 0 ? drivers::Direction::Forward : drivers::Direction::Backward;
    odo_.reset(now);
    return_bumps_ = 0;
    const drivers::Direction drive =
        dir_ == drivers::Direction::Forward ? drivers::Direction::Backward : drivers::Direction::Forward;
    arm(kDueMove, move_.start_for(drive, now, ticks_ms(Board::kCellTravelMs), Board::kReturnDuty));
    arm(kDuePoll, now + ticks_ms(kPollMs));
    phase_ = Phase::Returning;
}

// A recovery driving forward stops on the ranger as any forward move does. Finishing a cut
// move into the cell ahead, it takes its start cell back instead; else it stands where it is.
template <class Board>
__attribute__((always_inline)) inline bool RobotBehavior<Board>::recovery_blocked(uint32_t now) {
    if (!recovering_ || dir_ != drivers::Direction::Backward || gap_now_mm() >= int32_t(Board::kSafetyStopMm))
        return false;
    cut_drive();
    disarm(kDueMove);
    disarm(kDuePoll);
    log_ << HAL_FLASH_STR("slot ") << slot_ << HAL_FLASH_STR(": way into cell x=") << int32_t(x_)
         << HAL_FLASH_STR(" blocked (ranger)");
    if (rec_finish_ > 0) {
        x_ = int16_t(x_ - rec_finish_);
        rec_offset_um_ += int32_t(rec_finish_) * int32_t(Board::kCellMm) * 1000;
        rec_finish_ = 0;
        log_ << HAL_FLASH_STR(": back to x=") << int32_t(x_);
        log_.end();
        recover_um_ = displacement_um();
        rec_offset_um_ = 0;
        start_recovery(now);
        return true;
    }
    log_.end();
    end_return(now);
    return true;
}

}  // namespace app
