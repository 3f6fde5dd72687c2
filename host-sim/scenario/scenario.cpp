#include "scenario/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "scenario/node_table.hpp"
#include "scenario/toml_reader.hpp"

namespace sim {

namespace {

using scenario_toml::Array;
using scenario_toml::get;
using scenario_toml::Reader;
using scenario_toml::Table;
using scenario_toml::Value;

core::InfoLevel parse_level(const Reader& r, const Value* n, const std::string& key, const std::string& s) {
    static const std::pair<const char*, core::InfoLevel> levels[] = {
        {"RANDOM", core::InfoLevel::Random}, {"RANDOM-C", core::InfoLevel::RandomCommit},
        {"NOCOMM", core::InfoLevel::NoComm}, {"TYPES", core::InfoLevel::Types}, {"STATE", core::InfoLevel::State}};
    for (const auto& [name, l] : levels)
        if (s == name) return l;
    r.fail(n, key, "'" + s + "' is not one of RANDOM, RANDOM-C, NOCOMM, TYPES, STATE");
}

// One --set KEY=VALUE into the parsed file: KEY is dotted (game.k, radio.ideal), an array
// element by index or every element by * (robot.0.level, robot.*.runner); VALUE is TOML (5,
// 0.5, true, "E") or, if it does not parse as TOML, a bare string (STATE). Tables on the way
// are created; an index past the end or a step into a value is an error.
void apply_override(Value& root, const std::string& assignment) {
    const std::string where = "--set " + assignment;
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw ScenarioError(where + ": expected KEY=VALUE");
    const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    Value value;
    try {
        std::istringstream in("v = " + text);
        const Value doc = toml::parse<toml::discard_comments, std::map, std::vector>(in, where);
        value = doc.as_table().at("v");
    } catch (const toml::exception&) {   // not TOML: a bare string (STATE)
        value = Value(text);
    }
    std::vector<std::string> parts;
    for (size_t at = 0;;) {
        const size_t dot = key.find('.', at);
        parts.push_back(key.substr(at, dot == std::string::npos ? std::string::npos : dot - at));
        if (dot == std::string::npos) break;
        at = dot + 1;
    }
    for (const auto& p : parts)
        if (p.empty()) throw ScenarioError(where + ": empty part in the key");
    // Walks the path from `node`, assigning at the end; '*' fans out over an array.
    std::function<void(Value&, size_t)> walk = [&](Value& node, size_t i) {
        const std::string& part = parts[i];
        const bool last = i + 1 == parts.size();
        if (node.is_table()) {
            Table& t = node.as_table();
            if (last) {
                t[part] = value;
                return;
            }
            if (!t.count(part)) t[part] = Value(Table{});
            walk(t[part], i + 1);
        } else if (node.is_array()) {
            Array& a = node.as_array();
            if (last) throw ScenarioError(where + ": '" + part + "' would replace an element of an array");
            if (part == "*") {
                for (auto& e : a) walk(e, i + 1);
                return;
            }
            char* end = nullptr;
            const unsigned long idx = std::strtoul(part.c_str(), &end, 10);
            if (*end || idx >= a.size())
                throw ScenarioError(fmt::format("{}: '{}': no such element (the array has {})", where, part, a.size()));
            walk(a[idx], i + 1);
        } else {
            throw ScenarioError(where + ": '" + parts[i - 1] + "' is a value, not a table");
        }
    };
    walk(root, 0);
}

// toml11's message is "[error] toml::parse_xxx: what went wrong" and then the lines around it.
std::string toml_problem(const char* what) {
    std::string m(what);
    m = m.substr(0, m.find('\n'));
    if (m.rfind("[error] ", 0) == 0) m.erase(0, 8);
    if (m.rfind("toml::", 0) == 0 && m.find(": ") != std::string::npos) m.erase(0, m.find(": ") + 2);
    return m;
}

// The line of the first byte that is not well-formed UTF-8 (RFC 3629: no overlongs, no
// surrogates, at most U+10FFFF), or 0. A TOML file is UTF-8, and toml11 3.7.1 reads past the
// end of its buffer on some invalid sequences (found by the scenario harness), so they are
// refused before it sees them.
int first_invalid_utf8_line(const std::string& t) {
    int line = 1;
    for (size_t i = 0; i < t.size();) {
        const auto b = static_cast<unsigned char>(t[i]);
        if (b == '\n') ++line;
        size_t n = b < 0x80 ? 1 : (b >= 0xC2 && b <= 0xDF) ? 2 : (b >= 0xE0 && b <= 0xEF) ? 3 : (b >= 0xF0 && b <= 0xF4) ? 4 : 0;
        if (n == 0 || i + n > t.size()) return line;
        for (size_t k = 1; k < n; ++k)
            if ((static_cast<unsigned char>(t[i + k]) & 0xC0) != 0x80) return line;
        const auto c1 = static_cast<unsigned char>(n > 1 ? t[i + 1] : 0);
        if ((b == 0xE0 && c1 < 0xA0) || (b == 0xED && c1 > 0x9F) || (b == 0xF0 && c1 < 0x90) || (b == 0xF4 && c1 > 0x8F))
            return line;
        i += n;
    }
    return 0;
}

Value parse_toml(const std::string& text, const std::string& source) {
    if (const int bad = first_invalid_utf8_line(text))
        throw ScenarioError(fmt::format("{}:{}: not valid TOML: the file is not UTF-8", source, bad));
    std::istringstream in(text);
    try {
        return toml::parse<toml::discard_comments, std::map, std::vector>(in, source);
    } catch (const toml::exception& e) {
        throw ScenarioError(fmt::format("{}:{}: not valid TOML: {}", source, e.location().line(), toml_problem(e.what())));
    }
}

// `keys = "FILE"`: the fleet key file, relative to the scenario's folder (one given with --set:
// to the working directory). Only the path: provision/ reads the file.
void read_keys(const Reader& r, const Table& root, Scenario& s) {
    const Value* v = get(root, "keys");
    if (!v) return;
    const std::string path = r.string(root, "", "keys", "");
    if (path.empty()) r.fail(v, "keys", "an empty path");
    const bool in_file = v->location().file_name() == r.source_;
    s.keys = !in_file || std::filesystem::path(path).is_absolute()
                 ? path
                 : (std::filesystem::path(r.source_).parent_path() / path).lexically_normal().string();
}

// The top-level keys: name, seed and the limits (the tables are read by the functions below).
// [sweep] is the grid of ./alley sweep (docs/sweep.md, read by tools/sweep): one run ignores it.
void read_top_level(const Reader& r, const Table& root, const std::string& source, Scenario& s) {
    r.only(root, "", {"name", "seed", "time_limit_s", "slot_cap", "alley", "game", "sensors", "radio", "network",
                      "robot", "fault", "node", "attacker", "keys", "sweep"});
    r.table(root, "sweep");   // a table if present
    s.name = r.string(root, "", "name", source);
    read_keys(r, root, s);
    r.number(root, "", "seed", s.seed, 0, 9.0e15);
    r.number(root, "", "time_limit_s", s.time_limit_s, 1, 1e7);
    r.number(root, "", "slot_cap", s.slot_cap, 1, 1e6);
}

void read_alley(const Reader& r, const Table& root, Scenario& s) {
    auto t = r.table(root, "alley");
    if (!t) return;
    r.only(*t, "alley", {"cells", "cell_mm", "body_mm"});
    r.number(*t, "alley", "cells", s.cells, 2, 200);
    r.number(*t, "alley", "cell_mm", s.cell_mm, 100, 5000);
    r.number(*t, "alley", "body_mm", s.body_mm, 50, 5000);
    if (s.body_mm >= s.cell_mm) r.fail(get(*t, "body_mm"), "alley.body_mm", "a robot must be shorter than a cell");
}

void read_game(const Reader& r, const Table& root, Scenario& s) {
    auto t = r.table(root, "game");
    if (!t) return;
    r.only(*t, "game", {"k", "D", "tau", "w"});
    r.number(*t, "game", "k", s.k, 0, 1000);
    r.number(*t, "game", "D", s.sense_cells, 1, 10);
    r.number(*t, "game", "tau", s.tau, 0, 100000);
    r.number(*t, "game", "w", s.w, 1, 100000);
}

void read_sensors(const Reader& r, const Table& root, Scenario& s) {
    auto t = r.table(root, "sensors");
    if (!t) return;
    r.only(*t, "sensors", {"ir_noise_mv"});
    r.number(*t, "sensors", "ir_noise_mv", s.ir_noise_mv, 0, 1000);
}

void read_network(const Reader& r, const Table& root, Scenario& s) {
    auto t = r.table(root, "network");
    if (!t) return;
    r.only(*t, "network", {"channel", "pan_id", "beacon_id", "beacon_runner"});
    r.number(*t, "network", "channel", s.channel, 11, 26);
    r.number(*t, "network", "pan_id", s.pan_id, 0, 0xFFFE);
    r.number(*t, "network", "beacon_id", s.beacon_id, 1, 0xFFFD);
    s.beacon_runner = r.string(*t, "network", "beacon_runner", "simavr");
    if (s.beacon_runner != "simavr" && s.beacon_runner != "native")
        r.fail(get(*t, "beacon_runner"), "network.beacon_runner", "must be \"simavr\" or \"native\"");
}

void read_radio(const Reader& r, const Table& root, Scenario& s) {
    auto t = r.table(root, "radio");
    if (!t) return;
    r.only(*t, "radio", {"ideal", "path_loss_exponent", "reference_loss_db", "tx_power_dbm", "extra_loss"});
    r.boolean(*t, "radio", "ideal", s.radio.ideal);
    r.number(*t, "radio", "path_loss_exponent", s.radio.path_loss_exponent, 1.0, 6.0);
    r.number(*t, "radio", "reference_loss_db", s.radio.reference_loss_db, 0, 120);
    r.number(*t, "radio", "tx_power_dbm", s.radio.tx_power_dbm, -25, 0);  // the CC2420's range
    r.number(*t, "radio", "extra_loss", s.radio.extra_loss, 0, 1);
}

// The [[robot]] tables read so far: their nodes (for the lines of later errors), the ids
// taken and the next default queue order of each group.
struct RobotTables {
    std::vector<const Value*> nodes;
    std::set<uint16_t> ids;
    int next_order[2] = {0, 0};
};

// One [[robot]] table, robot[i]; its order defaults to the next free one of its group.
ScenarioRobot read_robot(const Reader& r, const Value& table, size_t i, RobotTables& seen) {
    const Table& t = table.as_table();
    const std::string where = fmt::format("robot[{}]", i);
    r.only(t, where, {"id", "group", "level", "order", "runner"});
    ScenarioRobot rb;
    if (!get(t, "id")) r.fail(&table, where + ".id", "missing");
    r.number(t, where, "id", rb.id, 1, 0xFFFD);
    if (!seen.ids.insert(rb.id).second) r.fail(get(t, "id"), where + ".id", fmt::format("id {} is used twice", rb.id));
    const std::string g = r.string(t, where, "group", "");
    if (g == "E") rb.group = game::Group::kEast;
    else if (g == "W") rb.group = game::Group::kWest;
    else r.fail(get(t, "group") ? get(t, "group") : &table, where + ".group", "must be \"E\" or \"W\"");
    rb.level = parse_level(r, get(t, "level"), where + ".level", r.string(t, where, "level", "NOCOMM"));
    rb.order = seen.next_order[int(rb.group)]++;
    r.number(t, where, "order", rb.order, 0, 10000);
    rb.runner = r.string(t, where, "runner", "simavr");
    if (rb.runner != "simavr" && rb.runner != "native")
        r.fail(get(t, "runner"), where + ".runner", "must be \"simavr\" or \"native\"");
    return rb;
}

RobotTables read_robots(const Reader& r, const Table& root, Scenario& s) {
    const Value* robots = get(root, "robot");
    if (!robots) r.fail(nullptr, "robot", "no robots: add [[robot]] tables");
    const bool tables = robots->is_array() && !robots->as_array().empty() &&
                        std::all_of(robots->as_array().begin(), robots->as_array().end(),
                                    [](const Value& e) { return e.is_table(); });
    if (!tables) r.fail(robots, "robot", "must be an array of tables ([[robot]])");
    RobotTables seen;
    const Array& arr = robots->as_array();
    for (size_t i = 0; i < arr.size(); ++i) {
        s.robots.push_back(read_robot(r, arr[i], i, seen));
        seen.nodes.push_back(&arr[i]);
    }
    return seen;
}

// Queue orders must be 0..n-1 within each group, each once.
void check_orders(const Reader& r, const Scenario& s, const std::vector<const Value*>& robot_nodes) {
    for (game::Group g : {game::Group::kEast, game::Group::kWest}) {
        std::set<int> orders;
        int n = 0;
        for (size_t i = 0; i < s.robots.size(); ++i) {
            const ScenarioRobot& rb = s.robots[i];
            if (rb.group != g) continue;
            ++n;
            const Value* order = get(robot_nodes[i]->as_table(), "order");
            const Value* at = order ? order : robot_nodes[i];
            if (!orders.insert(rb.order).second)
                r.fail(at, fmt::format("robot[{}].order", i),
                       fmt::format("two robots of group {} have order {}", game::group_letter(g), rb.order));
            if (rb.order >= int(std::count_if(s.robots.begin(), s.robots.end(),
                                              [&](const ScenarioRobot& o) { return o.group == g; })))
                r.fail(at, fmt::format("robot[{}].order", i),
                       fmt::format("group {} has fewer robots than order {} needs (orders run 0..n-1)",
                                   game::group_letter(g), rb.order));
        }
    }
}

// The [[fault]] tables (scenario/fault.hpp), each checked by parse_fault, its nodes against the
// scenario's.
struct FaultTable {
    const Reader* r;
    const Value* table;
    const Table* t;
    std::string where;
};

void fault_fail(const void* ctx, const FaultField*, const std::string& key, const std::string& what) {
    const auto* ft = static_cast<const FaultTable*>(ctx);
    const Value* v = get(*ft->t, key);
    ft->r->fail(v ? v : ft->table, ft->where + "." + key, what);   // a missing key: the table's line
}

void read_faults(const Reader& r, const Table& root, Scenario& s) {
    const Value* faults = get(root, "fault");
    if (!faults) return;
    if (!faults->is_array() || !std::all_of(faults->as_array().begin(), faults->as_array().end(),
                                            [](const Value& e) { return e.is_table(); }))
        r.fail(faults, "fault", "must be an array of tables ([[fault]])");
    std::vector<uint16_t> nodes{s.beacon_id}, robots;
    for (const auto& rb : s.robots) {
        nodes.push_back(rb.id);
        robots.push_back(rb.id);
    }
    const Array& arr = faults->as_array();
    for (size_t i = 0; i < arr.size(); ++i) {
        const Table& t = arr[i].as_table();
        const FaultTable ctx{&r, &arr[i], &t, fmt::format("fault[{}]", i)};
        std::vector<FaultField> fields;
        for (const auto& [k, v] : t) {
            FaultField f;
            f.key = k;
            f.line = int(v.location().line());
            if (v.is_integer() || v.is_floating()) {
                f.type = FaultField::Type::Number;
                f.number = v.is_integer() ? double(v.as_integer()) : v.as_floating();
            } else if (v.is_boolean()) {
                f.type = FaultField::Type::Bool;
                f.boolean = v.as_boolean();
            } else if (v.is_string()) {
                f.text = v.as_string().str;
            } else {
                r.fail(&v, ctx.where + "." + k, "must be a number, a boolean or a string");
            }
            fields.push_back(std::move(f));
        }
        Fault f = parse_fault(fields, &ctx, &fault_fail);
        f.origin = fmt::format("{}:{}: {}", s.source, arr[i].location().line(), ctx.where);
        const bool world = f.kind == FaultKind::Ir || f.kind == FaultKind::Wheel || f.kind == FaultKind::Bumper;
        for (const auto& [key, id] : {std::pair<const char*, int>{"node", f.node}, {"from", f.from}, {"to", f.to}}) {
            if (id < 0) continue;
            if (std::find(nodes.begin(), nodes.end(), uint16_t(id)) == nodes.end())
                r.fail(get(t, key), ctx.where + "." + key, fmt::format("no node has id {}", id));
            if (world && std::find(robots.begin(), robots.end(), uint16_t(id)) == robots.end())
                r.fail(get(t, key), ctx.where + "." + key,
                       fmt::format("node {} is not a robot (a {} fault acts on a robot's body)", id,
                                   fault_kind_name(f.kind)));
        }
        s.faults.push_back(std::move(f));
    }
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
    Value doc = parse_toml(text, source);
    for (const auto& o : overrides) apply_override(doc, o);
    const Table& root = doc.as_table();
    Reader r(source);
    r.overridden = !overrides.empty();
    Scenario s;
    s.source = source;
    read_top_level(r, root, source, s);
    read_alley(r, root, s);
    read_game(r, root, s);
    read_sensors(r, root, s);
    read_network(r, root, s);
    read_radio(r, root, s);
    const RobotTables robots = read_robots(r, root, s);
    if (robots.ids.count(s.beacon_id)) r.fail(get(root, "network"), "network.beacon_id", "collides with a robot id");
    check_orders(r, s, robots.nodes);
    if (int(s.robots.size()) > 2 * s.cells) r.fail(nullptr, "robot", "more robots than the alley can ever hold");
    read_faults(r, root, s);
    scenario_toml::read_node_tables(r, root, s);
    scenario_toml::read_attacker_tables(r, root, s);
    return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path);
    if (!in) throw ScenarioError(fmt::format("{}: cannot read the scenario file", path));
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scenario(ss.str(), path, overrides);
}

}  // namespace sim
