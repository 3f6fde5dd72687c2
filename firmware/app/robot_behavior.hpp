#pragma once
// The robot application (docs/design/robot-application.md): the narrow-alley game played
// on the robot's own sensors, motors and radio, one slot at a time.
//
//   window opens   5 IR samples 2 ms apart -> median -> sensed distance d; own type;
//                  TYPES/STATE: broadcast own state (decision undecided); RANDOM, RANDOM-C
//                  and NOCOMM with one hop sense kQuietSenseMs in, after the ways back
//   as soon as it  decide (game::decide) from what the robot knows at its information
//   can            level; TYPES/STATE wait for every robot's state and, when a mate is
//                  sensed, for that mate's decision (it decides first, front to back),
//                  at most until kDecideDeadlineMs (a follower whose mate has not decided
//                  then: until kMateDeadlineMs); then broadcast the decision
//                  (twice: a lost frame must not leave a mate behind)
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
// as the contract counts them; an IR-detected collision is at the front. What the robot in the
// cell ahead decided (heard by radio) settles a hit at the front: a robot not going forward is
// in a collision there only when the mate ahead backs into it (an opponent that came forward
// into its cell is blocked at no cost), and one going forward into a cell whose occupant moved
// away is blocked at no cost when that occupant comes back (docs/game-model.md, chains).
//
// Queues (the contract's x = -(q+1) outside the entrance, only the head acts): with more
// than one robot in a group, every robot broadcasts its state and decision at every level
// (bookkeeping only: NOCOMM and RANDOM decisions still use nothing from it). At the
// movement phase a queued robot knows its group's head (x = -1) and the mate in the
// entrance cell (x = 0): when the head goes +1, the robots behind it drive +1 with it, a
// chain that stops (IR) and returns at no cost if the head's move fails; when the mate in
// the entrance cell goes -1 (back into the queue) and the head does not go +1, the head
// and the robots behind it back up one place with it.
//
// The class is declared here; its member functions are defined, by concern, in app/robot/:
//   boot.hpp       power-up: drivers, the experiment block, the game parameters
//   slot_sync.hpp  the window and movement-phase hooks, the due timers and the work they pace
//   sensing.hpp    the IR samples (d, own type) and the gap ahead
//   game_step.hpp  observations, deciding, the queue shift
//   motion.hpp     moves, polls, the way back, standing, the slot's accounting
//   bumpers.hpp    which bumps are collisions, and what each one does
//   messages.hpp   the peers table (state in) and this robot's state and decision out
//   resume.hpp     the position journal (core/journal.hpp): records out, resume after a reset
#include <stdint.h>

#include "app/radio_link.hpp"
#include "app/stack_paint.hpp"
#include "core/experiment_config.hpp"
#include "core/journal.hpp"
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
    static constexpr uint16_t kMateDeadlineMs = 900;     // a follower's, when its mate ahead has not decided by 700
    static constexpr uint16_t kPollMs = 10;              // IR and dead reckoning while moving
    // Pause before the way back. The body need not be at rest: odometry is signed, and a
    // follower stopped late must still get back within the 3 s phase.
    static constexpr uint16_t kPauseMs = 50;
    // Stopped by the ranger for an object coming at it, a robot waits while it still comes
    // (a mate backing has no rear ranger: it stops only at the bump, the contract's swap or
    // two movers into one cell), up to kWatchMs; "still comes": closer by kStillMm per kPauseMs.
    static constexpr uint16_t kWatchMs = 500;
    static constexpr uint8_t kStillMm = 1;   // a mate still ramping up backs slowly
    // Accounted this far into the 3 s phase: a chain's contacts pass one link at a time and
    // its last one lands up to ~2.81 s in (docs/compare.md, class 2); the accounting's journal
    // record (20 bytes, kJournalByteMs apart) is out 11 ms into the window, before the slot
    // message's flood (50 ms in): EEPROM work there shifts the frames' timing under simavr.
    static constexpr uint16_t kStandMs = 2840;
    // A way back still going at the accounting goes on in the window up to this far into it,
    // then the robot senses from where it stands (its state out before the decision deadline;
    // kQuietLateBackMs at the levels that sense late).
    static constexpr uint16_t kLateBackMs = 600;
    // Where no robot's decision waits on a peer's state (RANDOM, RANDOM-C, NOCOMM: a queue's
    // followers take their head's decision) and the states go one hop (no flood to wait for),
    // every robot senses this far into the window, once the late ways back are over (cut
    // kQuietLateBackMs in), as the model senses with every move done; the robots' turns on air
    // start kQuietFirstSendMs in (16 turns end by 960 ms).
    static constexpr uint16_t kQuietSenseMs = 780;
    static constexpr uint16_t kQuietLateBackMs = 760;
    static constexpr uint16_t kQuietFirstSendMs = 800;
    static constexpr uint8_t kClosingMarginMm = 2;   // the rounding of closed and own travel
    // Beyond a swap (~30 mm to the stop) and two movers into one cell (~240 mm each).
    static constexpr uint16_t kFreeAheadMm = 320;
    // Each robot's turn on air: room for its state and its decision back to back (two ~1.5 ms
    // frames with CSMA); 5 ms let a queued robot's decision collide with the next robot's state.
    static constexpr uint16_t kSendSpacingMs = 10;
    // The decision's second copy, and an undecided robot's state's (robot/messages.hpp): in the robot's turn of a round from
    // kRepeatRoundMs into the window (kSendSpacingMs apart, before the decision deadline), or,
    // decided after its turn, kRepeatMs + 2 ms per game index after the first copy.
    static constexpr uint16_t kRepeatRoundMs = 400;
    static constexpr uint16_t kRepeatMs = 5;
    static constexpr uint16_t kFirstSendMs = 100;           // a waiting robot's accounting, into the 3 s phase
    // A way back hit at its leading end stops, waits while the contact holds and goes on, up to
    // this many bumps (a chain's middle robot is hit by both neighbours); then it stays there.
    static constexpr uint8_t kMaxReturnBumps = 4;
    static constexpr uint8_t kMaxRobots = 32;
    // The journal's byte pace: one byte per 9 ms, over the ATmega128's 8.5 ms write time, so
    // a byte never waits on EEWE and the cadence is the same natively and under simavr. While
    // the robot polls every 10 ms (a move), each byte rides a poll instead: one wake-up for both
    // (next_journal_byte).
    static constexpr uint16_t kJournalByteMs = 9;
    static constexpr uint8_t kRecoverMinMm = 5;   // closer to the cell's centre: no drive back
    static constexpr uint32_t kSlotTicks = 4 * kSecond;   // NodeApp's window and movement phase

    explicit RobotBehavior(RadioLink<Board>& radio)
        : radio_link_(radio), ranger_(Board::kAdcIrFront), move_(motors_, profile()), odo_(motor_model()) {}

    static drivers::MoveProfile profile() {
        return drivers::MoveProfile{Board::kCruiseDuty, Board::kRampSteps, ticks_ms(Board::kRampStepMs),
                                    ticks_ms(Board::kCellTravelMs)};
    }
    static drivers::MotorModel motor_model() {
        return drivers::MotorModel{Board::kNoLoadSpeedMmS, Board::kLoadSpeedMmS, Board::kMotorTauMs, kSecond};
    }

    // `configured`: the node block is valid and says robot. Unconfigured robots never move.
    void boot(const core::NodeConfig& cfg, bool configured);

    // --- hooks NodeApp calls ------------------------------------------------------------
    void on_comm_start(uint16_t beacon_slot, uint32_t window_start, uint32_t now);
    void on_comm_end();
    void on_move_start(uint32_t now);
    // `ends`: hal::kEventBumper (front) and/or hal::kEventBumperRear.
    void on_bumper(uint32_t now, uint8_t ends);
    void on_state(const net::StateMsg& m);
    // Anything new from the radio: a decision may now be possible.
    void after_radio(uint32_t now);
    void on_timer(uint32_t now);
    bool next_wake(uint32_t& t) const;
    // True once after the robot used its radio link (the link's timer may have moved): NodeApp
    // rearms the radio timer after a robot timer only then (most are polls of a move).
    bool take_radio_used() {
        const bool used = radio_used_;
        radio_used_ = false;
        return used;
    }

    bool configured() const { return configured_; }
    bool escaped() const { return escaped_; }
    int16_t x() const { return x_; }
    int32_t t_e() const { return t_e_; }

private:
    enum class Phase : uint8_t { Idle, Sampling, Deciding, Decided, Moving, Settling, Returning, Standing, Done };
    enum class Result : uint8_t { Ok, Collision, Blocked };
    enum : uint8_t { kDueWork = 0, kDuePoll, kDueMove, kDueSend, kDueJournal, kDueLateBack, kDueCount };
    enum : uint8_t { kSendState = 1, kSendDecision = 2, kSendRepeat = 4, kSendStateAgain = 8 };
    // ahead(): kMateBacksIn is the front bumper's bit, the front hit it makes a collision (robot/bumpers.hpp).
    enum : uint8_t { kMateBacksIn = hal::kEventBumper, kAheadLeaves = 1, kAheadWaits = 2, kAheadEmpty = 4,
                   kOpponentComes = 32, kSwaps = kMateBacksIn | kOpponentComes };
    enum : uint8_t { kLateBack = 1, kFrontTouched = 2 };   // back_'s bits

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

    // At power-up (robot/boot.hpp).
    static game::Policy policy_of(core::InfoLevel l);

    // Slot sync: the due timers and the work they pace (robot/slot_sync.hpp).
    void arm(uint8_t which, uint32_t at);
    void disarm(uint8_t which);
    bool take_due(uint8_t which, uint32_t now, uint32_t& at);
    void work(uint32_t at, uint32_t now);
    uint32_t next_journal_byte(uint32_t now) const;

    // Sensing (robot/sensing.hpp).
    void finish_sensing(uint32_t now);
    int32_t gap_now_mm() const;

    // The game step: observations, deciding, the queue shift (robot/game_step.hpp).
    bool radio_level() const;
    bool senses_late() const;
    bool queues() const;
    bool broadcasts() const;
    bool member(uint8_t i, int16_t& x, int8_t& decision) const;
    int8_t queue_shift() const;
    game::Group group_of(uint8_t i) const;
    int16_t cell_of(game::Group g, int16_t x) const;
    game::Observation base_observation() const;
    bool peer_missing() const;
    bool radio_observation(game::Observation& o, uint8_t& sensed, uint32_t& missing) const;
    void try_decide(uint32_t now, bool deadline);

    // Motion: the move, its polls, the way back, standing, the slot's accounting
    // (robot/motion.hpp); which end a bump is at (robot/bumpers.hpp).
    void end_return(uint32_t now);
    void account_way_back(uint32_t now);
    void start_drive(uint32_t now);
    void wait_contact_open(uint32_t now);
    void back_in_window(uint32_t now);
    void start_sensing(uint32_t now);
    uint32_t stand_end() const;
    void stand(uint32_t now);
    uint8_t travel_end() const;
    uint8_t leading_end() const;
    bool leading_pressed() const;
    uint8_t ahead() const;
    void move_failed_heard(uint8_t id);
    void track(uint32_t now);
    void cut_drive();
    uint32_t move_ticks() const;
    void move_step(uint32_t at, uint32_t now);
    void poll(uint32_t now);
    void stop_and_return(uint32_t now, Result r, bool bumped = false);
    void finish(uint32_t now);

    // The journal and the resume (robot/resume.hpp).
    void open_journal(const uint8_t (&raw)[core::kExperimentSize]);
    void resume(int32_t game_slot, uint32_t window_start);
    void journal(uint8_t flags, int16_t progress_mm, uint16_t slot);
    void journal_progress();
    void start_recovery(uint32_t now);
    bool recovery_blocked(uint32_t now);
    int32_t displacement_um() const;

    // Degraded decisions (robot/game_step.hpp).
    void degrade(game::Observation& o, game::Params& p, uint8_t sensed, uint32_t missing);
    void log_degraded(hal::FlashStr level, hal::FlashStr what, uint32_t missing);

    // Messages: the peers table (on_state) and this robot's state out (robot/messages.hpp).
    void queue_send(uint8_t what);
    void try_send(uint32_t now);
    net::StateMsg state_msg(int8_t decision) const;

    // Every use of the radio link goes through radio(), which notes it (take_radio_used).
    RadioLink<Board>& radio() {
        radio_used_ = true;
        return radio_link_;
    }
    const RadioLink<Board>& radio() const { return radio_link_; }

    RadioLink<Board>& radio_link_;
    bool radio_used_ = false;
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
    // kLateBack: accounted, its way back still going (robot/slot_sync.hpp); kFrontTouched: a
    // body touched its front since it last moved (robot/sensing.hpp).
    uint8_t back_ = 0;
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
    // The journal (robot/resume.hpp): the newest record of this experiment read at boot.
    core::JournalWriter<typename Board::Eeprom> journal_;
    core::JournalRecord saved_ = {};
    uint16_t exp_tag_ = 0;
    uint32_t boot_at_ = 0;       // Clock::now() at boot: when a reset cut a move (robot/resume.hpp)
    bool have_saved_ = false, resume_checked_ = false, recovering_ = false;
    int8_t rec_finish_ = 0;      // the recovery finishes a cut move in this direction (0: back to its start)
    int32_t recover_um_ = 0;     // to drive back at the next movement phase (resumed off its cell's centre)
    int32_t rec_offset_um_ = 0;  // the slot's start displacement from its cell's centre, added to the dead reckoning
    int32_t centre_um_ = 0;      // where it stands from its cell's centre (own frame), as its odometry knows it
};

}  // namespace app

#include "app/robot/boot.hpp"
#include "app/robot/slot_sync.hpp"
#include "app/robot/bumpers.hpp"
#include "app/robot/messages.hpp"
#include "app/robot/game_step.hpp"
#include "app/robot/motion.hpp"
#include "app/robot/sensing.hpp"
#include "app/robot/resume.hpp"
