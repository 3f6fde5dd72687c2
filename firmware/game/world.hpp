#pragma once
// The world rules of the contract: queues, sensing, simultaneous move resolution,
// collisions, escape and elapsed times. Uses decide() for every acting vehicle, with the
// observation each robot would have at the run's information level. Fixed-size arrays
// only, so it compiles for the AVR as well (the robot image itself uses only decision.hpp).
#include "game/decision.hpp"

namespace game {

constexpr uint8_t kMaxVehicles = 32;   // = core::kMaxGameRobots (the robot image's limit)
constexpr uint16_t kDefaultSlotCap = 2000;

struct Vehicle {
    uint8_t id;
    Group group;
    int16_t x;             // passed distance: -(q+1) queued, 0..L-1 in the alley, L escaped
    int32_t t_e;           // elapsed time (escape time once escaped)
    uint16_t collisions;   // collisions it was in
    bool escaped;
    Memory memory;
    Pcg32 rng;
};

// Readings of the paper other than the contract's, for the Monte Carlo runner only (the robot
// has no such switches): alley-model --stall-rule, --commit-rule, --collision-cost-in and
// docs/reproduction.md. The defaults are the contract's.
struct Readings {
    bool stall_rule = true;            // R1 (off: W is never removed)
    bool commit_rule = true;           // R2 for NOCOMM, TYPES and STATE (RANDOM-C keeps it)
    bool collision_in_elapsed = true;  // a collision adds k to t_e; off: k only in the payoffs
};

// What happened to one vehicle in the last slot (for traces and tests).
struct SlotRecord {
    bool active;       // not escaped at the start of the slot
    bool acted;        // in the alley or queue head: it decided
    Action action;     // its decision (0 for queued vehicles that do not act)
    uint8_t sensed_d;  // what it sensed (0 = nothing)
    uint8_t collided;  // collisions it was in this slot
    bool moved;        // its move succeeded
};

class World {
public:
    // Vehicle ids: east 0..n_east-1 (id 0 heads the east queue), then west.
    // Returns false (and leaves the world empty) for invalid parameters or sizes.
    bool reset(const Params& p, uint8_t n_east, uint8_t n_west, uint64_t run_seed);

    // The readings the next slots follow (kept by reset(); default: the contract's).
    void set_readings(const Readings& r) { readings_ = r; }
    const Readings& readings() const { return readings_; }

    // One slot. Returns false when the run was already over (all escaped).
    bool step();

    // The decisions are decide()'s, or (set here; null: decide again) another function's that
    // makes the same decisions with the same draws, e.g. the Monte Carlo runner's faster build.
    using Decider = Action (*)(const Params&, const Observation&, Memory&, Pcg32&);
    void set_decider(Decider d) { decide_ = d ? d : &decide; }

    // Up to max_slots slots, the same outcome as calling step() that often (or until done),
    // but free-flow stretches (nobody senses anything, everybody moves +1: no decision
    // and no interaction possible) are advanced in one go. record() is then meaningless.
    // Returns the number of slots advanced.
    uint16_t step_many(uint16_t max_slots);

    bool done() const { return remaining_ == 0; }
    uint16_t slot() const { return slot_; }
    uint8_t size() const { return n_; }
    const Vehicle& vehicle(uint8_t i) const { return v_[i]; }
    Vehicle& vehicle_mut(uint8_t i) { return v_[i]; }
    const SlotRecord& record(uint8_t i) const { return rec_[i]; }
    uint32_t collision_events() const { return collision_events_; }
    const Params& params() const { return p_; }

    // Cell of a vehicle, virtual cells included: an east queue head is at -1, a west one at L.
    int16_t cell_of(const Vehicle& v) const { return v.group == Group::kEast ? v.x : int16_t(p_.L - 1 - v.x); }
    bool in_alley(const Vehicle& v) const { return !v.escaped && v.x >= 0 && v.x < p_.L; }
    bool acting(const Vehicle& v) const { return !v.escaped && v.x >= -1 && v.x < p_.L; }

    // Index of the nearest in-alley vehicle ahead of v within D (kNone if none), and its distance.
    static constexpr uint8_t kNone = 0xFF;
    uint8_t sense(uint8_t i, uint8_t& d) const;

    // Places a vehicle directly (tests build situations this way).
    void place(uint8_t i, int16_t x, int32_t t_e);

    // Resolves the given actions for one slot as the contract's world rules say (used by
    // step(); public so tests can check each rule with chosen actions).
    void resolve(const Action* actions);

    // A world of one east and one west vehicle takes a lean path of its own (world_pair.cpp:
    // no groups to loop over, no chains), with the same outcomes, records and draws as the
    // general rules. Off: the general rules for every world (tests compare the two).
    void set_pair_path(bool on) { pair_path_ = on; }

private:
    // What every robot can know at the start of a slot, computed once per slot.
    struct SlotView {
        uint8_t sensed[kMaxVehicles];
        uint8_t d[kMaxVehicles];
        int16_t rear[2], front[2];
        uint8_t count[2], min_id[2];
    };
    void look(SlotView& s) const;
    // One slot from the view of its start (step() once look() is done).
    void play(const SlotView& view);
    // Slots of free flow from now (0 if this slot is not free flow), at most max_slots.
    uint16_t free_flow_slots(const SlotView& s, uint16_t max_slots) const;
    Observation observe(uint8_t i, const SlotView& s, const Action* decided, const VehicleType* types) const;
    int16_t rear_x(Group g) const;
    int16_t front_x(Group g) const;
    uint8_t count(Group g) const;
    uint8_t min_id(Group g) const;

    Action decide_one(uint8_t i, const SlotView& s, const Action* decided, const VehicleType* types);
    Action decide_as_read(uint8_t i, const Observation& o);
    void resolve_general(const Action* actions);
    // Free flow for n slots: everybody moves +1 (free_flow_slots() said it is).
    void advance_free_flow(uint16_t n);

    // The pair's path (world_pair.cpp): look(), then free_flow_slots() up to max_free_slots
    // (returned, nothing done: advance_free_flow() does them), else play(), returning 0.
    bool is_pair() const { return pair_path_ && pair_; }
    uint16_t step_pair(uint16_t max_free_slots);
    void resolve_pair(const Action* actions);

    Params p_;
    Readings readings_;
    Vehicle v_[kMaxVehicles];
    SlotRecord rec_[kMaxVehicles];
    uint8_t n_ = 0;
    uint8_t remaining_ = 0;
    uint16_t slot_ = 0;
    uint32_t collision_events_ = 0;
    Decider decide_ = &decide;
    bool pair_path_ = true;
    bool pair_ = false;  // one east (vehicle 0) and one west (vehicle 1)
};

}  // namespace game
