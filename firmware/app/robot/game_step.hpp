#pragma once
// app::RobotBehavior (app/robot_behavior.hpp), the game step: what the robot observes (its own
// sensing, and at the radio levels the peers' states), its decision (game::decide) and, queued
// outside the entrance, the shift it makes with its group's head.
#include "app/robot_behavior.hpp"

namespace app {

template <class Board>
inline bool RobotBehavior<Board>::radio_level() const {
    return params_.policy == game::Policy::kTypes || params_.policy == game::Policy::kState;
}

// RANDOM, RANDOM-C and NOCOMM with one hop sense late in the window (kQuietSenseMs).
template <class Board>
inline bool RobotBehavior<Board>::senses_late() const { return !radio_level() && exp_.state_hops == 1; }

template <class Board>
inline bool RobotBehavior<Board>::queues() const { return exp_.n_east > 1 || exp_.n_west > 1; }

template <class Board>
inline bool RobotBehavior<Board>::broadcasts() const { return radio_level() || queues(); }

// A mate's (or own) x and decision this slot; false if not heard.
template <class Board>
inline bool RobotBehavior<Board>::member(uint8_t i, int16_t& x, int8_t& decision) const {
    if (i == self_) {
        x = x_;
        decision = acting_ ? int8_t(action_) : int8_t(0);
        return true;
    }
    const Peer& p = peers_[i];
    if (!p.heard || p.escaped || p.slot != slot_) return false;
    x = p.x;
    decision = p.decision;
    return true;
}

// The queue shift this slot for a queued robot: +1 follow the head in, -1 back up, 0 stay.
// Close-up: a robot that missed its head's move in (a lost frame) finds the place ahead of it
// empty once it has heard every mate of the slot, and moves up then (never with an ideal radio).
template <class Board>
inline int8_t RobotBehavior<Board>::queue_shift() const {
    bool head_in = false, mate_back = false, ahead_taken = false, all_heard = true;
    for (uint8_t i = 0; i < n_; ++i) {
        if (group_of(i) != group_ || i == self_ || peers_[i].escaped) continue;
        int16_t x;
        int8_t dec;
        if (!member(i, x, dec)) {
            all_heard = false;
            continue;
        }
        if (x == -1 && dec == game::kForward) head_in = true;
        if (x == 0 && dec == game::kBack) mate_back = true;
        if (x == x_ + 1) ahead_taken = true;
    }
    if (head_in) return x_ < -1 ? int8_t(1) : int8_t(0);
    if (mate_back) return int8_t(-1);
    return x_ < -1 && all_heard && !ahead_taken ? int8_t(1) : int8_t(0);
}

template <class Board>
inline game::Group RobotBehavior<Board>::group_of(uint8_t i) const {
    return i < exp_.n_east ? game::Group::kEast : game::Group::kWest;
}

// Cell in the contract's numbering, virtual cells included (-1 / L for a queue head).
template <class Board>
inline int16_t RobotBehavior<Board>::cell_of(game::Group g, int16_t x) const {
    return g == game::Group::kEast ? x : int16_t(params_.L - 1 - x);
}

template <class Board>
inline game::Observation RobotBehavior<Board>::base_observation() const {
    game::Observation o;
    o.group = group_;
    o.x = x_;
    o.t_e = t_e_;
    o.d = d_;
    o.sensed_is_mate = false;
    o.mate_action = game::kWait;
    o.opp_type = game::VehicleType::kSR;
    o.opp_x = 0;
    o.opp_t_e = 0;
    o.own_rear_x = x_;
    o.opp_rear_x = params_.L;
    o.priority = true;
    o.opp_group_present = true;
    return o;
}

// A robot of the game not escaped whose state of this slot has not been heard (every frame
// heard in the window asks again: cheaper than radio_observation).
template <class Board>
inline bool RobotBehavior<Board>::peer_missing() const {
    for (uint8_t i = 0; i < n_; ++i) {
        const Peer& p = peers_[i];
        if (i != self_ && !p.escaped && (!p.heard || p.slot != slot_)) return true;
    }
    return false;
}

// Fills the radio fields from the peers heard this slot, as game::World::observe does
// from the true state. Returns false while something the decision needs is missing:
// `missing` has a bit per robot (game index) not heard this slot, `sensed` is the robot
// identified in the sensed cell (0xFF: none).
template <class Board>
inline bool RobotBehavior<Board>::radio_observation(game::Observation& o, uint8_t& sensed, uint32_t& missing) const {
    bool complete = true;
    missing = 0;
    int16_t rear[2] = {params_.L, params_.L}, front[2] = {-1, -1};
    bool any_front[2] = {false, false};
    uint8_t count[2] = {0, 0};
    const uint8_t g = uint8_t(group_), og = uint8_t(1 - g);
    const int16_t dir = group_ == game::Group::kEast ? 1 : -1;
    const int16_t target = int16_t(cell_of(group_, x_) + dir * d_);
    sensed = 0xFF;
    for (uint8_t i = 0; i < n_; ++i) {
        int16_t x;
        if (i == self_) {
            x = x_;
        } else {
            const Peer& p = peers_[i];
            if (p.escaped) continue;
            if (!p.heard || p.slot != slot_) {
                complete = false;
                missing |= uint32_t(1) << i;
                continue;
            }
            x = p.x;
            if (d_ && x >= 0 && x < params_.L && cell_of(group_of(i), x) == target) sensed = i;
        }
        const uint8_t gi = uint8_t(group_of(i));
        if (x < rear[gi]) rear[gi] = x;
        if (!any_front[gi] || x > front[gi]) front[gi] = x;
        any_front[gi] = true;
        ++count[gi];
    }
    if (sensed != 0xFF) {
        const Peer& p = peers_[sensed];
        o.sensed_is_mate = group_of(sensed) == group_;
        o.mate_action = o.sensed_is_mate && p.decision != net::kUndecided ? game::Action(p.decision) : game::kWait;
        o.opp_type = o.sensed_is_mate ? game::VehicleType::kSR : p.type;
        o.opp_x = p.x;
        o.opp_t_e = p.t_e;
        if (o.sensed_is_mate && p.decision == net::kUndecided) complete = false;
    }
    o.own_rear_x = rear[g];
    o.opp_rear_x = rear[og];
    const uint8_t min_id[2] = {uint8_t(exp_.n_east ? 0 : 0xFF), uint8_t(exp_.n_west ? exp_.n_east : 0xFF)};
    o.priority = game::group_has_priority(front[g], front[og], count[g], count[og], min_id[g], min_id[og]);
    o.opp_group_present = count[og] > 0;
    return complete;
}

template <class Board>
inline void RobotBehavior<Board>::try_decide(uint32_t now, bool deadline) {
    if (phase_ != Phase::Deciding) return;
    game::Observation o = base_observation();
    uint8_t send = kSendDecision;
    if (acting_ && !recover_um_) {
        game::Params p = params_;
        if (radio_level()) {
            if (!deadline && peer_missing()) return;   // (radio_observation would say incomplete)
            uint8_t sensed;
            uint32_t missing;
            const bool complete = radio_observation(o, sensed, missing);
            if (!complete && !deadline) return;
            // A mate ahead that missed a state decides at the same deadline and is on air some
            // ms later: its follower waits for that decision until kMateDeadlineMs.
            if (!complete && o.sensed_is_mate && peers_[sensed].decision == net::kUndecided &&
                int32_t(now - (window_start_ + ticks_ms(kMateDeadlineMs))) < 0) {
                arm(kDueWork, window_start_ + ticks_ms(kMateDeadlineMs));
                return;
            }
            if (!complete) degrade(o, p, sensed, missing);
            if (exp_.state_hops == 1) send |= kSendRepeat;   // sent twice (robot/messages.hpp)
        }
        action_ = game::decide(p, o, memory_, rng_);
    } else {
        action_ = game::kWait;   // queued behind the head, or resumed off its cell: it does not act
    }
    phase_ = Phase::Decided;
    disarm(kDueWork);
    if (broadcasts()) queue_send(send);
}

// At the deadline without everything its level needs, the robot decides at the level what it
// heard supports, and says so (one line per slot):
//   nothing sensed (d = 0)       its level: the decision (+1) uses nothing from the radio
//   a mate sensed, undecided     its level, and it waits (it would copy the mate's decision)
//   an opponent sensed, heard    STATE -> TYPES (its type is known; the others' states, which
//                                STATE's priority and rear positions need, are not); TYPES as is
//   the sensed robot not heard   NOCOMM: the sensed object is an opponent in its own state
template <class Board>
inline void RobotBehavior<Board>::degrade(game::Observation& o, game::Params& p, uint8_t sensed, uint32_t missing) {
    if (d_ == 0) return;
    const hal::FlashStr level = p.policy == game::Policy::kState ? HAL_FLASH_STR("STATE") : HAL_FLASH_STR("TYPES");
    if (sensed == 0xFF) {
        p.policy = game::Policy::kNoComm;
        o.sensed_is_mate = false;
        log_degraded(HAL_FLASH_STR("NOCOMM"), HAL_FLASH_STR("state"), missing);
    } else if (o.sensed_is_mate) {
        if (peers_[sensed].decision == net::kUndecided)
            log_degraded(level, HAL_FLASH_STR("decision"), uint32_t(1) << sensed);
    } else if (p.policy == game::Policy::kState) {
        p.policy = game::Policy::kTypes;
        log_degraded(HAL_FLASH_STR("TYPES"), HAL_FLASH_STR("state"), missing);
    }
}

template <class Board>
inline void RobotBehavior<Board>::log_degraded(hal::FlashStr level, hal::FlashStr what, uint32_t missing) {
    log_ << HAL_FLASH_STR("slot ") << slot_ << HAL_FLASH_STR(": decided at ") << level << HAL_FLASH_STR(" (no ")
         << what << HAL_FLASH_STR(" from");
    char sep = ' ';
    for (uint8_t i = 0; i < n_; ++i)
        if (missing & (uint32_t(1) << i)) {
            log_ << sep << i;
            sep = ',';
        }
    log_ << ')';
    log_.end();
}

}  // namespace app
