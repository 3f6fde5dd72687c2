#pragma once
// app::RobotBehavior (app/robot_behavior.hpp) sensing: the window's IR samples give the cells
// sensed ahead (d) and the robot's own type; the gap ahead is read during a move.
#include "app/robot_behavior.hpp"

namespace app {

template <class Board>
inline void RobotBehavior<Board>::finish_sensing(uint32_t now) {
    const drivers::Range range = ranger_.range();
    uint8_t d = drivers::cells_ahead(range, Board::kCellMm, Board::kBodyLengthMm);
    if (d > params_.D) d = 0;
    // A body its front touched since it last moved, and nothing in reach: the body still
    // touches it, under the ranger's 10 cm floor, where the GP2Y0A21 reads as nothing (a body
    // that backed off from the touch to its own centre stands within reach). It is the cell ahead.
    if (range.status != drivers::RangeStatus::TooFar) back_ &= uint8_t(~kFrontTouched);
    else if (back_ & kFrontTouched) d = 1;
    d_ = d;
    acting_ = x_ >= -1 && x_ < params_.L;
    // The type as the vehicle computes it from its own view (TYPES' view; STATE does not use types).
    game::Params tp = params_;
    if (tp.policy == game::Policy::kState) tp.policy = game::Policy::kTypes;
    type_ = game::own_type(tp, base_observation());
    action_ = game::kWait;
    phase_ = Phase::Deciding;
    if (broadcasts()) queue_send(kSendState);
    arm(kDueWork, window_start_ + ticks_ms(kDecideDeadlineMs));
    try_decide(now, false);
}

template <class Board>
inline int32_t RobotBehavior<Board>::gap_now_mm() const {
    const drivers::Range r = drivers::range_from_millivolts(Board::Adc::read_mv(Board::kAdcIrFront));
    if (r.status == drivers::RangeStatus::Ok) return r.mm;
    if (r.status == drivers::RangeStatus::TooNear) return drivers::gp2y0a21::kMinMm;
    return drivers::gp2y0a21::kMaxMm;   // nothing within reach: it can only have come closer
}

}  // namespace app
