#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) in the movement phase: the drive and its dead
// reckoning, the IR polls of a move, the stop and the way back, standing to the phase's end,
// and the slot's accounting (x, t_e, collisions; escape).
#include "app/robot_behavior.hpp"

namespace app {

// Cuts the drive on the way back; the coast covers the rest.
// Then it stands, accounted near the phase's end like a robot that waits: a blocked robot
// can still be hit by the mate it stopped for backing into it (the contract's swap), and so
// can one whose move is done (on_bumper).
template <class Board>
inline void RobotBehavior<Board>::end_return(uint32_t now) {
    cut_drive();
    disarm(kDueMove);
    disarm(kDuePoll);
    if (back_ & kLateBack) {   // accounted at the window's opening (robot/slot_sync.hpp)
        back_in_window(now);
        return;
    }
    stand(now);
}

// The slot's accounting, kStandMs into the movement phase.
template <class Board>
inline uint32_t RobotBehavior<Board>::stand_end() const {
    return window_start_ + kSecond + ticks_ms(kStandMs);
}

template <class Board>
inline void RobotBehavior<Board>::stand(uint32_t now) {
    if (int32_t(stand_end() - now) > 0) {
        phase_ = Phase::Standing;
        arm(kDueWork, stand_end());
    } else {
        disarm(kDueWork);
        finish(now);
    }
}

// Integrates own travel up to `now` with the drive applied so far.
template <class Board>
inline void RobotBehavior<Board>::track(uint32_t now) {
    odo_.advance(now, motors_.duty(), int8_t(motors_.direction()));
}

// Cuts the drive at once, then integrates own travel up to that instant with the drive it
// had: on the AVR advance() takes a while, and running it first would leave the motors on
// longer than the dead reckoning counts (a systematic drift, a fraction of a mm a move).
template <class Board>
inline void RobotBehavior<Board>::cut_drive() {
    const uint8_t duty = motors_.duty();
    const int8_t dir = int8_t(motors_.direction());
    const uint32_t t = Clock::now();
    move_.abort(t);
    odo_.advance(t, duty, dir);
}

// A move ends at the target cell's centre: a cell's travel less the offset it starts with
// along its direction, at the cruise speed (the drive's distance, coast included, grows with
// the cruise time at exactly that speed).
template <class Board>
__attribute__((noinline)) uint32_t RobotBehavior<Board>::move_ticks() const {
    constexpr uint32_t cruise_mm_s = uint32_t(Board::kNoLoadSpeedMmS) * Board::kCruiseDuty / 255 - Board::kLoadSpeedMmS;
    constexpr int32_t ticks_per_um_q12 = int32_t((kSecond * 4096u + cruise_mm_s * 500u) / (cruise_mm_s * 1000u));
    int32_t ahead_um = dir_ == drivers::Direction::Forward ? centre_um_ : -centre_um_;
    if (ahead_um > int32_t(Board::kCellMm) * 500) ahead_um = int32_t(Board::kCellMm) * 500;   // half a cell at most
    return uint32_t(int32_t(ticks_ms(Board::kCellTravelMs)) - ((ahead_um * ticks_per_um_q12) >> 12));
}

template <class Board>
inline void RobotBehavior<Board>::move_step(uint32_t at, uint32_t now) {
    if (!move_.moving()) return;
    const uint8_t duty = motors_.duty();   // the step changes the drive: integrate after it
    const int8_t dir = int8_t(motors_.direction());
    const uint32_t t = Clock::now();
    const uint32_t next = move_.step(at);
    odo_.advance(t, duty, dir);
    if (next) {
        arm(kDueMove, next);
        return;
    }
    if (phase_ == Phase::Moving) {
        disarm(kDuePoll);
        moved_ = true;
        journal(uint8_t(core::kJournalMoving | (dir_ == drivers::Direction::Backward ? core::kJournalBack : 0)),
                int16_t(odo_.travelled_um() / 1000), slot_);
        stand(now);
    } else if (phase_ == Phase::Returning) {
        end_return(now);
    }
}

// Inlined into on_timer, its one caller (-Os would call it): every 10 ms of a move, one call and
// one save of the registers fewer, for no flash.
template <class Board>
__attribute__((always_inline)) inline void RobotBehavior<Board>::poll(uint32_t now) {
    track(now);
    if (phase_ == Phase::Settling) {   // watching an object that came at it
        const int16_t gap = int16_t(gap_now_mm());
        // Under the ranger's 10 cm floor it cannot tell (closer still, the GP2Y0A21's output
        // falls and reads as farther): once there, the object is all but touching.
        const int16_t floor = int16_t(drivers::gp2y0a21::kMinMm);
        if (watch_gap_mm_ <= floor || gap <= floor || watch_gap_mm_ - gap >= int16_t(kStillMm)) {
            if (watch_gap_mm_ > floor) watch_gap_mm_ = gap;
            arm(kDuePoll, now + ticks_ms(kPauseMs));
        } else {
            arm(kDueWork, now);   // it has stopped: go back now
        }
        return;
    }
    if (phase_ == Phase::Returning) {
        if (recovery_blocked(now)) return;
        // Still to go back, once the coast is counted; cut now, or between two polls.
        const int32_t s = int8_t(dir_);
        const int32_t left_um = s * displacement_um();
        const int32_t speed = -s * odo_.speed_mm_s();
        if (left_um <= 0) {
            end_return(now);
        } else if (speed > 0 && left_um < speed * int32_t(kPollMs)) {
            arm(kDueWork, now + uint32_t(left_um) * kSecond / (uint32_t(speed) * 1000u));
        } else {
            arm(kDuePoll, now + ticks_ms(kPollMs));
        }
        return;
    }
    if (phase_ != Phase::Moving) return;
    if (dir_ == drivers::Direction::Forward) {
        const int32_t gap = gap_now_mm();
        // Under the stop distance, and closing: a robot that starts under it behind a mate that
        // stands off its cell centre follows that mate when it moves on.
        if (gap < int32_t(Board::kSafetyStopMm) && gap < gap0_mm_ - int32_t(kClosingMarginMm)) {
            const int32_t closed = gap0_mm_ - gap, own = odo_.travelled_um() / 1000;
            closed_mm_ = int16_t(closed);
            own_mm_ = int16_t(own);
            // Closing at about twice the own speed: the object comes towards us. A queued
            // robot following its head in stops only because the head did: no cost. Both
            // figures are whole mm: a stop a millimetre from the start (the robots stand a
            // little closer than nominal) is not taken for an oncoming object. Stopped after
            // most of a cell, the cell ahead was free: what comes now is its occupant coming
            // back (its own move failed), and the contract blocks this move at no cost; a cell
            // every robot's state says empty has no occupant to come back (two movers into it).
            const uint8_t ahead = this->ahead();
            occupant_back_ = (own >= int32_t(kFreeAheadMm) && !(ahead & kAheadEmpty)) || (ahead & kAheadLeaves);
            // The robot of the cell ahead heard to come at it: the two swap places, a collision
            // for both, however few millimetres they closed before their rangers stopped them.
            const bool coming =
                !occupant_back_ && ((ahead & kSwaps) || 2 * closed > 3 * own + 2 * int32_t(kClosingMarginMm));
            stop_and_return(now, !queue_move_ && coming ? Result::Collision : Result::Blocked);
            return;
        }
    }
    arm(kDuePoll, now + ticks_ms(kPollMs));
}

// `bumped`: stopped dead by the contact, not coasting.
template <class Board>
__attribute__((noinline)) void RobotBehavior<Board>::stop_and_return(uint32_t now, Result r, bool bumped) {
    cut_drive();
    if (bumped) odo_.stop_dead();
    disarm(kDueMove);
    disarm(kDuePoll);
    result_ = r;
    if (r == Result::Collision && !bumped) hit_ |= hal::kEventBumper;   // seen coming at the front
    phase_ = Phase::Settling;
    arm(kDueWork, now + ticks_ms(r == Result::Collision && !bumped ? kWatchMs : kPauseMs));
    if (r == Result::Collision && !bumped) {
        watch_gap_mm_ = int16_t(gap_now_mm());
        arm(kDuePoll, now + ticks_ms(kPauseMs));
    }
    // Its move failed: a robot following it into its cell is blocked too (move_failed_heard).
    radio().listen();   // until the window
    radio().send_state(state_msg(net::kMoveFailed), now, 1);
}

template <class Board>
inline void RobotBehavior<Board>::finish(uint32_t now) {
    (void)now;
    const bool advanced = result_ == Result::Ok && moved_;
    if (advanced) x_ = int16_t(x_ + move_dir_);
    // Off its cell's centre (a bump, a way back cut short): the next move ends at the centre.
    int32_t centre = displacement_um();
    if (advanced) centre -= move_dir_ > 0 ? int32_t(Board::kCellMm) * 1000 : -int32_t(Board::kCellMm) * 1000;
    centre_um_ = centre;
    t_e_ += 1;
    const uint8_t ends = result_ != Result::Collision ? 0 : hit_ == (hal::kEventBumper | hal::kEventBumperRear) ? 2 : 1;
    t_e_ += int32_t(params_.k) * ends;
    collisions_ = uint16_t(collisions_ + ends);
    log_ << HAL_FLASH_STR("slot ") << slot_ << HAL_FLASH_STR(" x=") << int32_t(x_) << HAL_FLASH_STR(" d=") << d_
         << HAL_FLASH_STR(" a=") << int32_t(acting_ ? action_ : 0) << HAL_FLASH_STR(" res=")
         << (ends == 2 ? HAL_FLASH_STR("col2") : ends ? HAL_FLASH_STR("col")
                                           : result_ == Result::Blocked ? HAL_FLASH_STR("blk") : HAL_FLASH_STR("ok"))
         << HAL_FLASH_STR(" te=") << t_e_;
    if (result_ != Result::Ok && closed_mm_ >= 0)
        log_ << HAL_FLASH_STR(" closed=") << int32_t(closed_mm_) << HAL_FLASH_STR("mm own=") << int32_t(own_mm_)
             << HAL_FLASH_STR("mm");
    log_.end();
    closed_mm_ = -1;
    phase_ = Phase::Done;
    recovering_ = false;
    rec_offset_um_ = 0;
    if (x_ >= params_.L) {
        escaped_ = true;
        motors_.coast();
        log_ << HAL_FLASH_STR("escaped slot ") << slot_ << HAL_FLASH_STR(" te=") << t_e_
             << HAL_FLASH_STR(" collisions=") << collisions_ << HAL_FLASH_STR(" sent=") << radio().states_sent()
             << HAL_FLASH_STR(" heard=") << radio().states_heard() << HAL_FLASH_STR(" stack_unused=")
             << stack_unused();
        log_.end();
    }
    journal(0, 0, slot_);   // accounted, standing
}

}  // namespace app
