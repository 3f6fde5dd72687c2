#pragma once
// The checked reading of a scenario's TOML tree, shared by the files of scenario/ (not a
// public interface): every value knows its file and line, and every failure is a
// ScenarioError "FILE:LINE: KEY: what" (or "FILE: KEY: what (a --set value)").
#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <toml.hpp>
#include <type_traits>
#include <vector>

#include "scenario/scenario.hpp"

namespace sim::scenario_toml {

// toml11 (Debian's libtoml11-dev): tables keep their keys sorted, every value knows its file and line.
using Value = toml::basic_value<toml::discard_comments, std::map, std::vector>;
using Table = Value::table_type;
using Array = Value::array_type;

inline const Value* get(const Table& t, const std::string& key) {
    const auto it = t.find(key);
    return it == t.end() ? nullptr : &it->second;
}

class Reader {
public:
    explicit Reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const Value* at, const std::string& key, const std::string& what) const {
        // A value given on the command line (--set) has no line in the file.
        const bool in_file = at && at->location().file_name() == source_;
        if (at && !in_file && overridden)
            throw ScenarioError(fmt::format("{}: {}: {} (a --set value)", source_, key, what));
        if (in_file) throw ScenarioError(fmt::format("{}:{}: {}: {}", source_, at->location().line(), key, what));
        throw ScenarioError(fmt::format("{}: {}: {}", source_, key, what));
    }

    // Rejects keys the format does not know (a typo must not pass silently).
    void only(const Table& t, const std::string& where, std::initializer_list<const char*> keys) const {
        const std::set<std::string> known(keys.begin(), keys.end());
        for (const auto& [k, v] : t)
            if (!known.count(k)) fail(&v, where.empty() ? k : fmt::format("{}.{}", where, k), "unknown key");
    }

    // A number in [lo, hi]: finite (TOML's nan and inf are refused), whole for an integer field.
    template <class T>
    void number(const Table& t, const std::string& where, const char* key, T& out, double lo, double hi) const {
        const Value* n = get(t, key);
        if (!n) return;
        const std::string name = where.empty() ? key : where + "." + key;
        double v = 0;
        if (n->is_integer()) v = double(n->as_integer());
        else if (n->is_floating()) v = n->as_floating();
        else fail(n, name, "must be a number");
        if (!std::isfinite(v)) fail(n, name, fmt::format("must be a finite number, not {}", v));
        if (std::is_integral<T>::value && std::trunc(v) != v) fail(n, name, "must be a whole number");
        if (v < lo || v > hi) fail(n, name, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
        out = T(v);
    }

    void boolean(const Table& t, const std::string& where, const char* key, bool& out) const {
        const Value* n = get(t, key);
        if (!n) return;
        if (n->is_boolean()) out = n->as_boolean();
        else fail(n, where + "." + key, "must be true or false");
    }

    std::string string(const Table& t, const std::string& where, const char* key, const std::string& dflt) const {
        const Value* n = get(t, key);
        if (!n) return dflt;
        if (n->is_string()) return n->as_string().str;
        fail(n, where.empty() ? key : where + "." + key, "must be a string");
    }

    const Table* table(const Table& t, const char* key) const {
        const Value* n = get(t, key);
        if (!n) return nullptr;
        if (n->is_table()) return &n->as_table();
        fail(n, key, "must be a table ([" + std::string(key) + "])");
    }

    std::string source_;
    bool overridden = false;   // --set values were applied
};

// The [[node]] tables (node_table.cpp), after the robots and the network are read.
void read_node_tables(const Reader& r, const Table& root, Scenario& s);
// The [[attacker]] tables (attacker_table.cpp), after the [[node]] tables.
void read_attacker_tables(const Reader& r, const Table& root, Scenario& s);

}  // namespace sim::scenario_toml
