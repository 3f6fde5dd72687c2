#pragma once
// The robot application (docs/design/robot-application.md): the narrow-alley game played
// on the robot's own sensors, motors and radio, one slot at a time.
//
//   window opens   5 IR samples 2 ms apart -> median -> sensed distance d; own type;
//                  TYPES/STATE: broadcast own state (decision undecided)
//   as soon as it  decide (game::decide) from what the robot knows at its information
//   can            level; TYPES/STATE wait for every robot's state and, when a mate is
//                  sensed, for that mate's decision (it decides first, front to back),
//                  at most until kDecideDeadlineMs; then broadcast the decision
//   movement phase execute with drivers::CellMove; IR every 10 ms while going forward
//   move ends      account: ok -> x += a; collision -> back to the start cell, t_e += k;
//                  blocked -> back to the start cell at no cost; t_e += 1 every slot
//   x reaches L    escaped: stop, report the elapsed time (UART now, radio in the next
//                  window), then the radio is powered down for good
//
// Physical outcomes (contract: "colliding vehicles do not move"): a forward move stops
// when the ranger reads closer than kSafetyStopMm. The gap closed so far is compared with
// the robot's own dead-reckoned travel: an object coming towards it closes the gap faster
// (a collision: a swap, or two movers into one cell); one standing still does not (a
// blocked move, no cost). A bumper (front INT0, rear INT1) at any time in the movement phase is a collision:
// during a move; while standing (it comes from behind: a forward mover is stopped by its
// ranger first); and while stopped or returning after a ranger stop (a robot backing into
// this one, which has no rear ranger: the contract's swap). Own travel is dead-reckoned from
// the drive (drivers/dead_reckoning.hpp, signed), and the way back drives until the
// displacement, coast included, is zero: the robot ends in its cell also when a bump cut its
// travel, its coast or its way back short (hit on the way back, it stops, then goes on).
// Collisions are counted per end of the body: hit at both ends in one slot (backing into a
// mate that comes forward while the mate in front backs into it), it was in two collisions,
// as the contract counts them; an IR-detected collision is at the front.
//
// Queues (the contract's x = -(q+1) outside the entrance, only the head acts): with more
// than one robot in a group, every robot broadcasts its state and decision at every level
// (bookkeeping only: NOCOMM and RANDOM decisions still use nothing from it). At the
// movement phase a queued robot knows its group's head (x = -1) and the mate in the
// entrance cell (x = 0): when the head goes +1, the robots behind it drive +1 with it, a
// chain that stops (IR) and returns at no cost if the head's move fails; when the mate in
// the entrance cell goes -1 (back into the queue) and the head does not go +1, the head
// and the robots behind it back up one place with it.
#include <stdint.h>

#include "app/radio_link.hpp"
#include "app/stack_paint.hpp"
#include "core/experiment_config.hpp"
#include "core/log.hpp"
#include "core/node_config.hpp"
#include "drivers/dead_reckoning.hpp"
#include "drivers/ir_ranger.hpp"
#include "drivers/motors.hpp"
#include "game/decision.hpp"
#include "hal/flash_string.hpp"
#include "net/messages.hpp"

namespace app {

template <class Board>
class RobotBehavior {
public:
    using Clock = typename Board::Clock;
    static constexpr uint32_t kSecond = Clock::kTicksPerSecond;
    static constexpr uint32_t ticks_ms(uint32_t ms) { return ms * (kSecond / 100u) / 10u; }
    static constexpr uint8_t kSamples = 5;
    static constexpr uint16_t kSampleGapMs = 2;
    static constexpr uint16_t kDecideDeadlineMs = 700;   // into the 1 s window: leaves time for the decision message
    static constexpr uint16_t kPollMs = 10;              // IR and dead reckoning while moving
    // Pause before the way back. The body need not be at rest: odometry is signed, and a
    // follower stopped late must still get back within the 3 s phase.
    static constexpr uint16_t kPauseMs = 50;
    // Stopped by the ranger for an object coming at it, a robot waits while it still comes
    // (a mate backing has no rear ranger: it stops only at the bump, the contract's swap or
    // two movers into one cell), up to kWatchMs; "still comes": closer by kStillMm per kPauseMs.
    static constexpr uint16_t kWatchMs = 500;
    static constexpr uint8_t kStillMm = 1;   // a mate still ramping up backs slowly
    static constexpr uint16_t kStandMs = 2500;
    static constexpr uint8_t kClosingMarginMm = 2;   // the rounding of closed and own travel
    // Beyond a swap (~30 mm to the stop) and two movers into one cell (~240 mm each).
    static constexpr uint16_t kFreeAheadMm = 320;
    // Each robot's turn on air: room for its state and its decision back to back (two ~1.5 ms
    // frames with CSMA); 5 ms let a queued robot's decision collide with the next robot's state.
    static constexpr uint16_t kSendSpacingMs = 10;
    static constexpr uint16_t kFirstSendMs = 100;           // a waiting robot's accounting, into the 3 s phase
    static constexpr uint8_t kMaxReturnBumps = 2;           // then it stays where it was stopped
    static constexpr uint8_t kMaxRobots = 32;

    explicit RobotBehavior(RadioLink<Board>& radio)
        : radio_(radio), ranger_(Board::kAdcIrFront), move_(motors_, profile()), odo_(motor_model()) {}

    static drivers::MoveProfile profile() {
        return drivers::MoveProfile{Board::kCruiseDuty, Board::kRampSteps, ticks_ms(Board::kRampStepMs),
                                    ticks_ms(Board::kCellTravelMs)};
    }
    static drivers::MotorModel motor_model() {
        return drivers::MotorModel{Board::kNoLoadSpeedMmS, Board::kLoadSpeedMmS, Board::kMotorTauMs, kSecond};
    }

    // `configured`: the node block is valid and says robot. Unconfigured robots never move.
    void boot(const core::NodeConfig& cfg, bool configured) {
        motors_.init();
        ranger_.init();
        Board::Bumper::make_input(true);
        Board::BumperIrq::enable_falling();
        Board::BumperRear::make_input(true);
        Board::BumperRearIrq::enable_falling();
        uint8_t raw[core::kExperimentSize];
        Board::Eeprom::read(core::kExperimentAddress, raw, core::kExperimentSize);
        const core::ExperimentStatus st = core::decode_experiment(raw, exp_);
        if (st != core::ExperimentStatus::Ok) {
            log_ << HAL_FLASH_STR("exp: ") << core::experiment_status_name(st) << HAL_FLASH_STR(" block at ")
                 << core::hex16(core::kExperimentAddress)
                 << HAL_FLASH_STR(", using the paper's defaults (L=20 k=10 D=2 tau=3L w=2L, 1v1)");
            log_.end();
        }
        group_ = cfg.group;
        const bool east_index = exp_.game_index < exp_.n_east;
        configured_ = configured && cfg.role == core::Role::Robot && east_index == (group_ == game::Group::kEast);
        if (configured && !configured_) {
            log_ << HAL_FLASH_STR("exp: game index ") << exp_.game_index << HAL_FLASH_STR(" is not in group ")
                 << game::group_letter(cfg.group) << HAL_FLASH_STR(": no motion");
            log_.end();
        }
        params_.L = exp_.L;
        params_.k = int16_t(exp_.k);
        params_.D = exp_.D;
        params_.tau2 = int16_t(exp_.tau2);
        params_.w2 = int16_t(exp_.w2);
        params_.policy = policy_of(cfg.level);
        n_ = uint8_t(exp_.n_east + exp_.n_west);
        self_ = exp_.game_index;
        x_ = int16_t(-(exp_.queue_order + 1));
        rng_.seed(exp_.run_seed, self_);
        memory_ = game::fresh_memory();
        for (uint8_t i = 0; i < kMaxRobots; ++i) peers_[i] = Peer{};
        log_ << HAL_FLASH_STR("robot game id=") << self_ << HAL_FLASH_STR(" L=") << exp_.L << HAL_FLASH_STR(" k=")
             << exp_.k << HAL_FLASH_STR(" D=") << exp_.D << HAL_FLASH_STR(" tau2=") << exp_.tau2
             << HAL_FLASH_STR(" w2=") << exp_.w2 << HAL_FLASH_STR(" east=") << exp_.n_east << HAL_FLASH_STR(" west=")
             << exp_.n_west << HAL_FLASH_STR(" order=") << exp_.queue_order << HAL_FLASH_STR(" start=")
             << exp_.start_slot << (configured_ ? HAL_FLASH_STR(" ready") : HAL_FLASH_STR(" unconfigured: no motion"));
        log_.end();
    }

    // --- hooks NodeApp calls ------------------------------------------------------------
    void on_comm_start(uint16_t beacon_slot, uint32_t window_start, uint32_t now) {
        if (!configured_ || beacon_slot < exp_.start_slot) return;
        slot_ = uint16_t(beacon_slot - exp_.start_slot + 1);
        window_start_ = window_start;
        if (escaped_) {
            if (!reported_) queue_send(kSendState);
            return;
        }
        if (phase_ == Phase::Moving || phase_ == Phase::Settling || phase_ == Phase::Returning ||
            phase_ == Phase::Standing) {
            // The last move overran its phase: stop and account for it now.
            log_ << HAL_FLASH_STR("slot ") << uint16_t(slot_ - 1) << HAL_FLASH_STR(": move overran the phase");
            log_.end();
            move_.abort(now);
            motors_.coast();
            due_mask_ = 0;
            const uint16_t s = slot_;
            slot_ = uint16_t(s - 1);
            finish(now);
            slot_ = s;
        }
        ranger_.reset();
        phase_ = Phase::Sampling;
        arm(kDueWork, now);
    }

    void on_comm_end() {
        if (escaped_ && reported_ && !radio_off_) {
            radio_.shutdown();
            radio_off_ = true;
            log_ << HAL_FLASH_STR("radio off for good");
            log_.end();
        }
        pending_send_ = 0;
        due_mask_ &= uint8_t(~(1u << kDueSend));
    }

    void on_move_start(uint32_t now) {
        if (!configured_ || escaped_ || slot_ == 0) return;

        if (phase_ == Phase::Sampling) finish_sensing(now);   // cannot happen with a 1 s window; safe anyway
        if (phase_ == Phase::Deciding) try_decide(now, true);
        if (phase_ != Phase::Decided) return;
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
        dir_ = move_dir_ > 0 ? drivers::Direction::Forward : drivers::Direction::Backward;
        gap0_mm_ = gap_now_mm();
        odo_.reset(now);
        return_bumps_ = 0;
        arm(kDueMove, move_.start(dir_, now));
        arm(kDuePoll, now + ticks_ms(kPollMs));
        phase_ = Phase::Moving;
    }

    // `ends`: hal::kEventBumper (front) and/or hal::kEventBumperRear.
    void on_bumper(uint32_t now, uint8_t ends) {
        if (!configured_ || escaped_) return;
        if (phase_ == Phase::Standing && moved_) {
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
        if (occupant_back_) cost &= uint8_t(~travel_end());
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

    void on_state(const net::StateMsg& m) {
        if (!configured_ || m.id >= n_ || m.id == self_) return;
        Peer& p = peers_[m.id];
        p.heard = true;
        p.x = m.x;
        p.t_e = m.t_e;
        p.type = m.type == net::VehicleType::UR ? game::VehicleType::kUR : game::VehicleType::kSR;
        p.decision = m.decision;
        p.slot = m.slot;
        if (m.x >= int16_t(exp_.L)) p.escaped = true;
    }

    // Anything new from the radio: a decision may now be possible.
    void after_radio(uint32_t now) {
        if (phase_ == Phase::Deciding) try_decide(now, false);
    }

    void on_timer(uint32_t now) {
        for (uint8_t i = 0; i < kDueCount; ++i) {
            if (!(due_mask_ & (1u << i)) || int32_t(now - due_[i]) < 0) continue;
            due_mask_ &= uint8_t(~(1u << i));
            const uint32_t at = due_[i];
            switch (i) {
                case kDueWork: work(at, now); break;
                case kDuePoll: poll(now); break;
                case kDueMove: move_step(at, now); break;
                case kDueSend: try_send(now); break;
            }
        }
    }

    bool next_wake(uint32_t& t) const {
        bool any = false;
        for (uint8_t i = 0; i < kDueCount; ++i)
            if ((due_mask_ & (1u << i)) && (!any || int32_t(due_[i] - t) < 0)) {
                t = due_[i];
                any = true;
            }
        return any;
    }

    bool configured() const { return configured_; }
    bool escaped() const { return escaped_; }
    int16_t x() const { return x_; }
    int32_t t_e() const { return t_e_; }

private:
    enum class Phase : uint8_t { Idle, Sampling, Deciding, Decided, Moving, Settling, Returning, Standing, Done };
    enum class Result : uint8_t { Ok, Collision, Blocked };
    enum : uint8_t { kDueWork = 0, kDuePoll, kDueMove, kDueSend, kDueCount };
    enum : uint8_t { kSendState = 1, kSendDecision = 2 };

    // All zero until heard (boot() clears them; on_state() sets every field). No default
    // member values: with them avr-g++ keeps a 350 B initial image of peers_ in .data.
    struct Peer {
        bool heard;
        bool escaped;
        int16_t x;
        uint16_t t_e;
        game::VehicleType type;
        int8_t decision;
        uint16_t slot;
    };

    static game::Policy policy_of(core::InfoLevel l) {
        switch (l) {
            case core::InfoLevel::Random: return game::Policy::kRandom;
            case core::InfoLevel::RandomCommit: return game::Policy::kRandomC;
            case core::InfoLevel::NoComm: return game::Policy::kNoComm;
            case core::InfoLevel::Types: return game::Policy::kTypes;
            case core::InfoLevel::State: return game::Policy::kState;
        }
        return game::Policy::kNoComm;
    }
    bool radio_level() const { return params_.policy == game::Policy::kTypes || params_.policy == game::Policy::kState; }
    bool queues() const { return exp_.n_east > 1 || exp_.n_west > 1; }
    bool broadcasts() const { return radio_level() || queues(); }
    // A mate's (or own) x and decision this slot; false if not heard.
    bool member(uint8_t i, int16_t& x, int8_t& decision) const {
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
    int8_t queue_shift() const {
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
    game::Group group_of(uint8_t i) const { return i < exp_.n_east ? game::Group::kEast : game::Group::kWest; }
    // Cell in the contract's numbering, virtual cells included (-1 / L for a queue head).
    int16_t cell_of(game::Group g, int16_t x) const {
        return g == game::Group::kEast ? x : int16_t(params_.L - 1 - x);
    }

    void arm(uint8_t which, uint32_t at) {
        due_[which] = at;
        due_mask_ |= uint8_t(1u << which);
    }
    void disarm(uint8_t which) { due_mask_ &= uint8_t(~(1u << which)); }

    // --- communication window -------------------------------------------------------------
    void work(uint32_t at, uint32_t now) {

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
        } else if (phase_ == Phase::Standing) {
            finish(now);
        } else if (phase_ == Phase::Returning) {
            end_return(now);   // the cut-off point computed at the last poll
        }
    }

    // Cuts the drive on the way back; the coast covers the rest.
    // Then it stands, accounted near the phase's end like a robot that waits: a blocked robot
    // can still be hit by the mate it stopped for backing into it (the contract's swap), and so
    // can one whose move is done (on_bumper).
    void end_return(uint32_t now) {
        cut_drive();
        disarm(kDueMove);
        disarm(kDuePoll);
        stand(now);
    }

    void stand(uint32_t now) {
        const uint32_t stand_end = window_start_ + kSecond + ticks_ms(kStandMs);
        if (int32_t(stand_end - now) > 0) {
            phase_ = Phase::Standing;
            arm(kDueWork, stand_end);
        } else {
            disarm(kDueWork);
            finish(now);
        }
    }

    // The end of the body the move goes towards (hal::kEventBumper: front), and the one the
    // way back leads with.
    uint8_t travel_end() const { return dir_ == drivers::Direction::Forward ? hal::kEventBumper : hal::kEventBumperRear; }
    uint8_t leading_end() const { return uint8_t(travel_end() ^ (hal::kEventBumper | hal::kEventBumperRear)); }
    // The bumper at the leading end is pressed (the switches close to ground).
    bool leading_pressed() const {
        return leading_end() == hal::kEventBumperRear ? !Board::BumperRear::read() : !Board::Bumper::read();
    }

    // Integrates own travel up to `now` with the drive applied so far.
    void track(uint32_t now) { odo_.advance(now, motors_.duty(), int8_t(motors_.direction())); }

    // Cuts the drive at once, then integrates own travel up to that instant with the drive it
    // had: on the AVR advance() takes a while, and running it first would leave the motors on
    // longer than the dead reckoning counts (a systematic drift, a fraction of a mm a move).
    void cut_drive() {
        const uint8_t duty = motors_.duty();
        const int8_t dir = int8_t(motors_.direction());
        const uint32_t t = Clock::now();
        move_.abort(t);
        odo_.advance(t, duty, dir);
    }

    void finish_sensing(uint32_t now) {
        uint8_t d = drivers::cells_ahead(ranger_.range(), Board::kCellMm, Board::kBodyLengthMm);
        if (d > params_.D) d = 0;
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

    game::Observation base_observation() const {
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

    // Fills the radio fields from the peers heard this slot, as game::World::observe does
    // from the true state. Returns false while something the decision needs is missing.
    bool radio_observation(game::Observation& o) const {
        bool complete = true;
        int16_t rear[2] = {params_.L, params_.L}, front[2] = {-1, -1};
        bool any_front[2] = {false, false};
        uint8_t count[2] = {0, 0};
        const uint8_t g = uint8_t(group_), og = uint8_t(1 - g);
        const int16_t dir = group_ == game::Group::kEast ? 1 : -1;
        const int16_t target = int16_t(cell_of(group_, x_) + dir * d_);
        uint8_t sensed = 0xFF;
        for (uint8_t i = 0; i < n_; ++i) {
            int16_t x;
            if (i == self_) {
                x = x_;
            } else {
                const Peer& p = peers_[i];
                if (p.escaped) continue;
                if (!p.heard || p.slot != slot_) {
                    complete = false;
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

    void try_decide(uint32_t now, bool deadline) {
        if (phase_ != Phase::Deciding) return;
        game::Observation o = base_observation();
        if (acting_) {
            if (radio_level()) {
                const bool complete = radio_observation(o);
                if (!complete && !deadline) return;
                if (!complete) {
                    log_ << HAL_FLASH_STR("slot ") << slot_ << HAL_FLASH_STR(": deciding without every state");
                    log_.end();
                }
            }
            action_ = game::decide(params_, o, memory_, rng_);
        } else {
            action_ = game::kWait;   // queued behind the head: it does not act
        }
        phase_ = Phase::Decided;
        disarm(kDueWork);
        if (broadcasts()) queue_send(kSendDecision);
        (void)now;
    }

    // Robots that become ready together (every state at the window's start, every decision
    // on the last state heard) go on air kSendSpacingMs apart in game order: two frames
    // started within a CCA time of each other would collide where both are heard.
    void queue_send(uint8_t what) {
        pending_send_ |= what;
        if (due_mask_ & (1u << kDueSend)) return;
        // Not before the slot message's flood has settled (sent 50 ms in, forwards within ~30 ms).
        // Ready later (a decision on a frame just heard): wait out that frame's sender, which may
        // send its own decision right behind it, and stagger the robots the same frame made ready.
        const uint32_t now = Clock::now(), first = window_start_ + ticks_ms(kFirstSendMs);
        arm(kDueSend, int32_t(now - first) > 0 ? now + ticks_ms(kSendSpacingMs + 2u * self_)
                                               : first + ticks_ms(uint32_t(kSendSpacingMs) * self_));
    }

    void try_send(uint32_t now) {
        while (pending_send_) {
            const bool state = pending_send_ & kSendState;
            net::StateMsg m;
            m.id = self_;
            m.group = uint8_t(group_);
            m.type = type_ == game::VehicleType::kUR ? net::VehicleType::UR : net::VehicleType::SR;
            m.x = int8_t(x_);
            m.t_e = uint16_t(t_e_);
            m.decision = state && !escaped_ ? net::kUndecided : int8_t(action_);
            m.slot = slot_;
            if (!radio_.send_state(m, now, exp_.state_hops)) {
                arm(kDueSend, now + ticks_ms(5));   // the previous message is still going out
                return;
            }
            pending_send_ &= uint8_t(state ? ~kSendState : ~kSendDecision);
            if (escaped_) reported_ = true;
        }
    }

    // --- movement phase -------------------------------------------------------------------
    int32_t gap_now_mm() const {
        const drivers::Range r = drivers::range_from_millivolts(Board::Adc::read_mv(Board::kAdcIrFront));
        if (r.status == drivers::RangeStatus::Ok) return r.mm;
        if (r.status == drivers::RangeStatus::TooNear) return drivers::gp2y0a21::kMinMm;
        return drivers::gp2y0a21::kMaxMm;   // nothing within reach: it can only have come closer
    }

    void move_step(uint32_t at, uint32_t now) {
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
            stand(now);
        } else if (phase_ == Phase::Returning) {
            end_return(now);
        }
    }

    void poll(uint32_t now) {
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
            // Still to go back, once the coast is counted; cut now, or between two polls.
            const int32_t s = int8_t(dir_);
            const int32_t left_um = s * (odo_.travelled_um() + odo_.coast_um());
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
            if (gap < int32_t(Board::kSafetyStopMm)) {
                const int32_t closed = gap0_mm_ - gap, own = odo_.travelled_um() / 1000;
                closed_mm_ = int16_t(closed);
                own_mm_ = int16_t(own);
                // Closing at about twice the own speed: the object comes towards us. A queued
                // robot following its head in stops only because the head did: no cost. Both
                // figures are whole mm: a stop a millimetre from the start (the robots stand a
                // little closer than nominal) is not taken for an oncoming object. Stopped after
                // most of a cell, the cell ahead was free: what comes now is its occupant coming
                // back (its own move failed), and the contract blocks this move at no cost.
                occupant_back_ = own >= int32_t(kFreeAheadMm);
                const bool coming = 2 * closed > 3 * own + 2 * int32_t(kClosingMarginMm) && !occupant_back_;
                stop_and_return(now, !queue_move_ && coming ? Result::Collision : Result::Blocked);
                return;
            }
        }
        arm(kDuePoll, now + ticks_ms(kPollMs));
    }

    // `bumped`: stopped dead by the contact, not coasting.
    void stop_and_return(uint32_t now, Result r, bool bumped = false) {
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
    }

    void finish(uint32_t now) {
        (void)now;
        if (result_ == Result::Ok && moved_) x_ = int16_t(x_ + move_dir_);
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
        if (x_ >= params_.L) {
            escaped_ = true;
            motors_.coast();
            log_ << HAL_FLASH_STR("escaped slot ") << slot_ << HAL_FLASH_STR(" te=") << t_e_
                 << HAL_FLASH_STR(" collisions=") << collisions_ << HAL_FLASH_STR(" sent=") << radio_.states_sent()
                 << HAL_FLASH_STR(" heard=") << radio_.states_heard() << HAL_FLASH_STR(" stack_unused=")
                 << stack_unused();
            log_.end();
        }
    }

    RadioLink<Board>& radio_;
    core::Log<typename Board::LogUart> log_;
    drivers::Motors<Board> motors_;
    drivers::IrRanger<Board> ranger_;
    drivers::CellMove<Board> move_;
    drivers::DeadReckoning odo_;
    core::ExperimentConfig exp_ = core::default_experiment();
    game::Params params_ = game::default_params(game::Policy::kNoComm);
    game::Memory memory_ = game::fresh_memory();
    game::Pcg32 rng_;
    Peer peers_[kMaxRobots];
    game::Group group_ = game::Group::kEast;
    bool configured_ = false, escaped_ = false, reported_ = false, radio_off_ = false;
    bool acting_ = false, moved_ = false, queue_move_ = false, occupant_back_ = false;
    int8_t move_dir_ = 0;
    uint8_t return_bumps_ = 0;
    uint8_t hit_ = 0;   // the body's ends hit this slot: hal::kEventBumper (front) | kEventBumperRear
    uint8_t n_ = 2, self_ = 0, d_ = 0, pending_send_ = 0, due_mask_ = 0;
    int16_t x_ = -1;
    int32_t t_e_ = 0;
    uint16_t slot_ = 0, collisions_ = 0;
    game::VehicleType type_ = game::VehicleType::kSR;
    game::Action action_ = game::kWait;
    Phase phase_ = Phase::Idle;
    Result result_ = Result::Ok;
    drivers::Direction dir_ = drivers::Direction::Stop;
    uint32_t due_[kDueCount] = {};
    uint32_t window_start_ = 0;
    int32_t gap0_mm_ = 0;
    int16_t watch_gap_mm_ = 0;
    int16_t closed_mm_ = -1, own_mm_ = 0;   // at an IR stop, for the log
};

}  // namespace app
