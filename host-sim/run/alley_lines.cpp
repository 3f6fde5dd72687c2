// What a run reads from its nodes' UART lines: the assistance node's slot boundaries (where
// every body's world cell is checked against the robot's own x), each robot's slot records
// and its escape report; every node's boots (its banner's reset cause), and the game slots a
// robot skipped or repeated.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "run/alley.hpp"

namespace sim {

namespace {

// A slot boundary: every robot's world cell must agree with its own x.
void check_positions(Alley& a, unsigned beacon_slot) {
    const Scenario& sc = *a.sc;
    AlleyRunResult& res = a.res;
    for (size_t i = 0; i < a.n_robots; ++i) {
        // A robot rebooted and not yet resumed has not said where it is: its last x is stale.
        if (res.robots[i].escaped || a.rebooted[i]) continue;
        // How far from its cell's centre the body stands (the firmware's dead reckoning).
        const world::Robot& body = a.world->robot(a.world_index[i]);
        if (body.place == world::Place::InAlley) {
            const double in_cell = body.x_mm - sc.cell_mm * std::floor(body.x_mm / sc.cell_mm);
            res.robots[i].max_offset_mm = std::max(res.robots[i].max_offset_mm, std::fabs(in_cell - sc.cell_mm / 2));
        }
        const int wx = a.world->passed_distance(a.world_index[i]);
        if (wx != a.last_x[i] && !(wx < 0 && a.last_x[i] < 0)) {
            ++res.position_mismatches;
            std::fprintf(stderr, "alley-sim: %s: beacon slot %u: robot %u thinks x=%d, the world has x=%d\n",
                         sc.name.c_str(), beacon_slot, sc.robots[i].id, a.last_x[i], wx);
        }
    }
}

// A boot banner ("alley robot fw 1.2 id=.. ... reset=CAUSE cfg=..") appended to `boots`.
void on_banner(const LogLine& l, std::vector<BootRecord>& boots) {
    const std::string& t = l.text;
    if (t.rfind("alley ", 0) != 0 || t.find(" fw ") == std::string::npos) return;
    const size_t at = t.find(" reset=");
    if (at == std::string::npos) return;
    const size_t from = at + 7, end = t.find(' ', from);
    boots.push_back(BootRecord{double(l.cycle) / Simulation::kTimelineHz, t.substr(from, end - from)});
}

// Game slots skipped (slot N+2 after N) or repeated (N again, or an earlier one) before the escape.
void count_slots_lost(RobotOutcome& r, int slot) {
    if (r.escaped) return;
    const int prev = r.last_record_slot;
    if (slot > prev + 1) r.slots_lost += slot - prev - 1;
    else if (slot <= prev) r.slots_lost += prev - slot + 1;
    r.last_record_slot = slot;
}

void on_beacon_line(Alley& a, const LogLine& l, const AlleyRunOptions& o) {
    on_banner(l, a.res.beacon_resets);
    if (parse_security_line(l.text, a.res.beacon_security)) return;
    unsigned bs = 0;
    if (l.text.rfind("slot", 0) != 0 || std::sscanf(l.text.c_str(), "slot %u", &bs) != 1 || l.text.find(' ', 5) != std::string::npos) return;
    if (int(bs) >= o.start_slot && a.positions)
        a.positions->on_slot(int(bs) - o.start_slot + 1, double(l.cycle) / Simulation::kTimelineHz);
    if (int(bs) >= o.start_slot + 1) check_positions(a, bs);
}

void on_robot_line(Alley& a, const LogLine& l, size_t local, bool& stop) {
    const Scenario& sc = *a.sc;
    RobotOutcome& r = a.res.robots[local];
    const size_t boots = r.resets.size();
    on_banner(l, r.resets);
    if (r.resets.size() > boots && boots > 0) a.rebooted[local] = true;
    if (l.text.rfind("sync slot ", 0) == 0) ++r.clock_syncs;
    if (l.text.rfind("sync lost ", 0) == 0) ++r.clock_lost;
    if (l.text.rfind("clock take-over ", 0) == 0) ++r.clock_takeovers;
    if (parse_security_line(l.text, r.security)) return;
    // (sscanf only for the lines that can match: "slot ..." and "escaped ...", a few of many.)
    const bool slot_line = l.text.rfind("slot", 0) == 0, escape_line = l.text.rfind("escaped", 0) == 0;
    int s, x, d, act, te;
    char what[8] = {};
    if (slot_line && std::sscanf(l.text.c_str(), "slot %d x=%d d=%d a=%d res=%7s te=%d", &s, &x, &d, &act, what, &te) == 6) {
        const std::string res = what;   // ok, blk, col (hit at one end) or col2 (at both ends)
        const int col = res == "col2" ? 2 : res == "col" ? 1 : 0;
        count_slots_lost(r, s);
        a.rebooted[local] = false;
        a.rows.push_back(TraceRow{s, int(r.id), r.group, x, act, col, te});
        a.last_x[local] = x;
        ++r.slots_logged;
        r.collisions += unsigned(col);
        a.last_slot = std::max(a.last_slot, s);
        if (x >= sc.cells && !r.escaped) {
            r.escaped = true;
            r.escape_slot = s;
            r.elapsed = te;
            ++a.escaped;
        }
        if (r.slots_logged >= sc.slot_cap) stop = true;
    }
    unsigned es = 0, ete = 0, ec = 0, sent = 0, heard = 0, stack = 0;
    const int got = !escape_line ? 0 : std::sscanf(l.text.c_str(), "escaped slot %u te=%u collisions=%u sent=%u heard=%u stack_unused=%u",
                                &es, &ete, &ec, &sent, &heard, &stack);
    if (got >= 5) {
        r.sent = sent;
        r.heard = heard;
        if (got == 6 && r.runner != "native") r.stack_unused = int(stack);   // the stack paint is the AVR's
    }
}

}  // namespace

void on_alley_line(Alley& a, const LogLine& l, const AlleyRunOptions& o, size_t local, bool& stop) {
    if (a.rebooted.size() < a.n_robots) a.rebooted.resize(a.n_robots, false);   // an Alley built by hand
    if (local == a.n_robots) on_beacon_line(a, l, o);
    else on_robot_line(a, l, local, stop);
}

}  // namespace sim
