#include "game/world.hpp"

namespace game {

namespace {
enum : uint8_t { kPending = 0, kMoved = 1, kFailed = 2, kStays = 3 };

// The steps of World::resolve(), in order. Free functions in this unnamed namespace, given
// the world's parts they need, not members: with internal linkage and one caller each, GCC
// folds them back into resolve() and keeps the moves a local it can track. As private
// members they stayed out of line and the model ran 10-20% slower (1v1 nocomm, central).

// One slot's moves while they are resolved: where each vehicle is and wants to go, its
// action as resolved, how far its move got and the collisions it was in.
struct Moves {
    int16_t from[kMaxVehicles], to[kMaxVehicles];
    Action a[kMaxVehicles];
    uint8_t status[kMaxVehicles], coll[kMaxVehicles];
    uint8_t occupant[kMaxL];  // the vehicle in each alley cell at slot start, kNone if empty

    void collide(uint8_t i) {
        ++coll[i];
        status[i] = kFailed;
    }
};

// Every vehicle's move from the actions (rec: the world's slot records, started here).
void plan_moves(const World& w, const Action* actions, SlotRecord* rec, Moves& m) {
    for (uint8_t& cell : m.occupant) cell = World::kNone;  // all kMaxL: a fixed size the compiler inlines
    for (uint8_t i = 0; i < w.size(); ++i) {
        const Vehicle& v = w.vehicle(i);
        rec[i] = SlotRecord{!v.escaped, w.acting(v), kWait, 0, 0, false};
        m.coll[i] = 0;
        m.a[i] = w.acting(v) ? actions[i] : kWait;
        if (v.x == -1 && m.a[i] == kBack) m.a[i] = kWait;  // a queue head has no -1
        rec[i].action = m.a[i];
        m.from[i] = w.cell_of(v);
        m.to[i] = int16_t(m.from[i] + (v.group == Group::kEast ? m.a[i] : -m.a[i]));
        m.status[i] = m.a[i] == kWait ? kStays : kPending;
        if (w.in_alley(v)) m.occupant[m.from[i]] = i;
    }
}

// Swaps (queue head entering while the entrance occupant leaves through it included).
// Returns the collision events.
uint32_t collide_swaps(Moves& m, uint8_t n) {
    uint32_t events = 0;
    for (uint8_t i = 0; i < n; ++i)
        for (uint8_t j = uint8_t(i + 1); j < n; ++j)
            if (m.status[i] == kPending && m.status[j] == kPending && m.to[i] == m.from[j] &&
                m.to[j] == m.from[i]) {
                m.collide(i);
                m.collide(j);
                ++events;
            }
    return events;
}

// Two or more movers into a cell that was empty at slot start. Returns the collision events.
uint32_t move_into_empty_cells(Moves& m, uint8_t n, int16_t L) {
    uint32_t events = 0;
    for (uint8_t i = 0; i < n; ++i) {
        if (m.status[i] != kPending || m.to[i] < 0 || m.to[i] >= L || m.occupant[m.to[i]] != World::kNone)
            continue;
        bool first = true, shared = false;
        for (uint8_t j = 0; j < n; ++j) {
            if (j == i || m.status[j] != kPending || m.to[j] != m.to[i]) continue;
            shared = true;
            if (j < i) first = false;
        }
        if (!shared) {
            m.status[i] = kMoved;
        } else if (first) {
            const int16_t cell = m.to[i];
            for (uint8_t j = 0; j < n; ++j)
                if (m.status[j] == kPending && m.to[j] == cell) m.collide(j);
            ++events;
        }
    }
    return events;
}

// Moves into occupied cells: succeed iff the occupant moves away successfully (chains).
// Returns the collision events.
uint32_t move_into_occupied_cells(Moves& m, uint8_t n) {
    uint32_t events = 0;
    for (bool changed = true; changed;) {
        changed = false;
        for (uint8_t i = 0; i < n; ++i) {
            if (m.status[i] != kPending) continue;
            const uint8_t occ = m.occupant[m.to[i]];
            if (m.status[occ] == kPending) continue;
            changed = true;
            if (m.status[occ] == kMoved) {
                m.status[i] = kMoved;
            } else if (m.a[i] == kBack) {  // backward into the vehicle behind: a bump
                m.collide(i);
                ++m.coll[occ];
                ++events;
            } else {
                m.status[i] = kFailed;  // forward move blocked, no cost
            }
        }
    }
    return events;
}

// Elapsed time for everyone not yet escaped (queued vehicles included), then the moves
// (rec: the world's slot records, finished here). Returns the number of vehicles that escaped.
uint8_t apply_moves(World& w, const Moves& m, SlotRecord* rec) {
    const Params& p = w.params();
    uint8_t escapes = 0;
    bool entered[2] = {false, false}, returned[2] = {false, false};
    for (uint8_t i = 0; i < w.size(); ++i) {
        Vehicle& v = w.vehicle_mut(i);
        if (v.escaped) continue;
        v.t_e += 1 + (w.readings().collision_in_elapsed ? int32_t(p.k) : 0) * m.coll[i];
        v.collisions = uint16_t(v.collisions + m.coll[i]);
        rec[i].collided = m.coll[i];
        if (m.status[i] != kMoved) continue;
        rec[i].moved = true;
        const uint8_t g = uint8_t(v.group);
        if (v.x == -1 && m.a[i] == kForward) entered[g] = true;
        if (v.x == 0 && m.a[i] == kBack) returned[g] = true;
        v.x = int16_t(v.x + m.a[i]);
        if (v.x >= p.L) {
            v.escaped = true;
            ++escapes;
        }
    }
    // The queues move up behind a head that entered, back behind one that returned.
    for (uint8_t i = 0; i < w.size(); ++i) {
        Vehicle& v = w.vehicle_mut(i);
        if (v.escaped || rec[i].moved || v.x >= 0) continue;
        const uint8_t g = uint8_t(v.group);
        if (entered[g]) ++v.x;
        if (returned[g]) --v.x;
    }
    return escapes;
}
}  // namespace

bool World::reset(const Params& p, uint8_t n_east, uint8_t n_west, uint64_t run_seed) {
    n_ = remaining_ = 0;
    pair_ = false;
    slot_ = 0;
    collision_events_ = 0;
    if (!params_valid(p) || n_east + n_west == 0 || n_east + n_west > kMaxVehicles) return false;
    p_ = p;
    for (uint8_t i = 0; i < n_east + n_west; ++i) {
        Vehicle& v = v_[i];
        v.id = i;
        v.group = i < n_east ? Group::kEast : Group::kWest;
        const uint8_t q = i < n_east ? i : uint8_t(i - n_east);
        v.x = int16_t(-(q + 1));
        v.t_e = 0;
        v.collisions = 0;
        v.escaped = false;
        v.memory = fresh_memory();
        v.rng.seed(run_seed, i);
        rec_[i] = SlotRecord{true, false, kWait, 0, 0, false};
    }
    n_ = remaining_ = uint8_t(n_east + n_west);
    pair_ = n_east == 1 && n_west == 1;
    return true;
}

void World::place(uint8_t i, int16_t x, int32_t t_e) {
    v_[i].x = x;
    v_[i].t_e = t_e;
    v_[i].escaped = x >= p_.L;
    remaining_ = 0;
    for (uint8_t j = 0; j < n_; ++j) remaining_ += v_[j].escaped ? 0 : 1;
}

uint8_t World::sense(uint8_t i, uint8_t& d) const {
    d = 0;
    const Vehicle& v = v_[i];
    if (!acting(v)) return kNone;
    const int16_t dir = v.group == Group::kEast ? 1 : -1;
    const int16_t here = cell_of(v);
    uint8_t best = kNone;
    for (uint8_t j = 0; j < n_; ++j) {
        if (j == i || !in_alley(v_[j])) continue;
        const int16_t dist = int16_t((cell_of(v_[j]) - here) * dir);
        if (dist >= 1 && dist <= p_.D && (best == kNone || dist < d)) {
            best = j;
            d = uint8_t(dist);
        }
    }
    return best;
}

int16_t World::rear_x(Group g) const {
    int16_t r = p_.L;
    for (uint8_t i = 0; i < n_; ++i)
        if (!v_[i].escaped && v_[i].group == g && v_[i].x < r) r = v_[i].x;
    return r;
}

int16_t World::front_x(Group g) const {
    int16_t f = -1;
    bool any = false;
    for (uint8_t i = 0; i < n_; ++i)
        if (!v_[i].escaped && v_[i].group == g && (!any || v_[i].x > f)) {
            f = v_[i].x;
            any = true;
        }
    return f;
}

uint8_t World::count(Group g) const {
    uint8_t c = 0;
    for (uint8_t i = 0; i < n_; ++i) c += (!v_[i].escaped && v_[i].group == g) ? 1 : 0;
    return c;
}

uint8_t World::min_id(Group g) const {
    for (uint8_t i = 0; i < n_; ++i)
        if (v_[i].group == g) return v_[i].id;
    return 0xFF;
}

void World::look(SlotView& s) const {
    for (uint8_t g = 0; g < 2; ++g) {
        s.rear[g] = p_.L;
        s.front[g] = -1;
        s.count[g] = 0;
        s.min_id[g] = 0xFF;
    }
    for (uint8_t i = 0; i < n_; ++i) {
        const Vehicle& v = v_[i];
        const uint8_t g = uint8_t(v.group);
        if (s.min_id[g] == 0xFF) s.min_id[g] = v.id;  // ids ascend within a group
        s.sensed[i] = sense(i, s.d[i]);
        if (v.escaped) continue;
        if (s.count[g] == 0 || v.x > s.front[g]) s.front[g] = v.x;
        if (v.x < s.rear[g]) s.rear[g] = v.x;
        ++s.count[g];
    }
}

Observation World::observe(uint8_t i, const SlotView& s, const Action* decided, const VehicleType* types) const {
    const Vehicle& v = v_[i];
    const uint8_t g = uint8_t(v.group), og = uint8_t(1 - g);
    Observation o;
    o.group = v.group;
    o.x = v.x;
    o.t_e = v.t_e;
    o.d = s.d[i];
    const uint8_t j = s.sensed[i];
    o.sensed_is_mate = j != kNone && v_[j].group == v.group;
    o.mate_action = o.sensed_is_mate ? decided[j] : kWait;
    o.opp_type = (j != kNone && !o.sensed_is_mate) ? types[j] : VehicleType::kSR;
    o.opp_x = (j != kNone) ? v_[j].x : int16_t(0);
    o.opp_t_e = (j != kNone) ? v_[j].t_e : 0;
    o.own_rear_x = s.rear[g];
    o.opp_rear_x = s.rear[og];
    o.priority = group_has_priority(s.front[g], s.front[og], s.count[g], s.count[og], s.min_id[g], s.min_id[og]);
    o.opp_group_present = s.count[og] > 0;
    return o;
}

uint16_t World::free_flow_slots(const SlotView& s, uint16_t max_slots) const {
    // With D >= 2 and nothing sensed by anybody, every forward move goes into an empty cell
    // that no one else enters (two opposing vehicles two cells apart would sense each other).
    if (p_.policy == Policy::kCentral || p_.D < 2 || max_slots == 0) return 0;
    int16_t front[2] = {0, 0};
    bool any[2] = {false, false};
    uint16_t n = max_slots;
    for (uint8_t i = 0; i < n_; ++i) {
        const Vehicle& v = v_[i];
        if (!acting(v)) continue;
        if (s.d[i] != 0) return 0;
        if ((v.memory.flags & kMemYielding) && v.x >= 0) return 0;  // backing out of a yield
        const uint8_t g = uint8_t(v.group);
        const int16_t cell = cell_of(v);
        // a queue head with vehicles behind it: its successor senses it right after it enters
        if (v.x == -1 && s.count[g] > 0 && s.rear[g] < -1) n = 1;
        // the front of each group in cells: east moves up, west down
        if (!any[g] || (g == 0 ? cell > front[g] : cell < front[g])) front[g] = cell;
        any[g] = true;
    }
    // the run ends with the last escape
    int16_t last = 0;
    for (uint8_t i = 0; i < n_; ++i)
        if (!v_[i].escaped && p_.L - v_[i].x > last) last = int16_t(p_.L - v_[i].x);
    if (uint16_t(last) < n) n = uint16_t(last);
    if (any[0] && any[1]) {
        // facing fronts close in by 2 cells a slot; free while their distance exceeds D
        const int16_t dist = int16_t(front[1] - front[0]);
        const uint16_t free = uint16_t((dist - p_.D + 1) / 2);
        if (free < n) n = free;
    }
    return n;
}

uint16_t World::step_many(uint16_t max_slots) {
    uint16_t advanced = 0;
    while (advanced < max_slots && !done()) {
        uint16_t n;
        if (is_pair()) {
            n = step_pair(uint16_t(max_slots - advanced));
        } else {
            SlotView view{};  // zeroed (a few stores): clang-tidy's analyzer does not see look() fill it for play()
            look(view);
            n = free_flow_slots(view, uint16_t(max_slots - advanced));
            if (n == 0) play(view);
        }
        if (n == 0) {
            ++advanced;
            continue;
        }
        advance_free_flow(n);
        advanced = uint16_t(advanced + n);
    }
    return advanced;
}

void World::advance_free_flow(uint16_t n) {
    // n slots of everybody moving +1, exactly as decide() and resolve() would do them.
    for (uint8_t i = 0; i < n_; ++i) {
        Vehicle& v = v_[i];
        if (v.escaped) continue;
        if (!acting(v)) {  // queued behind a head: n == 1 if that head enters
            v.t_e += n;
            continue;
        }
        v.memory.flags &= uint8_t(~kMemYieldCandidate);  // what decide() does with d == 0
        if (v.x == -1) v.memory.flags &= uint8_t(~kMemYielding);
        const int16_t to_escape = int16_t(p_.L - v.x);
        if (to_escape <= int16_t(n)) {
            v.t_e += to_escape;
            v.x = p_.L;
            v.escaped = true;
            --remaining_;
        } else {
            v.t_e += n;
            v.x = int16_t(v.x + n);
        }
    }
    // the queued vehicles move up behind a head that entered (n == 1 then)
    for (uint8_t i = 0; i < n_; ++i) {
        Vehicle& v = v_[i];
        if (!v.escaped && v.x < -1) ++v.x;
    }
    slot_ = uint16_t(slot_ + n);
}

bool World::step() {
    if (done()) return false;
    if (is_pair()) {
        step_pair(0);  // no free flow: one slot
        return true;
    }
    SlotView view{};
    look(view);
    play(view);
    return true;
}

void World::play(const SlotView& view) {
    ++slot_;
    Action act[kMaxVehicles];
    VehicleType types[kMaxVehicles];
    for (uint8_t i = 0; i < kMaxVehicles; ++i) {  // all of them: a fixed size, a few wide stores
        act[i] = kWait;
        types[i] = VehicleType::kSR;
    }
    // Every acting vehicle's type from its own view (what TYPES/STATE broadcast).
    if (p_.policy == Policy::kTypes || p_.policy == Policy::kState)
        for (uint8_t i = 0; i < n_; ++i)
            if (acting(v_[i])) types[i] = own_type(p_, observe(i, view, act, types));
    // Decisions front to back within each group, so a mate's decision is known behind it.
    uint32_t decided = 0;  // bit i: vehicle i has decided
    static_assert(kMaxVehicles <= 32, "one bit per vehicle");
    for (uint8_t g = 0; g < 2; ++g) {
        for (;;) {
            uint8_t next = kNone;
            for (uint8_t i = 0; i < n_; ++i)
                if (!(decided & (uint32_t(1) << i)) && uint8_t(v_[i].group) == g && acting(v_[i]) &&
                    (next == kNone || v_[i].x > v_[next].x))
                    next = i;
            if (next == kNone) break;
            decided |= uint32_t(1) << next;
            act[next] = decide_one(next, view, act, types);
        }
    }
    resolve(act);
    for (uint8_t i = 0; i < n_; ++i) rec_[i].sensed_d = view.d[i];
}

// decide() under the readings: without R1 the stall memory is forgotten before each decision,
// without R2 a game -1 never becomes a yield candidate. With the contract's readings, decide().
Action World::decide_one(uint8_t i, const SlotView& s, const Action* decided, const VehicleType* types) {
    return decide_as_read(i, observe(i, s, decided, types));
}

Action World::decide_as_read(uint8_t i, const Observation& o) {
    Memory& m = v_[i].memory;
    if (!readings_.stall_rule) m.flags &= uint8_t(~kMemHasGame);
    const Action a = decide_(p_, o, m, v_[i].rng);
    const bool game = p_.policy == Policy::kNoComm || p_.policy == Policy::kTypes || p_.policy == Policy::kState;
    if (!readings_.commit_rule && game) m.flags &= uint8_t(~kMemYieldCandidate);
    return a;
}

void World::resolve(const Action* actions) {
    if (is_pair())
        resolve_pair(actions);
    else
        resolve_general(actions);
}

void World::resolve_general(const Action* actions) {
    Moves m;
    plan_moves(*this, actions, rec_, m);
    collision_events_ += collide_swaps(m, n_);
    collision_events_ += move_into_empty_cells(m, n_, p_.L);
    // Escapes and returns to the queue leave through virtual cells: free unless swapped.
    for (uint8_t i = 0; i < n_; ++i)
        if (m.status[i] == kPending && (m.to[i] < 0 || m.to[i] >= p_.L)) m.status[i] = kMoved;
    collision_events_ += move_into_occupied_cells(m, n_);
    remaining_ = uint8_t(remaining_ - apply_moves(*this, m, rec_));
}

}  // namespace game
