#include "report/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include "game/group.hpp"
#include "game/run_seed.hpp"

namespace sim {

namespace {

std::string half(int h2) { return h2 % 2 ? fmt::format("{}.5", h2 / 2) : fmt::format("{}", h2 / 2); }

const char* policy_of(core::InfoLevel l) {
    switch (l) {
        case core::InfoLevel::Random: return "random";
        case core::InfoLevel::RandomCommit: return "random-c";
        case core::InfoLevel::NoComm: return "nocomm";
        case core::InfoLevel::Types: return "types";
        case core::InfoLevel::State: return "state";
    }
    return "?";
}

// A node's boots as a JSON array: [{"at_s": 0.0, "cause": "power-on"}, ...].
Json resets_json(const std::vector<BootRecord>& boots) {
    Json a = Json::array();
    for (const BootRecord& b : boots) a.push_back({{"at_s", rounded(b.at_s, 3)}, {"cause", b.cause}});
    return a;
}

// summary.txt's lines on resets after the power-on and slots lost (none when nothing happened).
std::string recovery_lines(const Scenario& sc, const AlleyRunResult& r) {
    std::string s;
    const auto boots = [](const std::vector<BootRecord>& b) {
        std::string t;
        for (size_t i = 1; i < b.size(); ++i) t += fmt::format("{}{} at {:.1f} s", i > 1 ? ", " : "", b[i].cause, b[i].at_s);
        return t;
    };
    for (const auto& x : r.robots)
        if (x.resets.size() > 1) s += fmt::format("robot {} reset: {}\n", x.id, boots(x.resets));
    if (r.beacon_resets.size() > 1) s += fmt::format("assistance node {} reset: {}\n", sc.beacon_id, boots(r.beacon_resets));
    for (const auto& x : r.robots)
        if (x.slots_lost) s += fmt::format("robot {} lost {} game slot(s) to re-sync (skipped or repeated)\n", x.id, x.slots_lost);
    return s;
}

Json robot_json(const RobotOutcome& r, const Json& radio) {
    return Json{{"id", r.id},
                {"group", std::string(1, r.group)},
                {"order", r.order},
                {"level", r.level},
                {"runner", r.runner},
                {"escaped", r.escaped},
                {"escape_slot", r.escape_slot},
                {"elapsed", r.elapsed},
                {"collisions", r.collisions},
                {"states_sent", r.sent},
                {"states_heard", r.heard},
                {"cpu_awake", rounded(r.cpu_awake, 4)},
                {"radio_on", rounded(r.radio_on, 4)},
                {"stack_unused_bytes", r.stack_unused},
                {"max_offset_mm", rounded(r.max_offset_mm, 1)},
                {"radio", radio},
                {"resets", resets_json(r.resets)},   // its boots and the game slots it lost to re-sync
                {"slots_lost", r.slots_lost},
                {"security", security_json(r.security)}};
}

// "on" when every node reported security on, "off" when none did, else "mixed".
const char* fleet_security(const AlleyRunResult& res) {
    size_t on = res.beacon_security.on ? 1 : 0, n = 1;
    for (const auto& r : res.robots) on += r.security.on ? 1 : 0, ++n;
    return on == 0 ? "off" : on == n ? "on" : "mixed";
}

// What each attacker did (frames forged, replayed, modified, jammed) and what the robots' slot
// clocks went through (the attack's effect on the game's clock).
void add_attackers(const AlleyRunResult& res, Json& summary) {
    summary["attacker"] = res.attackers;
    Json effect = Json::array();
    for (const RobotOutcome& r : res.robots)
        effect.push_back({{"id", r.id},
                          {"clock_syncs", r.clock_syncs},
                          {"clock_lost", r.clock_lost},
                          {"clock_takeovers", r.clock_takeovers},
                          {"slots_lost", r.slots_lost},
                          {"escaped", r.escaped},
                          {"elapsed", r.elapsed}});
    summary["attack_effect"] = effect;
}

// A fault that began: kind, node (loss: from, to; null: every node), at, for (null: to the end).
Json fault_json(const Fault& f) {
    const auto id = [](int v) { return v < 0 ? Json() : Json(v); };
    Json j = {{"kind", fault_kind_name(f.kind)}};
    if (f.kind == FaultKind::Loss) {
        j["from"] = id(f.from);
        j["to"] = id(f.to);
    } else {
        j["node"] = f.node;
    }
    j["at"] = number(f.at);
    j["for"] = f.duration < 0 ? Json() : number(f.duration);
    return j;
}

}  // namespace

bool parse_security_line(const std::string& t, SecurityCounts& s) {
    if (t.rfind("security: ", 0) == 0) {
        s.reported = true;
        s.on = t.rfind("security: on", 0) == 0;
        return true;
    }
    // "sec on|off mic_fail=N replay=N unsecured=N bad_key=N bad_sec=N bad_origin=N exhausted=N late=N"
    // Most lines are none of these: their first word tells, before a stream is built to read them.
    size_t w = 0;
    while (w < t.size() && std::isspace(static_cast<unsigned char>(t[w]))) ++w;
    if (t.compare(w, 3, "sec") != 0 || (w + 3 < t.size() && !std::isspace(static_cast<unsigned char>(t[w + 3]))))
        return false;
    SecurityCounts c;
    unsigned* const fields[] = {&c.mic_fail, &c.replay,     &c.unsecured, &c.bad_key, &c.bad_sec,
                                &c.bad_origin, &c.exhausted, &c.late};
    static const char* const names[] = {"mic_fail", "replay", "unsecured", "bad_key", "bad_sec",
                                        "bad_origin", "exhausted", "late"};
    std::istringstream in(t);
    std::string word, state;
    if (!(in >> word >> state) || word != "sec" || (state != "on" && state != "off")) return false;
    for (size_t i = 0; i < std::size(fields); ++i) {
        const std::string want = std::string(names[i]) + "=";
        if (!(in >> word) || word.rfind(want, 0) != 0) return false;
        const char* first = word.data() + want.size();
        const char* last = word.data() + word.size();
        const auto [end, err] = std::from_chars(first, last, *fields[i]);
        if (err != std::errc() || end != last || first == last) return false;
    }
    c.reported = s.reported;
    c.on = s.on;
    s = c;
    return true;
}

Json security_json(const SecurityCounts& s) {
    return Json{{"on", s.on},
                {"mic_fail", s.mic_fail},
                {"replay", s.replay},
                {"unsecured", s.unsecured},
                {"bad_key", s.bad_key},
                {"bad_sec", s.bad_sec},
                {"bad_origin", s.bad_origin},
                {"counter_exhausted", s.exhausted},
                {"stamp_late", s.late}};
}

std::string trace_csv(const Scenario& sc, std::vector<TraceRow>& rows, core::InfoLevel level, uint32_t run) {
    int n_east = 0, n_west = 0;
    std::map<int, size_t> listed_at;   // robot id -> its place in the scenario
    for (const auto& r : sc.robots) {
        (r.group == game::Group::kEast ? n_east : n_west)++;
        listed_at.emplace(r.id, listed_at.size());
    }
    std::stable_sort(rows.begin(), rows.end(), [&](const TraceRow& x, const TraceRow& y) {
        return x.slot != y.slot ? x.slot < y.slot : listed_at[x.robot] < listed_at[y.robot];
    });
    std::string csv = fmt::format(
        "# alley trace v2: policy={} L={} k={} D={} tau={} w={} east={} west={} seed={} run={} run_seed={} cap={}\n",
        policy_of(level), sc.cells, sc.k, sc.sense_cells, half(2 * sc.tau_or_default()), half(2 * sc.w_or_default()),
        n_east, n_west, sc.seed, run, game::run_seed(sc.seed, run), sc.slot_cap);
    csv += "slot,robot,group,x,action,collision,t_e\n";
    for (const TraceRow& r : rows)
        csv += fmt::format("{},{},{},{},{},{},{}\n", r.slot, r.robot, r.group, r.x, r.action, r.collision, r.t_e);
    return csv;
}

Json summary_json(const Scenario& sc, uint32_t run, const AlleyRunResult& res, const std::vector<Json>& radio) {
    Json j = {{"scenario", sc.name},
              {"seed", sc.seed},
              {"run", run},
              {"run_seed", game::run_seed(sc.seed, run)},
              {"security", fleet_security(res)},
              {"all_escaped", res.all_escaped},
              {"slots", res.slots},
              {"simulated_s", rounded(res.simulated_s, 1)},
              {"wall_s", rounded(res.wall_s, 3)},
              {"speed", rounded(res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0, 1)},
              {"position_mismatches", res.position_mismatches}};
    Json robots = Json::array();
    for (size_t i = 0; i < res.robots.size(); ++i) robots.push_back(robot_json(res.robots[i], radio.at(i)));
    j["robots"] = robots;
    j["assistance"] = {{"id", sc.beacon_id},
                       {"resets", resets_json(res.beacon_resets)},
                       {"security", security_json(res.beacon_security)}};
    j["leds"] = res.leds;
    Json faults = Json::array();
    for (const Fault& f : res.faults) faults.push_back(fault_json(f));
    j["faults"] = faults;
    if (!res.attackers.empty()) add_attackers(res, j);
    return j;
}

std::string format_table(const Scenario& sc, const AlleyRunResult& r) {
    std::string s = fmt::format("{}: {} robots, {}, {} slots, {:.0f} simulated s in {:.1f} wall s ({:.0f}x real time)\n",
                                sc.name, r.robots.size(), r.all_escaped ? "all escaped" : "NOT all escaped", r.slots,
                                r.simulated_s, r.wall_s, r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0);
    s += "robot group order level     escaped  elapsed  collisions  sent  heard  cpu-awake  radio-on  stack-unused\n";
    for (const auto& x : r.robots)
        s += fmt::format("{:>5} {:>5} {:>5} {:<9} {:>7}  {:>7}  {:>10}  {:>4}  {:>5}  {:>8.2f}%  {:>7.1f}%  {:>10}\n",
                         x.id, x.group, x.order, x.level, x.escaped ? fmt::format("slot {}", x.escape_slot) : "no",
                         x.escaped ? fmt::format("{}", x.elapsed) : "-", x.collisions, x.sent, x.heard,
                         100 * x.cpu_awake, 100 * x.radio_on,
                         x.escaped && x.stack_unused >= 0 ? fmt::format("{} B", x.stack_unused) : "-");
    s += recovery_lines(sc, r);
    if (r.position_mismatches) s += fmt::format("WARNING: {} world/robot position mismatches\n", r.position_mismatches);
    return s;
}

}  // namespace sim
