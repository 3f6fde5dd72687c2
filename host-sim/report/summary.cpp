#include "report/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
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
std::string resets_json(const std::vector<BootRecord>& boots) {
    std::string s = "[";
    for (size_t i = 0; i < boots.size(); ++i)
        s += fmt::format("{}{{\"at_s\": {:.3f}, \"cause\": \"{}\"}}", i ? ", " : "", boots[i].at_s, boots[i].cause);
    return s + "]";
}

// The recovery keys of a robot's object: its boots and the game slots it lost to re-sync.
std::string recovery_json(const RobotOutcome& r) {
    return fmt::format(", \"resets\": {}, \"slots_lost\": {}", resets_json(r.resets), r.slots_lost);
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

std::string robot_json(const RobotOutcome& r, const std::string& radio_json) {
    return fmt::format(
        "    {{\"id\": {}, \"group\": \"{}\", \"order\": {}, \"vehicle\": {}, \"level\": \"{}\", \"runner\": \"{}\", \"escaped\": {}, "
        "\"escape_slot\": {}, \"elapsed\": {}, \"collisions\": {}, \"states_sent\": {}, \"states_heard\": {}, "
        "\"cpu_awake\": {:.4f}, \"radio_on\": {:.4f}, \"stack_unused_bytes\": {}, \"max_offset_mm\": {:.1f}, \"radio\": {}{}, "
        "\"security\": {}}}",
        r.id, r.group, r.order, r.game_index, r.level, r.runner, r.escaped ? "true" : "false", r.escape_slot,
        r.elapsed, r.collisions, r.sent, r.heard, r.cpu_awake, r.radio_on, r.stack_unused, r.max_offset_mm, radio_json,
        recovery_json(r), security_json(r.security));
}

// "on" when every node reported security on, "off" when none did, else "mixed".
const char* fleet_security(const AlleyRunResult& res) {
    size_t on = res.beacon_security.on ? 1 : 0, n = 1;
    for (const auto& r : res.robots) on += r.security.on ? 1 : 0, ++n;
    return on == 0 ? "off" : on == n ? "on" : "mixed";
}

// What each attacker did (frames forged, replayed, modified, jammed) and what the robots' slot
// clocks went through (the attack's effect on the game's clock).
std::string attacker_json(const AlleyRunResult& res) {
    std::string json = ",\n  \"attacker\": [";
    for (size_t i = 0; i < res.attackers.size(); ++i) json += (i ? ",\n    " : "\n    ") + res.attackers[i];
    json += "\n  ],\n  \"attack_effect\": [";
    for (size_t i = 0; i < res.robots.size(); ++i) {
        const RobotOutcome& r = res.robots[i];
        json += fmt::format("{}\n    {{\"id\": {}, \"clock_syncs\": {}, \"clock_lost\": {}, \"clock_takeovers\": {}, "
                            "\"slots_lost\": {}, \"escaped\": {}, \"elapsed\": {}}}",
                            i ? "," : "", r.id, r.clock_syncs, r.clock_lost, r.clock_takeovers, r.slots_lost,
                            r.escaped ? "true" : "false", r.elapsed);
    }
    return json + "\n  ]";
}

}  // namespace

bool parse_security_line(const std::string& t, SecurityCounts& s) {
    if (t.rfind("security: ", 0) == 0) {
        s.reported = true;
        s.on = t.rfind("security: on", 0) == 0;
        return true;
    }
    // "sec on|off mic_fail=N replay=N unsecured=N bad_key=N bad_sec=N bad_origin=N exhausted=N late=N"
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

std::string security_json(const SecurityCounts& s) {
    return fmt::format("{{\"on\": {}, \"mic_fail\": {}, \"replay\": {}, \"unsecured\": {}, \"bad_key\": {}, "
                       "\"bad_sec\": {}, \"bad_origin\": {}, \"counter_exhausted\": {}, \"stamp_late\": {}}}",
                       s.on ? "true" : "false", s.mic_fail, s.replay, s.unsecured, s.bad_key, s.bad_sec, s.bad_origin,
                       s.exhausted, s.late);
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

std::string summary_json(const Scenario& sc, uint32_t run, const AlleyRunResult& res,
                         const std::vector<std::string>& radio_json) {
    std::string json = fmt::format(
        "{{\n  \"scenario\": \"{}\",\n  \"seed\": {},\n  \"run\": {},\n  \"run_seed\": {},\n  \"security\": \"{}\",\n"
        "  \"all_escaped\": {},\n"
        "  \"slots\": {},\n  \"simulated_s\": {:.1f},\n  \"wall_s\": {:.3f},\n  \"speed\": {:.1f},\n"
        "  \"position_mismatches\": {},\n  \"robots\": [\n",
        sc.name, sc.seed, run, game::run_seed(sc.seed, run), fleet_security(res),
        res.all_escaped ? "true" : "false", res.slots,
        res.simulated_s, res.wall_s, res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0, res.position_mismatches);
    for (size_t i = 0; i < res.robots.size(); ++i)
        json += robot_json(res.robots[i], radio_json[i]) + (i + 1 < res.robots.size() ? ",\n" : "\n");
    json += fmt::format("  ],\n  \"assistance\": {{\"id\": {}, \"resets\": {}, \"security\": {}}},\n  \"leds\": {},\n  \"faults\": [",
                        sc.beacon_id, resets_json(res.beacon_resets), security_json(res.beacon_security), res.leds);
    for (size_t i = 0; i < res.faults.size(); ++i) {   // kind, node (loss: from, to; null: every node), at, for
        const Fault& f = res.faults[i];
        const auto id = [](int v) { return v < 0 ? std::string("null") : std::to_string(v); };
        json += fmt::format("{}\n    {{\"kind\": \"{}\", ", i ? "," : "", fault_kind_name(f.kind));
        json += f.kind == FaultKind::Loss ? fmt::format("\"from\": {}, \"to\": {}, ", id(f.from), id(f.to))
                                          : fmt::format("\"node\": {}, ", f.node);
        json += fmt::format("\"at\": {}, \"for\": {}}}", f.at, f.duration < 0 ? "null" : fmt::format("{}", f.duration));
    }
    json += res.faults.empty() ? "]" : "\n  ]";
    if (!res.attackers.empty()) json += attacker_json(res);
    return json + "\n}\n";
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
