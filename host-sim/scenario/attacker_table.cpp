#include "scenario/attacker_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "scenario/toml_reader.hpp"

namespace sim {

const char* attack_kind_name(AttackKind k) {
    switch (k) {
        case AttackKind::Forge: return "forge";
        case AttackKind::Replay: return "replay";
        case AttackKind::Modify: return "modify";
        case AttackKind::Jam: return "jam";
    }
    return "?";
}

namespace scenario_toml {

namespace {

constexpr double kMaxTime = 1e7;   // as a scenario's time_limit_s

const char* const kSlotFields[] = {"slot", "elapsed_us", "comm_ms", "move_ms", "flags"};
const char* const kStateFields[] = {"id", "group", "vehicle", "x", "t_e", "decision", "slot"};

// One of `options` (a string), or `dflt` when absent.
std::string choice(const Reader& r, const Table& t, const std::string& where, const char* key, const std::string& dflt,
                   std::initializer_list<const char*> options) {
    std::string v = r.string(t, where, key, dflt);
    std::string list;
    for (const char* o : options) {
        if (v == o) return v;
        list += (list.empty() ? "\"" : ", \"") + std::string(o) + "\"";
    }
    r.fail(get(t, key), where + "." + key, fmt::format("'{}' is not one of {}", v, list));
}

void read_common(const Reader& r, const Table& t, const std::string& where, ScenarioAttacker& a) {
    if (const Value* v = get(t, "position")) {
        if (!v->is_array() || v->as_array().size() != 2 ||
            !std::all_of(v->as_array().begin(), v->as_array().end(),
                         [](const Value& e) { return e.is_integer() || e.is_floating(); }))
            r.fail(v, where + ".position", "must be [x, y] in metres");
        double xy[2];
        for (size_t i = 0; i < 2; ++i) {
            const Value& e = v->as_array()[i];
            xy[i] = e.is_integer() ? double(e.as_integer()) : e.as_floating();
            if (!std::isfinite(xy[i]) || std::fabs(xy[i]) > 1e6)
                r.fail(v, where + ".position", fmt::format("{} is not a finite number of metres in [-1e6, 1e6]", xy[i]));
        }
        a.has_position = true;
        a.x_m = xy[0];
        a.y_m = xy[1];
    }
    r.number(t, where, "power_dbm", a.power_dbm, -25, 30);   // above 0 dBm: an amplifier
    r.number(t, where, "channel", a.channel, 11, 26);
    r.number(t, where, "at", a.at, 0, kMaxTime);
    r.number(t, where, "for", a.duration, 1e-6, kMaxTime);
    r.number(t, where, "count", a.count, 1, 1e9);
    r.boolean(t, where, "bad_fcs", a.bad_fcs);
}

void read_filter(const Reader& r, const Table& t, const std::string& where, ScenarioAttacker& a) {
    r.number(t, where, "from", a.from, 1, 0xFFFD);
    a.type = choice(r, t, where, "type", "any", {"slot", "state", "probe", "any"});
}

void read_forge(const Reader& r, const Table& t, const std::string& where, ScenarioAttacker& a) {
    a.message = choice(r, t, where, "message", "slot", {"slot", "state"});
    r.number(t, where, "origin", a.origin, 1, 0xFFFD);
    r.number(t, where, "src", a.src, 1, 0xFFFD);
    r.number(t, where, "seq", a.seq, 0, 255);
    r.number(t, where, "seq_ahead", a.seq_ahead, 0, 255);
    if (get(t, "seq") && get(t, "seq_ahead")) r.fail(get(t, "seq_ahead"), where + ".seq_ahead", "not with seq (a fixed number)");
    r.number(t, where, "epoch", a.epoch, 0, 255);
    r.number(t, where, "hops", a.hops, 0, 255);
    r.number(t, where, "every", a.every, 1e-3, kMaxTime);
    const bool slot = a.message == "slot";
    for (const char* k : slot ? std::vector<const char*>(std::begin(kSlotFields), std::end(kSlotFields))
                              : std::vector<const char*>(std::begin(kStateFields), std::end(kStateFields))) {
        double v = 0;
        if (!get(t, k)) continue;
        const bool wide = std::string(k) == "elapsed_us";
        r.number(t, where, k, v, -128, wide ? 4294967295.0 : 65535);
        a.body[k] = v;
    }
}

ScenarioAttacker read_attacker(const Reader& r, const Value& table, size_t i) {
    const Table& t = table.as_table();
    const std::string where = fmt::format("attacker[{}]", i);
    if (!get(t, "kind")) r.fail(&table, where + ".kind", "missing (one of \"forge\", \"replay\", \"modify\", \"jam\")");
    ScenarioAttacker a;
    const std::string kind = choice(r, t, where, "kind", "", {"forge", "replay", "modify", "jam"});
    const std::initializer_list<const char*> common = {"kind", "position", "power_dbm", "channel", "at", "for", "count",
                                                       "bad_fcs"};
    std::vector<const char*> keys(common);
    if (kind == "forge") {
        a.kind = AttackKind::Forge;
        keys.insert(keys.end(), {"message", "origin", "src", "seq", "seq_ahead", "epoch", "hops", "every"});
        const std::string m = r.string(t, where, "message", "slot");
        if (m == "state") keys.insert(keys.end(), std::begin(kStateFields), std::end(kStateFields));
        else keys.insert(keys.end(), std::begin(kSlotFields), std::end(kSlotFields));
    } else if (kind == "replay") {
        a.kind = AttackKind::Replay;
        keys.insert(keys.end(), {"from", "type", "delay"});
    } else if (kind == "modify") {
        a.kind = AttackKind::Modify;
        keys.insert(keys.end(), {"from", "type", "offset", "xor", "value", "jam", "delay"});
    } else {
        a.kind = AttackKind::Jam;
        keys.insert(keys.end(), {"mode", "from", "type"});
    }
    for (const auto& entry : t) {
        const std::string& k = entry.first;
        if (std::find_if(keys.begin(), keys.end(), [&](const char* x) { return k == x; }) == keys.end())
            r.fail(&entry.second, fmt::format("{}.{}", where, k), fmt::format("unknown key for kind = \"{}\"", kind));
    }
    read_common(r, t, where, a);
    if (a.kind == AttackKind::Forge) read_forge(r, t, where, a);
    if (a.kind != AttackKind::Forge) read_filter(r, t, where, a);
    if (a.kind == AttackKind::Replay || a.kind == AttackKind::Modify) r.number(t, where, "delay", a.delay, 0, kMaxTime);
    if (a.kind == AttackKind::Replay && a.delay < 0) a.delay = 0.001;
    if (a.kind == AttackKind::Modify) {
        if (!get(t, "offset")) r.fail(&table, where + ".offset", "missing (the MPDU byte to change, 0 = the first FCF byte)");
        r.number(t, where, "offset", a.offset, 0, 124);
        r.number(t, where, "xor", a.xor_mask, 1, 255);
        r.number(t, where, "value", a.value, 0, 255);
        r.boolean(t, where, "jam", a.jam);
        if ((a.xor_mask < 0) == (a.value < 0)) r.fail(&table, where + ".xor", "give one of xor and value");
    }
    if (a.kind == AttackKind::Jam) {
        a.mode = choice(r, t, where, "mode", "constant", {"constant", "reactive"});
        if (a.mode == "constant")
            for (const char* k : {"from", "type"})
                if (get(t, k)) r.fail(get(t, k), where + "." + k, "belongs to mode = \"reactive\"");
    }
    a.origin_at = fmt::format("{}:{}: {}", r.source_, table.location().line(), where);
    return a;
}

}  // namespace

void read_attacker_tables(const Reader& r, const Table& root, Scenario& s) {
    const Value* list = get(root, "attacker");
    if (!list) return;
    if (!list->is_array() || !std::all_of(list->as_array().begin(), list->as_array().end(),
                                          [](const Value& e) { return e.is_table(); }))
        r.fail(list, "attacker", "must be an array of tables ([[attacker]])");
    std::vector<uint16_t> nodes{s.beacon_id};
    for (const auto& rb : s.robots) nodes.push_back(rb.id);
    for (const auto& n : s.nodes) nodes.push_back(n.id);
    const Array& arr = list->as_array();
    for (size_t i = 0; i < arr.size(); ++i) {
        ScenarioAttacker a = read_attacker(r, arr[i], i);
        const Table& t = arr[i].as_table();
        if (a.kind != AttackKind::Forge && a.from >= 0 && std::find(nodes.begin(), nodes.end(), uint16_t(a.from)) == nodes.end())
            r.fail(get(t, "from"), fmt::format("attacker[{}].from", i), fmt::format("no node has id {}", a.from));
        s.attackers.push_back(std::move(a));
    }
}

}  // namespace scenario_toml

}  // namespace sim
