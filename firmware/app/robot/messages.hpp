#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) on the radio: the peers table filled from the
// state messages heard, and this robot's state and decision sent in its turn.
#include "app/robot_behavior.hpp"

namespace app {

template <class Board>
inline void RobotBehavior<Board>::on_state(const net::StateMsg& m) {
    if (!configured_ || m.id == self_) return;
    if (m.id >= n_ || m.id >= kMaxRobots) {   // no robot of this game: never an index into peers_
        radio().reject_state();
        return;
    }
    if (m.decision == net::kMoveFailed) {   // in the movement phase, not a decision
        if (m.slot == slot_) move_failed_heard(uint8_t(m.id));
        return;
    }
    Peer& p = peers_[m.id];
    p.heard = true;
    p.x = m.x;
    p.t_e = m.t_e;
    p.type = m.type == net::VehicleType::UR ? game::VehicleType::kUR : game::VehicleType::kSR;
    p.decision = m.decision;
    p.slot = m.slot;
    if (m.x >= int16_t(exp_.L)) p.escaped = true;
}

template <class Board>
inline void RobotBehavior<Board>::after_radio(uint32_t now) {
    if (phase_ == Phase::Deciding) try_decide(now, false);
}

// Robots that become ready together (every state at the window's start, every decision
// on the last state heard) go on air kSendSpacingMs apart in game order: two frames
// started within a CCA time of each other would collide where both are heard.
template <class Board>
inline void RobotBehavior<Board>::queue_send(uint8_t what) {
    // A decision says the state too: the state's second copy is dropped, its turn not awaited.
    const uint8_t queued = uint8_t(pending_send_ & ~kSendStateAgain);
    pending_send_ = uint8_t(queued | what);
    if (queued && (due_mask_ & (1u << kDueSend))) return;
    // Not before the slot message's flood has settled (sent 50 ms in, forwards within ~30 ms).
    // Ready later (a decision on a frame just heard): wait out that frame's sender, which may
    // send its own decision right behind it, and stagger the robots the same frame made ready.
    const uint32_t now = Clock::now();
    const uint32_t first = window_start_ + ticks_ms(senses_late() ? kQuietFirstSendMs : kFirstSendMs);
    arm(kDueSend, int32_t(now - first) > 0 ? now + ticks_ms(kSendSpacingMs + 2u * self_)
                                           : first + ticks_ms(uint32_t(kSendSpacingMs) * self_));
}

// At TYPES and STATE an acting robot's decision goes on air twice (try_decide asks for the copy
// with kSendRepeat). The decisions of the two groups' chains (each robot's on its mate's) run
// side by side: two frames that start within a CCA time of each other collide, and with one hop
// nothing else repeats them (no forwards). The copy goes in the robot's own turn of a round
// kRepeatRoundMs into the window, kSendSpacingMs apart in game order (no two copies at once,
// before the decision deadline: a mate waiting for the decision still gets it); decided after
// its turn, kRepeatMs + 2 ms per game index after the first. It is a message of its own with the
// same fields: a robot that heard the first takes the second as the same decision.
// At NOCOMM and RANDOM a decision goes out in its robot's own turn, behind its state.
// At TYPES and STATE with one hop a state goes out twice the same way (kSendStateAgain) when the
// robot is still undecided at its turn (at the other levels it has decided before its state
// goes out): a mate that lost it (two frames started together) would wait for it, and this
// robot for that mate's decision, until the deadline.
template <class Board>
inline void RobotBehavior<Board>::try_send(uint32_t now) {
    while (pending_send_) {
        const uint8_t sending = pending_send_;
        const bool state = sending & (kSendState | kSendStateAgain);
        const net::StateMsg m = state_msg(state && !escaped_ ? net::kUndecided : int8_t(action_));
        if (!radio().send_state(m, now, exp_.state_hops, escaped_)) {   // escaped: the last report
            arm(kDueSend, now + ticks_ms(5));   // the previous message is still going out
            return;
        }
        pending_send_ &= uint8_t(state ? ~(kSendState | kSendStateAgain) : ~(kSendDecision | kSendRepeat));
        if (escaped_) reported_ = true;
        const uint32_t turn = window_start_ + ticks_ms(kRepeatRoundMs) + ticks_ms(kSendSpacingMs) * self_;
        if (!state && (sending & kSendRepeat)) {
            pending_send_ = kSendDecision;
            arm(kDueSend, int32_t(now - turn) < 0 ? turn : now + ticks_ms(kRepeatMs) + ticks_ms(2) * self_);
            return;
        }
        if ((sending & kSendState) && phase_ == Phase::Deciding && exp_.state_hops == 1 && int32_t(now - turn) < 0) {
            pending_send_ |= kSendStateAgain;
            arm(kDueSend, turn);
            return;
        }
    }
}

// This robot's state, with `decision` (an action, kUndecided or kMoveFailed), for the slot.
template <class Board>
__attribute__((noinline)) net::StateMsg RobotBehavior<Board>::state_msg(int8_t decision) const {
    net::StateMsg m;
    m.id = self_;
    m.group = uint8_t(group_);
    m.type = type_ == game::VehicleType::kUR ? net::VehicleType::UR : net::VehicleType::SR;
    m.x = int8_t(x_);
    m.t_e = uint16_t(t_e_);
    m.decision = decision;
    m.slot = slot_;
    return m;
}

// Heard in the movement phase (stop_and_return sends it, one hop): the robot of the cell ahead,
// which this robot follows into its cell, failed its move and drives back into that cell. The
// contract blocks this move too, at no cost. The contact that tells it otherwise (that robot
// backing into it) comes too late at the end of a long chain: the links pass one at a time,
// and the last lands up to 2.8 s into the phase, reaching a follower a whole cell from its
// start cell half a second into the window, after the slot's accounting (docs/compare.md).
template <class Board>
inline void RobotBehavior<Board>::move_failed_heard(uint8_t id) {
    if (move_dir_ <= 0 || !(phase_ == Phase::Moving || (phase_ == Phase::Standing && moved_))) return;
    const Peer& p = peers_[id];
    const bool mate = (id < exp_.n_east) == (group_ == game::Group::kEast);   // in the cell ahead as in ahead()
    if (p.slot != slot_ || p.x != (mate ? x_ + 1 : exp_.L - 2 - x_) || p.decision != (mate ? game::kForward : game::kBack))
        return;
    moved_ = false;
    occupant_back_ = true;
    stop_and_return(Clock::now(), Result::Blocked);   // no contact: it coasts to a stop
}

}  // namespace app
