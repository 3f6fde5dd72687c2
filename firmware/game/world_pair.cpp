// The world rules of world.cpp for one east vehicle (0) and one west vehicle (1), the
// one-vs-one runs the Monte Carlo runner makes by the million. Every rule is the general one
// with what two facing vehicles cannot meet left out: no mates, no queue behind a head, no
// chains, no bump (the one behind a vehicle is never the other). The same outcomes, records
// and draws as the general path (game_world_test compares the two).
#include "game/world.hpp"

namespace game {

namespace {

// What look() finds at the start of a slot, for the pair. Free functions with one caller
// each, so GCC folds them into step_pair() (as members they stayed out of line).
struct PairView {
    uint8_t d[2];  // what each senses of the other (0 = nothing)
    int16_t rear[2], front[2];
    bool present[2];  // not escaped
};

void look_pair(const World& w, PairView& s) {
    const Vehicle& east = w.vehicle(0);
    const Vehicle& west = w.vehicle(1);
    const int16_t L = w.params().L;
    // They face each other: the cells between them, the same for both.
    const int16_t dist = int16_t(L - 1 - east.x - west.x);
    const bool near = dist >= 1 && dist <= w.params().D;
    s.d[0] = (near && w.acting(east) && w.in_alley(west)) ? uint8_t(dist) : uint8_t(0);
    s.d[1] = (near && w.acting(west) && w.in_alley(east)) ? uint8_t(dist) : uint8_t(0);
    for (uint8_t g = 0; g < 2; ++g) {
        const Vehicle& v = w.vehicle(g);
        s.present[g] = !v.escaped;
        s.front[g] = v.escaped ? int16_t(-1) : v.x;
        s.rear[g] = v.escaped ? L : v.x;
    }
}

Observation observe_pair(const World& w, uint8_t i, const PairView& s, const VehicleType* types) {
    const Vehicle& v = w.vehicle(i);
    const uint8_t j = uint8_t(1 - i);
    const Vehicle& other = w.vehicle(j);
    const bool sensed = s.d[i] != 0;
    Observation o;
    o.group = v.group;
    o.x = v.x;
    o.t_e = v.t_e;
    o.d = s.d[i];
    o.sensed_is_mate = false;
    o.mate_action = kWait;
    o.opp_type = sensed ? types[j] : VehicleType::kSR;
    o.opp_x = sensed ? other.x : int16_t(0);
    o.opp_t_e = sensed ? other.t_e : 0;
    o.own_rear_x = s.rear[i];
    o.opp_rear_x = s.rear[j];
    o.priority = group_has_priority(s.front[i], s.front[j], s.present[i], s.present[j], i, j);
    o.opp_group_present = s.present[j];
    return o;
}

// free_flow_slots() for the pair: no queue behind a head.
uint16_t free_flow_pair(const World& w, const PairView& s, uint16_t max_slots) {
    const Params& p = w.params();
    if (p.policy == Policy::kCentral || p.D < 2 || max_slots == 0) return 0;
    int16_t cell[2] = {0, 0}, last = 0;
    bool any[2] = {false, false};
    for (uint8_t i = 0; i < 2; ++i) {
        const Vehicle& v = w.vehicle(i);
        if (v.escaped) continue;
        if (p.L - v.x > last) last = int16_t(p.L - v.x);  // the run ends with the last escape
        if (!w.acting(v)) continue;
        if (s.d[i] != 0) return 0;
        if ((v.memory.flags & kMemYielding) && v.x >= 0) return 0;  // backing out of a yield
        cell[i] = w.cell_of(v);
        any[i] = true;
    }
    uint16_t n = max_slots;
    if (uint16_t(last) < n) n = uint16_t(last);
    if (any[0] && any[1]) {
        // facing fronts close in by 2 cells a slot; free while their distance exceeds D
        const uint16_t free = uint16_t((int16_t(cell[1] - cell[0]) - p.D + 1) / 2);
        if (free < n) n = free;
    }
    return n;
}

}  // namespace

uint16_t World::step_pair(uint16_t max_free_slots) {
    PairView s{};
    look_pair(*this, s);
    const uint16_t n = free_flow_pair(*this, s, max_free_slots);
    if (n != 0) return n;
    // One slot as play() has it: types, then east's decision, then west's, then the moves.
    ++slot_;
    Action act[2] = {kWait, kWait};
    VehicleType types[2] = {VehicleType::kSR, VehicleType::kSR};
    if (p_.policy == Policy::kTypes || p_.policy == Policy::kState)
        for (uint8_t i = 0; i < 2; ++i)
            if (acting(v_[i])) types[i] = own_type(p_, observe_pair(*this, i, s, types));
    for (uint8_t i = 0; i < 2; ++i)
        if (acting(v_[i])) act[i] = decide_as_read(i, observe_pair(*this, i, s, types));
    resolve_pair(act);
    rec_[0].sensed_d = s.d[0];
    rec_[1].sensed_d = s.d[1];
    return 0;
}

void World::resolve_pair(const Action* actions) {
    Action a[2];
    bool moves[2];
    for (uint8_t i = 0; i < 2; ++i) {
        const Vehicle& v = v_[i];
        a[i] = acting(v) ? actions[i] : kWait;
        if (v.x == -1 && a[i] == kBack) a[i] = kWait;  // a queue head has no -1
        rec_[i] = SlotRecord{!v.escaped, acting(v), a[i], 0, 0, false};
        moves[i] = a[i] != kWait;
    }
    // Facing each other, dist cells apart (1: neighbours), they meet only moving forward:
    // every other move goes into a cell nobody else enters, or a virtual one.
    uint8_t coll = 0;  // both collide or neither
    if (acting(v_[0]) && acting(v_[1])) {
        const int16_t dist = int16_t(p_.L - 1 - v_[0].x - v_[1].x);
        if (a[0] == kForward && a[1] == kForward && dist <= 2) {
            // a swap (a queue head entering while the other leaves through the entrance
            // included), or both into the cell between them
            moves[0] = moves[1] = false;
            coll = 1;
            ++collision_events_;
        } else if (dist == 1) {
            // forward into the cell of one that waits there: blocked, at no cost (a queue
            // head's cell is virtual: the move leaves the alley)
            if (a[0] == kForward && a[1] == kWait && in_alley(v_[1])) moves[0] = false;
            if (a[1] == kForward && a[0] == kWait && in_alley(v_[0])) moves[1] = false;
        }
    }
    for (uint8_t i = 0; i < 2; ++i) {
        Vehicle& v = v_[i];
        if (v.escaped) continue;
        v.t_e += 1 + (readings_.collision_in_elapsed ? int32_t(p_.k) : 0) * coll;
        v.collisions = uint16_t(v.collisions + coll);
        rec_[i].collided = coll;
        if (!moves[i]) continue;
        rec_[i].moved = true;
        v.x = int16_t(v.x + a[i]);
        if (v.x >= p_.L) {
            v.escaped = true;
            --remaining_;
        }
    }
}

}  // namespace game
