#include "world/alley_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drivers/gp2y0a21_curve.hpp"

namespace world {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSensorReachMm = 800.0;   // beyond 80 cm the GP2Y0A21 output is flat at its floor
// A coasting side slower than this stops: the rest of its exponential run-out, a geometric
// series (< 0.1 um), is added at once instead of over the next thousands of steps.
constexpr double kRestMmS = 1e-3;
constexpr double kHeadOnTrackMm = 10.0;  // a queue head this far out of its bay is on the track
// What a skipped look keeps in hand (mm): far above the rounding of the slack's sums and a
// stopping side's run-out (< 0.1 um).
constexpr double kSlackMarginMm = 1.0;

// What one step spends of the last look's slack: bodies closing in on each other from both
// sides, and one going towards a line. (step_now, and the steps counted or taken without it.)
void spend_step(double& contact_slack, double& queue_slack, double moved_mm) {
    contact_slack -= 2 * moved_mm;
    queue_slack -= moved_mm;
}
}  // namespace

AlleyWorld::AlleyWorld(const WorldParams& p) : p_(p), rng_(p.seed), fault_rng_(p.seed ^ 0x6661756C74ull) {
    for (int d = 0; d < 256; ++d) speed_of_duty_[d] = steady_speed_mm_s(uint8_t(d));
    for (Heading h : {Heading::West, Heading::East}) {
        const double line = entrance_mm(h) - int(h) * p_.cell_mm / 2;  // the entrance
        start_[h == Heading::East] = int(h) * line;
        end_[h == Heading::East] = start_[h == Heading::East] + p_.cells * p_.cell_mm;
    }
}

double AlleyWorld::entrance_mm(Heading h) const {
    return h == Heading::East ? p_.cell_mm / 2 : (p_.cells - 0.5) * p_.cell_mm;
}

double AlleyWorld::bay_mm(Heading h, int q) const {
    // The q-th waiting position (0 = the head, in the virtual cell outside the entrance).
    const double d = (q + 1) * p_.cell_mm;
    return entrance_mm(h) - int(h) * d;
}

int AlleyWorld::add_robot(int id, Heading heading) {
    settle();
    Robot r;
    r.id = id;
    r.heading = heading;
    int q = 0;
    for (const auto& o : robots_)
        if (o.heading == heading && o.place == Place::Queued) ++q;
    r.x_mm = bay_mm(heading, q);
    robots_.push_back(r);
    faults_.emplace_back();
    return int(robots_.size()) - 1;
}

double AlleyWorld::steady_speed_mm_s(uint8_t duty) const {
    const MotorParams& m = p_.motor;
    const double rpm = m.no_load_rpm * (duty / 255.0 - m.load_torque_kgcm / m.stall_torque_kgcm);
    return std::max(0.0, rpm) / 60.0 * kPi * m.wheel_diameter_mm;
}

int AlleyWorld::cell_of(int i) const {
    const Robot& r = robot(i);
    return int(std::floor(r.x_mm / p_.cell_mm));
}

int AlleyWorld::passed_distance(int i) const {
    const Robot& r = robot(i);
    if (r.place == Place::Escaped) return p_.cells;
    if (r.place == Place::Queued) {
        int q = 0;  // position in the queue: how many queued robots of the group are nearer the entrance
        for (const auto& o : robots_)
            if (&o != &r && o.heading == r.heading && o.place == Place::Queued &&
                int(r.heading) * (o.x_mm - r.x_mm) > 0)
                ++q;
        return -(q + 1);
    }
    const int c = cell_of(i);
    return r.heading == Heading::East ? c : p_.cells - 1 - c;
}

bool AlleyWorld::on_track(int i) const {
    const Robot& r = robot(i);
    if (r.place == Place::InAlley) return true;
    if (r.place != Place::Queued) return false;
    const bool driving_in = r.drive.dir_left > 0 || r.drive.dir_right > 0;
    const double out_of_bay = int(r.heading) * (r.x_mm - bay_mm(r.heading, 0));
    // The queue head only; its place in the queue (a pass over the robots) last, as the
    // cheap tests settle most calls (this runs for every pair of robots at every physics tick).
    // Out of its bay by more than a return's error, it stands in the entrance: a robot backing
    // out of the alley meets it there (the contract's entrance swap). 60 mm let the backing
    // robot pass through a head that had stopped 20 mm out, and both ended ~40 mm off.
    return (driving_in || out_of_bay > kHeadOnTrackMm) && passed_distance(i) == -1;
}

double AlleyWorld::gap_ahead_mm(int i) const {
    const Robot& me = robot(i);
    if (me.place == Place::Escaped) return -1.0;
    const double front = me.x_mm + int(me.heading) * p_.body_mm / 2;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < size(); ++j) {
        const Robot& o = robot(j);
        // Robots on the track; in a waiting bay also the queued robot ahead in the same bay.
        // Other queued robots and escaped ones are out of view.
        if (j == i) continue;
        const double near_face = o.x_mm - int(me.heading) * p_.body_mm / 2;
        const double gap = int(me.heading) * (near_face - front);
        if (!(gap >= -p_.body_mm && gap < best)) continue;   // the cheap test first: most robots are not nearer
        const bool bay_mate = me.place == Place::Queued && o.place == Place::Queued && o.heading == me.heading;
        if (!(on_track(j) || bay_mate)) continue;
        best = std::max(0.0, gap);
    }
    return std::isinf(best) ? -1.0 : best;
}

int AlleyWorld::bumper_switches(int i) const {
    const Robot& r = robot(i);   // (takes the owed steps)
    const BodyFaults& f = faults_[size_t(i)];
    const bool front = f.bumper[0] >= 0 ? f.bumper[0] > 0 : r.bumper_front;
    const bool rear = f.bumper[1] >= 0 ? f.bumper[1] > 0 : r.bumper_rear;
    return (front ? 1 : 0) | (rear ? 2 : 0);
}

uint16_t AlleyWorld::ir_millivolts(int i) {
    settle();
    const BodyFaults& f = faults_[size_t(i)];
    if (f.ir == BodyFaults::Ir::Stuck) return uint16_t(std::clamp(f.ir_mv, 0.0, 5000.0));
    const double gap = gap_ahead_mm(i);
    double mv;
    if (gap < 0 || gap > kSensorReachMm) {
        mv = drivers::gp2y0a21::millivolts_at(800) - 60;  // nothing in range: below the 80 cm level
    } else if (gap >= 100) {
        mv = drivers::gp2y0a21::millivolts_at(uint16_t(gap));
    } else {
        // Closer than 10 cm the output peaks (about 3.1 V near 6 cm) and then falls.
        mv = gap >= 60 ? 3100 - (gap - 60) * (3100 - 2300) / 40.0 : 3100 * gap / 60.0;
    }
    if (p_.ir_noise_mv > 0) mv += p_.ir_noise_mv * noise_(rng_);
    if (f.ir == BodyFaults::Ir::Noisy) mv += f.ir_noise_mv * fault_noise_(fault_rng_);
    return uint16_t(std::clamp(mv, 0.0, 5000.0));
}

// Each side's target speed and grip follow from the drive and the faults alone.
void AlleyWorld::work_out_sides() {
    for (size_t i = 0; i < robots_.size(); ++i) {
        const Robot& r = robots_[i];
        const BodyFaults& f = faults_[i];
        sides_.push_back(Sides{f.stall[0] ? 0.0 : r.drive.dir_left * speed_of_duty_[r.drive.duty_left],
                               f.stall[1] ? 0.0 : r.drive.dir_right * speed_of_duty_[r.drive.duty_right],
                               1.0 - f.slip[0], 1.0 - f.slip[1], f.slip[0] == 0 && f.slip[1] == 0});   // wheel slip
    }
}

void AlleyWorld::take_owed_steps() const {
    AlleyWorld& self = const_cast<AlleyWorld&>(*this);   // never a const object: made to be stepped
    const long n = owed_;
    owed_ = 0;
    for (long k = 0; k < n;) {
        k += self.cruise(n - k, owed_dt_);   // as far as it goes (all of them, mostly)
        if (k == n) break;
        self.step_now(owed_dt_);   // one that looks, or where a body comes to rest
        ++k;
    }
}

// The last look's slack and sides still hold: nothing changed from outside since, the last
// step closed no bumper, and no look at every step is asked for.
bool AlleyWorld::slack_holds() const {
    return !look_every_step_ && touched_ == slack_touched_ && !contact_ && int(sides_.size()) == size();
}

// Of the next n steps, how many step_now would take without a look (the slack counted down as
// there: the step that looks is step_now's).
long AlleyWorld::steps_before_look(long n, double moved_mm) const {
    double contact_slack = contact_slack_mm_, queue_slack = queue_slack_mm_;
    long m = 0;
    for (; m < n; ++m) {
        spend_step(contact_slack, queue_slack, moved_mm);
        if (contact_slack < 0 || queue_slack < 0) break;
    }
    return m;
}

namespace {
using Lanes = double __attribute__((vector_size(32)));   // four lanes (one AVX register, or two SSE2)
using Mask = long __attribute__((vector_size(32)));
constexpr int kMostQuads = 8;   // groups of four lanes: 32 bodies

// The bodies of a cruise, four lanes to a group. Two sets of speeds and positions: a step goes
// from one to the other, and a step in which a body comes to rest is dropped (the set it
// started from is kept).
struct CruiseLanes {
    Lanes sl[2][kMostQuads], sr[2][kMostQuads], x[2][kMostQuads];
    Lanes tl[kMostQuads], tr[kMostQuads], gl[kMostQuads], gr[kMostQuads], k[kMostQuads];
    Mask coasting[kMostQuads];   // both targets 0: at rest once both speeds are under kRestMmS
    int quads = 0;
    int from = 0;   // the set that holds the bodies
};

// Up to m steps of step_now's arithmetic with the response a; the steps taken.
__attribute__((target_clones("avx2", "default"))) long step_lanes(CruiseLanes& c, double response, long m) {
    const Lanes a = {response, response, response, response};
    long step = 0;
    for (; step < m; ++step) {
        const int from = c.from, to = from ^ 1;
        Mask rests = {0, 0, 0, 0};
        for (int q = 0; q < c.quads; ++q) {
            const Lanes l = c.sl[from][q] + (c.tl[q] - c.sl[from][q]) * a;
            const Lanes r = c.sr[from][q] + (c.tr[q] - c.sr[from][q]) * a;
            rests |= c.coasting[q] & (l < kRestMmS) & (l > -kRestMmS) & (r < kRestMmS) & (r > -kRestMmS);
            c.sl[to][q] = l;
            c.sr[to][q] = r;
            c.x[to][q] = c.x[from][q] + (l * c.gl[q] + r * c.gr[q]) * c.k[q];
        }
        if (rests[0] | rests[1] | rests[2] | rests[3]) break;   // a body comes to rest in this step: step_now's
        c.from = to;
    }
    return step;
}
}  // namespace

// Up to n steps of dt at once while they look for nothing and no body comes to rest (that step
// is step_now's): step_now's operations on each value, in the same order, robot by robot in
// lanes of four (IEEE per lane, as the scalar ones; a full grip's product by 1 is exact), and
// the slack counted down as there. Returns the steps taken; 0: let step_now take the next.
long AlleyWorld::cruise(long n, double dt) {
    if (dt != response_dt_ || !slack_holds() || resting()) return 0;
    const double moved_mm = speed_bound_ * dt;
    const long m = steps_before_look(n, moved_mm);
    if (m == 0) return 0;
    CruiseLanes c;
    int lane_robot[4 * kMostQuads];
    int lanes = 0;
    for (int i = 0; i < size(); ++i) {
        const Robot& r = robots_[size_t(i)];
        if (r.place == Place::Escaped) continue;
        const Sides& side = sides_[size_t(i)];
        const bool coasts = side.target_left == 0 && side.target_right == 0;
        if (coasts && r.speed_left == 0 && r.speed_right == 0) continue;   // adds nothing (step_now skips it)
        if (lanes == 4 * kMostQuads) return 0;
        const int q = lanes / 4, l = lanes % 4;
        c.sl[0][q][l] = r.speed_left;
        c.sr[0][q][l] = r.speed_right;
        c.x[0][q][l] = r.x_mm;
        c.coasting[q][l] = coasts ? -1 : 0;
        c.tl[q][l] = side.target_left;
        c.tr[q][l] = side.target_right;
        c.gl[q][l] = side.full_grip ? 1.0 : side.grip_left;
        c.gr[q][l] = side.full_grip ? 1.0 : side.grip_right;
        c.k[q][l] = r.heading == Heading::East ? 0.5 * dt : -0.5 * dt;
        lane_robot[lanes++] = i;
    }
    if (lanes == 0) return 0;
    for (int j = lanes; j % 4; ++j) {   // lanes that stay 0
        const int q = j / 4, l = j % 4;
        c.sl[0][q][l] = c.sr[0][q][l] = c.x[0][q][l] = c.tl[q][l] = c.tr[q][l] = c.k[q][l] = 0;
        c.gl[q][l] = c.gr[q][l] = 1;
        c.coasting[q][l] = 0;
    }
    c.quads = (lanes + 3) / 4;
    const long steps = step_lanes(c, response_, m);
    if (steps == 0) return 0;
    for (int j = 0; j < lanes; ++j) {
        Robot& r = robots_[size_t(lane_robot[j])];
        r.speed_left = c.sl[c.from][j / 4][j % 4];
        r.speed_right = c.sr[c.from][j / 4][j % 4];
        r.x_mm = c.x[c.from][j / 4][j % 4];
    }
    for (long j = 0; j < steps; ++j) spend_step(contact_slack_mm_, queue_slack_mm_, moved_mm);   // as step_now
    rest_.clear();
    return steps;
}

// Steps from now whose slack keeps them from looking (with the margin of a few steps over the
// rounding of the slack's repeated sums): 0 if the next step looks or may touch a bumper.
long AlleyWorld::quiet_steps(double dt) const {
    if (!slack_holds() || contact_slack_mm_ < 0 || queue_slack_mm_ < 0) return 0;
    constexpr long kMost = 4096;
    const double moved_mm = speed_bound_ * dt;
    if (!(moved_mm > 0)) return kMost;
    const double steps = std::min(contact_slack_mm_ / (2 * moved_mm), queue_slack_mm_ / moved_mm) - 2;
    return steps >= double(kMost) ? kMost : steps < 1 ? 0 : long(steps);
}

bool AlleyWorld::step_later(double dt) {
    if (owed_ > 0) {
        if (dt != owed_dt_ || owed_ >= owed_budget_) return false;
        ++owed_;
        return true;
    }
    if (resting()) return false;
    const long n = quiet_steps(dt);
    if (n < 1) return false;
    owed_dt_ = dt;
    owed_budget_ = n;
    owed_ = 1;
    return true;
}

void AlleyWorld::step_now(double dt) {
    const MotorParams& m = p_.motor;
    if (dt != response_dt_) {   // the same quantum every step: exp() once
        response_dt_ = dt;
        response_ = 1.0 - std::exp(-dt / m.time_constant_s);
    }
    if (resting()) return;
    const bool changed = touched_ != slack_touched_ || look_every_step_;   // from outside, since the last look
    if (changed) contact_slack_mm_ = queue_slack_mm_ = -1;
    if (changed || int(sides_.size()) != size()) sides_.clear();
    if (sides_.empty()) work_out_sides();
    const bool clear_bumpers = contact_ || changed;   // else every bumper is open since the last step
    contact_ = false;
    const double a = response_;
    // int(heading) v dt with v = (left + right) / 2, as one product: halving and the heading's
    // sign are exact, so s k rounds the same exact product as ((h (0.5 s)) dt) did.
    const double k_of[2] = {-0.5 * dt, 0.5 * dt};   // per heading: West, East
    bool at_rest = true;
    for (int i = 0; i < size(); ++i) {
        Robot& r = robots_[size_t(i)];
        if (clear_bumpers) r.bumper = r.bumper_front = r.bumper_rear = false;
        if (r.place == Place::Escaped) continue;
        const Sides& side = sides_[size_t(i)];
        const double target_l = side.target_left, target_r = side.target_right;
        const double grip_l = side.grip_left, grip_r = side.grip_right;
        if (target_l == 0 && target_r == 0 && r.speed_left == 0 && r.speed_right == 0) continue;   // adds nothing
        r.speed_left += (target_l - r.speed_left) * a;
        r.speed_right += (target_r - r.speed_right) * a;
        // (A full grip multiplies by 1: exact, and skipped.)
        const double sum = side.full_grip ? r.speed_left + r.speed_right : r.speed_left * grip_l + r.speed_right * grip_r;
        r.x_mm += sum * k_of[r.heading == Heading::East];
        if (target_l == 0 && target_r == 0 && std::fabs(r.speed_left) < kRestMmS && std::fabs(r.speed_right) < kRestMmS) {
            // The run-out still to come: sum over n >= 1 of v (1 - a)^n dt.
            const double v = 0.5 * sum;
            r.x_mm += int(r.heading) * v * dt * (1.0 - a) / a;
            r.speed_left = r.speed_right = 0;
        } else {
            at_rest = false;
        }
    }
    std::vector<Place> places_before;
    if (at_rest)
        for (const auto& r : robots_) places_before.push_back(r.place);
    const double moved_mm = speed_bound_ * dt;   // no body went further this step
    spend_step(contact_slack_mm_, queue_slack_mm_, moved_mm);
    const bool look = contact_slack_mm_ < 0 || queue_slack_mm_ < 0;
    if (contact_slack_mm_ < 0) resolve_contacts();   // else no two bodies are within a body length
    if (queue_slack_mm_ < 0 || contact_) update_queues();   // else nobody crossed a line
    if (look) {
        speed_bound_ = speed_bound();
        slack_touched_ = touched_;
    }
    rest_.clear();
    if (!at_rest) return;
    for (size_t i = 0; i < robots_.size(); ++i) {
        const Robot& r = robots_[i];
        if (r.bumper || r.place != places_before[i]) {
            rest_.clear();
            return;
        }
        rest_.push_back(Rest{r.drive, r.x_mm, r.place});
    }
    rest_touched_ = touched_;
}

bool AlleyWorld::unchanged_since_rest() const {
    // The same drives (on_track reads the direction), positions and places, speeds still nil:
    // anything changed from outside (the binding, a test) steps again.
    if (rest_.size() != robots_.size()) return false;
    for (size_t i = 0; i < robots_.size(); ++i) {
        const Robot& r = robots_[i];
        const Rest& q = rest_[i];
        if (r.x_mm != q.x_mm || r.place != q.place || r.speed_left != 0 || r.speed_right != 0 ||
            r.drive.duty_left != q.drive.duty_left || r.drive.duty_right != q.drive.duty_right ||
            r.drive.dir_left != q.drive.dir_left || r.drive.dir_right != q.drive.dir_right)
            return false;
    }
    return true;
}

void AlleyWorld::resolve_contacts() {
    // Bodies cannot overlap: a pair that touches is pushed back to touching and
    // both bumpers close. A pair that was closing in stops dead (geared motors are
    // not back-driven: an inelastic bump); a pair touching without closing in keeps
    // its speeds, so a robot driving off is not held by the one behind it. The waiting bays lie
    // beside the track: queued robots touch only each other, never the robots
    // on the track (an escaping robot passes its opponents' bay).
    // Most steps no two bodies are within a body length: one branch-free pass over the pairs
    // tells, before the pass that acts on them.
    // The closest pair is next to each other in the order by position, which the bodies keep
    // from step to step: an insertion sort of last step's order is a pass.
    const int n = size();
    if (int(by_x_.size()) != n) {
        by_x_.resize(size_t(n));
        for (int i = 0; i < n; ++i) by_x_[size_t(i)] = i;
    }
    for (int k = 1; k < n; ++k) {
        const int r = by_x_[size_t(k)];
        const double x = robots_[size_t(r)].x_mm;
        int m = k;
        for (; m > 0 && robots_[size_t(by_x_[size_t(m - 1)])].x_mm > x; --m) by_x_[size_t(m)] = by_x_[size_t(m - 1)];
        by_x_[size_t(m)] = r;
    }
    // Escaped robots touch nobody: they are left out (one that stands beside a waiting bay would
    // keep the closest pair within a body length for the rest of the game).
    double closest = std::numeric_limits<double>::infinity();
    double prev_x = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
        const Robot& r = robots_[size_t(by_x_[size_t(k)])];
        if (r.place == Place::Escaped) continue;
        closest = std::min(closest, r.x_mm - prev_x);
        prev_x = r.x_mm;
    }
    contact_slack_mm_ = closest - p_.body_mm - kSlackMarginMm;
    if (closest > p_.body_mm) return;   // every pair's overlap below is negative
    for (int i = 0; i < size(); ++i) {
        for (int j = i + 1; j < size(); ++j) {
            Robot& a = robots_[size_t(i)];
            Robot& b = robots_[size_t(j)];
            const double overlap = p_.body_mm - std::fabs(a.x_mm - b.x_mm);
            if (overlap < 0) continue;   // the cheap test first: most pairs are apart
            const bool same_bay = a.place == Place::Queued && b.place == Place::Queued && a.heading == b.heading;
            if (!(on_track(i) && on_track(j)) && !same_bay) continue;
            const double dir = a.x_mm < b.x_mm ? -1.0 : 1.0;
            a.x_mm += dir * overlap / 2;
            b.x_mm -= dir * overlap / 2;
            const double va = int(a.heading) * 0.5 * (a.speed_left + a.speed_right);   // mm/s, eastwards
            const double vb = int(b.heading) * 0.5 * (b.speed_left + b.speed_right);
            if (dir * (va - vb) < 0)   // closing in (dir: the side of b that a is on)
                a.speed_left = a.speed_right = b.speed_left = b.speed_right = 0;
            if (!a.bumper) ++a.contacts;
            if (!b.bumper) ++b.contacts;
            a.bumper = b.bumper = true;
            contact_ = true;
            // The end that touched: the west body's east end, the east body's west end.
            Robot& west = a.x_mm < b.x_mm ? a : b;
            Robot& east = a.x_mm < b.x_mm ? b : a;
            (west.heading == Heading::East ? west.bumper_front : west.bumper_rear) = true;
            (east.heading == Heading::West ? east.bumper_front : east.bumper_rear) = true;
        }
    }
}

// No side of a body is faster than this until something is changed from outside: each side's
// speed moves towards its target (or stops), so it stays within the larger of the two.
double AlleyWorld::speed_bound() const {
    double bound = 0;
    for (size_t i = 0; i < robots_.size(); ++i) {
        const Robot& r = robots_[i];
        if (r.place == Place::Escaped) continue;
        const double grip = std::max({1.0, 1.0 - faults_[i].slip[0], 1.0 - faults_[i].slip[1]});
        const double target = std::max(std::abs(r.drive.dir_left) * speed_of_duty_[r.drive.duty_left],
                                       std::abs(r.drive.dir_right) * speed_of_duty_[r.drive.duty_right]);
        bound = std::max(bound, grip * std::max({target, std::fabs(r.speed_left), std::fabs(r.speed_right)}));
    }
    return bound;
}

void AlleyWorld::update_queues() {
    queue_slack_mm_ = std::numeric_limits<double>::infinity();
    for (int i = 0; i < size(); ++i) {
        Robot& r = robots_[size_t(i)];
        const double along = int(r.heading) * r.x_mm;                   // progress along the heading
        const double start = start_[r.heading == Heading::East], end = end_[r.heading == Heading::East];
        // Escaped once the centre is past the last cell's centre by most of a cell (a
        // calibrated move ends within millimetres of the exit line, on either side).
        if (r.place == Place::InAlley && along >= end - p_.cell_mm / 4) {
            r.place = Place::Escaped;
            r.speed_left = r.speed_right = 0;
        } else if (r.place == Place::InAlley && along < start) {
            r.place = Place::Queued;  // backed out: the head of its queue again
        } else if (r.place == Place::Queued && along >= start) {
            r.place = Place::InAlley;
        }
        // How far it may still go without crossing a line of its place.
        if (r.place == Place::InAlley)
            queue_slack_mm_ = std::min({queue_slack_mm_, end - p_.cell_mm / 4 - along, along - start});
        else if (r.place == Place::Queued)
            queue_slack_mm_ = std::min(queue_slack_mm_, start - along);
    }
    queue_slack_mm_ -= kSlackMarginMm;
}

}  // namespace world
