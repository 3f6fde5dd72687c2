#pragma once
// The physical narrow alley that host-sim's robots drive in: L cells of 450 mm
// in a line (west end at 0 mm), robot bodies of a given length, a waiting bay
// outside each entrance for the queues, a DC-motor model per robot side, the
// front IR ranger's output voltage and the bumper contacts. Pure model: it knows
// nothing of simavr; world_binding connects it to the simulated robots (any sim::Node).
//
// Conventions follow the game contract (docs/game-model.md): group E
// enters at cell 0 heading east, W at cell L-1 heading west; the queue head
// waits in the virtual cell just outside its entrance, out of every ranger's
// view, and the rest of the queue further out; escaped robots leave the track.
#include <cstdint>
#include <random>
#include <vector>

namespace world {

struct MotorParams {
    double no_load_rpm = 102.0;     // paper, Table I
    double stall_torque_kgcm = 2.0; // paper, Table I
    double wheel_diameter_mm = 65.0;
    double time_constant_s = 0.08;  // first-order electrical+mechanical response
    double load_torque_kgcm = 0.04; // rolling resistance per motor (1.5 kg robot, 4 wheels)
};

struct WorldParams {
    int cells = 20;
    double cell_mm = 450.0;
    double body_mm = 300.0;
    double ir_noise_mv = 0.0;       // standard deviation of the ranger's output noise
    uint64_t seed = 1;
    MotorParams motor;
};

enum class Heading : int8_t { East = 1, West = -1 };
enum class Place : uint8_t { Queued, InAlley, Escaped };

// What the firmware drives: per side, duty 0-255 and a direction (+1, 0, -1).
struct Drive {
    uint8_t duty_left = 0, duty_right = 0;
    int8_t dir_left = 0, dir_right = 0;
};

// What is wrong with a robot's body now (a fault: scenario [[fault]] ir, wheel, bumper).
struct BodyFaults {
    enum class Ir : uint8_t { Ok, Stuck, Noisy } ir = Ir::Ok;
    double ir_mv = 0;            // stuck: the ranger reads this
    double ir_noise_mv = 0;      // noisy: Gaussian noise of this standard deviation on its reading
    bool stall[2] = {false, false};   // per side (left, right): the motor does not turn although driven
    double slip[2] = {0, 0};     // per side: the body moves this fraction less than the wheel turns
    int8_t bumper[2] = {-1, -1}; // front, rear: -1 as the bodies have it, 0 open, 1 pressed
    bool any() const {
        return ir != Ir::Ok || stall[0] || stall[1] || slip[0] != 0 || slip[1] != 0 || bumper[0] >= 0 || bumper[1] >= 0;
    }
};

struct Robot {
    int id = 0;
    Heading heading = Heading::East;
    Place place = Place::Queued;
    double x_mm = 0.0;          // body centre, on the alley axis (may be outside 0..L*cell while queued)
    double speed_left = 0.0;    // mm/s along the heading, per side
    double speed_right = 0.0;
    bool bumper = false;        // any body contact this step
    bool bumper_front = false;  // ... at the front end (along the heading), this step
    bool bumper_rear = false;   // ... at the rear end
    unsigned contacts = 0;      // bumper closures so far
    Drive drive;
};   // (48 bytes: a world steps its robots' bodies every quantum; their faults lie apart, faults_)

class AlleyWorld {
public:
    explicit AlleyWorld(const WorldParams& p);

    // Adds a robot to the back of its group's queue. Returns its index.
    int add_robot(int id, Heading heading);

    // Advances the physics by dt seconds with each robot's current drive.
    void step(double dt) {
        settle();
        step_now(dt);
    }
    // A step of dt owed instead (true), when no reader could tell it from one taken now: it
    // can bring no two bodies into contact nor any across an entrance or exit line (the slack
    // of the last look), nothing was changed from outside since, and the last step closed no
    // bumper. Every reader and writer below takes the owed steps first, in order, so the world
    // is the one stepped at once; a binding steps a moving alley in runs of quanta this way,
    // in cache, instead of one quantum of every alley after another. False: step now.
    bool step_later(double dt);
    bool owes_steps() const { return owed_ > 0; }
    // The drive last set (no step needed to read it).
    const Drive& drive(int i) const { return robots_[size_t(i)].drive; }
    // Every body at rest and nothing changed since: a step would change nothing.
    // Whether the last step closed any bumper.
    bool contact() const {
        settle();
        return contact_;
    }
    bool resting() const {
        settle();
        if (rest_.empty()) return false;
        if (touched_ != rest_touched_) {
            if (!unchanged_since_rest()) return false;
            rest_touched_ = touched_;
        }
        return true;
    }

    // The ranger's output (mV) for robot i: the nearest body ahead in the alley.
    uint16_t ir_millivolts(int i);
    // Gap (mm) from robot i's front to the nearest body ahead, or a negative value if none.
    double gap_ahead_mm(int i) const;

    // On the track: in the alley, or the head of a queue that is driving out of its bay
    // towards the entrance (the contract's queue head entering: it can meet the robot
    // leaving through that entrance). Only robots on the track are seen and touched there.
    bool on_track(int i) const;

    // Cell index (0..L-1) of the cell holding the robot's centre, -1 / L for the
    // waiting bays, as the game contract numbers them.
    int cell_of(int i) const;
    // Passed distance x as the contract has it (E: cell, W: L-1-cell; -(q+1) in the queue).
    int passed_distance(int i) const;

    // (Counted: a world at rest looks whether anything changed only after one of these.)
    Robot& robot(int i) {
        settle();
        ++touched_;
        return robots_[size_t(i)];
    }
    const Robot& robot(int i) const {
        settle();
        return robots_[size_t(i)];
    }
    int size() const { return int(robots_.size()); }
    const WorldParams& params() const { return p_; }

    // Robot i's body faults from now on (the world steps again, the sensors are fed again).
    void set_faults(int i, const BodyFaults& f) {
        settle();
        faults_[size_t(i)] = f;
        ++faults_version_;
        rest_.clear();
        sides_.clear();
        contact_slack_mm_ = queue_slack_mm_ = -1;
        noisy_ir_ = 0;
        for (const auto& g : faults_) noisy_ir_ += g.ir == BodyFaults::Ir::Noisy ? 1 : 0;
    }
    // Changes with every set_faults (a binding feeds the sensors again).
    uint64_t faults_version() const { return faults_version_; }
    // Some ranger has a noisy fault now (its readings change at every sample).
    bool noisy_ir() const { return noisy_ir_ > 0; }
    // The bumper contact robot i's switch shows (its faults applied): bit 0 front, bit 1 rear.
    int bumper_switches(int i) const;

    // Contacts and place changes are looked for at every step (a reference for tests: the
    // results are the same as with the looks skipped while none can happen).
    void look_every_step(bool on) {
        settle();
        look_every_step_ = on;
    }

    // The speed a side reaches at a steady duty (mm/s): the calibration target of the firmware's move.
    double steady_speed_mm_s(uint8_t duty) const;

private:
    void step_now(double dt);
    // The owed steps, taken (a world that is not const behind the const readers: this is
    // their lazy part, as a cache's).
    void settle() const {
        if (owed_ > 0) take_owed_steps();
    }
    void take_owed_steps() const;
    long cruise(long n, double dt);
    long steps_before_look(long n, double moved_mm) const;
    bool slack_holds() const;
    mutable long owed_ = 0;    // steps of owed_dt_ not taken yet
    double owed_dt_ = 0;
    long owed_budget_ = 0;     // how many more may be owed (step_later)
    long quiet_steps(double dt) const;
    double entrance_mm(Heading h) const;     // centre of the first cell for the heading
    double bay_mm(Heading h, int q) const;   // centre of the q-th waiting position
    void update_queues();
    void resolve_contacts();

    WorldParams p_;
    std::vector<Robot> robots_;
    std::vector<BodyFaults> faults_;   // per robot (set_faults)
    uint64_t faults_version_ = 0;
    int noisy_ir_ = 0;
    double response_dt_ = -1.0, response_ = 0.0;   // the motors' first-order step for the last dt
    // Every body at rest (no drive, no speed, no contact, no change of place) after the last
    // step: a step from this same state again changes nothing, and is skipped (most of the time
    // most alleys stand still: the comm window, between moves).
    struct Rest {
        Drive drive;
        double x_mm;
        Place place;
    };
    std::vector<Rest> rest_;   // empty: the last step did not end at rest
    uint64_t touched_ = 0;     // robot(i) calls for writing
    bool contact_ = false;
    mutable uint64_t rest_touched_ = 0;   // touched_ when rest_ was last seen unchanged
    bool unchanged_since_rest() const;
    std::vector<int> by_x_;       // robot indices by position at the last look (resolve_contacts)
    // Looks for contacts and place changes only when one can happen: after a look, how far (mm)
    // the bodies may still close in on each other before two could touch, and how far any may
    // still go before it could cross an entrance or exit line, at no more than speed_bound_
    // mm/s each, which holds until something is changed from outside (slack_touched_).
    double contact_slack_mm_ = -1, queue_slack_mm_ = -1;
    double speed_bound_ = 0;
    uint64_t slack_touched_ = 0;
    bool look_every_step_ = false;
    struct Sides {   // per robot: each side's target speed (mm/s) and grip, for its drive and faults
        double target_left, target_right, grip_left, grip_right;
        bool full_grip;   // both grips 1 (no slip)
    };
    std::vector<Sides> sides_;   // empty: to be worked out again (a drive or a fault changed)
    double speed_bound() const;
    void work_out_sides();
    double start_[2], end_[2];    // per heading (West, East): the entrance and exit lines along it (update_queues)
    // (The large and seldom read members last: the fields above are read at every tick.)
    double speed_of_duty_[256];   // steady_speed_mm_s per duty, for the parameters
    std::mt19937_64 rng_;
    std::normal_distribution<double> noise_{0.0, 1.0};
    std::mt19937_64 fault_rng_;   // the noisy rangers' draws (apart from the ordinary noise's)
    std::normal_distribution<double> fault_noise_{0.0, 1.0};
};

}  // namespace world
