#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) and its bumpers (front INT0, rear INT1): which
// hits are the contract's collisions, and what the robot does on each.
#include "app/robot_behavior.hpp"

namespace app {

template <class Board>
inline void RobotBehavior<Board>::on_bumper(uint32_t now, uint8_t ends) {
    if (!configured_ || escaped_) return;
    if (ends & hal::kEventBumper) back_ |= kFrontTouched;
    const uint8_t ahead = this->ahead();
    // Going forward into a cell whose occupant moved away, hit at the front: the occupant came
    // back, as below.
    const bool back_ahead = phase_ == Phase::Moving && (ends & hal::kEventBumper) &&
                            dir_ == drivers::Direction::Forward && (ahead & kAheadLeaves);
    if ((phase_ == Phase::Standing && moved_) || back_ahead) {
        // Its move done, hit at the end it moved towards: that cell's occupant came back (its
        // own move failed), so this one failed too, and it drives back to its start cell: a
        // forward move is blocked at no cost, a backward one was a bump (a collision). Hit at
        // the other end: a mate following it, no cost.
        if (!(ends & travel_end())) return;
        moved_ = false;
        if (dir_ == drivers::Direction::Forward) {
            occupant_back_ = true;
            stop_and_return(now, Result::Blocked, true);
            return;
        }
        phase_ = Phase::Moving;
    }
    // The hits that are the contract's collisions. Going forward or waiting, a hit from behind
    // is a follower, blocked at no cost; stopped after most of a cell, a hit at the front is
    // that cell's occupant coming back (its own move failed): this move is blocked, no cost.
    uint8_t cost = uint8_t(ends & (hal::kEventBumper | hal::kEventBumperRear));
    if (move_dir_ >= 0) cost &= hal::kEventBumper;
    // Not going forward, its front is in a collision only when the mate ahead backs into it: an
    // opponent there came forward into the cell this one left, blocked at no cost (ahead()).
    if (move_dir_ <= 0) cost &= uint8_t(ahead | hal::kEventBumperRear);   // kMateBacksIn: the front
    if (occupant_back_) cost &= uint8_t(~travel_end());
    // Going forward, hit at the front by the robot of the cell ahead, heard to wait there: the
    // contract blocks a move into a waiting robot's cell at no cost, also when the ranger could
    // not stop it short (a body under its 10 cm floor reads as far: docs/compare.md, class 1).
    if (phase_ == Phase::Moving && dir_ == drivers::Direction::Forward && (ends & hal::kEventBumper) &&
        (ahead & kAheadWaits)) {
        stop_and_return(now, Result::Blocked, true);
        return;
    }
    if (phase_ == Phase::Moving) {
        if (!cost) {   // pushed from behind: it drives on
            track(now);
            odo_.stop_dead();
            return;
        }
        hit_ |= cost;
        stop_and_return(now, Result::Collision, true);
    } else if (phase_ == Phase::Standing || phase_ == Phase::Settling || phase_ == Phase::Returning) {
        if (cost) {
            hit_ |= cost;
            result_ = Result::Collision;   // hit while waiting, or by the robot it stopped for
        }
        if (phase_ == Phase::Standing) return;
        track(now);
        odo_.stop_dead();
        if (phase_ == Phase::Settling) {   // the bump it was waiting for
            disarm(kDuePoll);
            arm(kDueWork, now + ticks_ms(kPauseMs));
        }
        if (phase_ == Phase::Returning) {
            // Hit from behind on the way back (a mate returning the same way, faster): the
            // contact stopped it; it drives on, and the other one waits.
            if (!(ends & leading_end())) return;
            if (++return_bumps_ >= kMaxReturnBumps) {
                end_return(now);
                return;
            }
            // Hit on the way back: stop, let the other robot clear, then go on.
            cut_drive();
            disarm(kDueMove);
            disarm(kDuePoll);
            phase_ = Phase::Settling;
            arm(kDueWork, now + ticks_ms(kPauseMs));
        }
    }
}

// What the robot in the cell ahead (a mate at x + 1, an opponent at L - 2 - x) decided this
// slot, heard by radio: kMateBacksIn, a mate backing into this robot's cell; kOpponentComes,
// an opponent coming forward into it; kAheadLeaves, moving away from it; kAheadWaits, staying
// in its cell; 0, not heard or undecided; and kAheadEmpty, every other robot heard this slot
// and none in that cell (what stops a move into it is a mover into the same cell, not its
// occupant coming back). Asked at a forward move's start (a follower listens), a contact or a
// ranger stop, never in the radio window.
template <class Board>
__attribute__((noinline)) uint8_t RobotBehavior<Board>::ahead() const {
    const bool east = group_ == game::Group::kEast;
    const int16_t mate_x = int16_t(x_ + 1), opponent_x = int16_t(exp_.L - 2 - x_);
    uint8_t empty = kAheadEmpty;
    for (uint8_t i = 0; i < n_; ++i) {
        const Peer& p = peers_[i];
        if (i == self_ || p.escaped) continue;
        if (!p.heard || p.slot != slot_) {
            empty = 0;
            continue;
        }
        const bool mate = (i < exp_.n_east) == east;
        if (p.x != (mate ? mate_x : opponent_x)) continue;
        if (p.decision == (mate ? game::kForward : game::kBack)) return kAheadLeaves;
        if (p.decision == game::kWait) return kAheadWaits;
        if (p.decision == (mate ? game::kBack : game::kForward)) return mate ? kMateBacksIn : kOpponentComes;
        return 0;
    }
    return empty;
}

// The end of the body the move goes towards (hal::kEventBumper: front), and the one the
// way back leads with.
template <class Board>
inline uint8_t RobotBehavior<Board>::travel_end() const {
    return dir_ == drivers::Direction::Forward ? hal::kEventBumper : hal::kEventBumperRear;
}

template <class Board>
inline uint8_t RobotBehavior<Board>::leading_end() const {
    return uint8_t(travel_end() ^ (hal::kEventBumper | hal::kEventBumperRear));
}

// The bumper at the leading end is pressed (the switches close to ground).
template <class Board>
inline bool RobotBehavior<Board>::leading_pressed() const {
    return leading_end() == hal::kEventBumperRear ? !Board::BumperRear::read() : !Board::Bumper::read();
}

}  // namespace app
