#include "provision/key_file.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "scenario/toml_reader.hpp"

namespace sim {

namespace {

using scenario_toml::Reader;
using scenario_toml::Table;
using scenario_toml::Value;

// A key file is plain ASCII (and toml11 must not see malformed UTF-8): the line of the first
// byte that is not, or 0.
int first_non_ascii_line(const std::string& t) {
    int line = 1;
    for (char c : t) {
        if (c == '\n') ++line;
        const auto b = static_cast<unsigned char>(c);
        if (b >= 0x80 || (b < 0x20 && c != '\n' && c != '\r' && c != '\t')) return line;
    }
    return 0;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// The key's 32 hex digits into `out`; the message never quotes them.
void read_key(const Reader& r, const Table& fleet, uint8_t (&out)[core::kKeyLength]) {
    const Value* v = scenario_toml::get(fleet, "key");
    if (!v) r.fail(nullptr, "fleet.key", "missing: 32 hex digits (the 16-byte AES key)");
    if (!v->is_string()) r.fail(v, "fleet.key", "must be a string of 32 hex digits");
    const std::string& s = v->as_string().str;
    if (s.size() != size_t(2) * core::kKeyLength)
        r.fail(v, "fleet.key", fmt::format("must be 32 hex digits (16 bytes), not {} characters", s.size()));
    bool zero = true;
    for (uint8_t i = 0; i < core::kKeyLength; ++i) {
        const int hi = hex_digit(s[size_t(2) * i]), lo = hex_digit(s[size_t(2) * i + 1]);
        if (hi < 0 || lo < 0)
            r.fail(v, "fleet.key", fmt::format("character {} is not a hex digit", hi < 0 ? 2 * i + 1 : 2 * i + 2));
        out[i] = uint8_t(hi << 4 | lo);
        zero = zero && out[i] == 0;
    }
    if (zero) r.fail(v, "fleet.key", "is all zero: not a key");
}

}  // namespace

FleetKey parse_key_file(const std::string& text, const std::string& source) {
    if (const int bad = first_non_ascii_line(text))
        throw ScenarioError(fmt::format("{}:{}: not a key file: a byte that is not printable ASCII", source, bad));
    Value doc;
    try {
        std::istringstream in(text);
        doc = toml::parse<toml::discard_comments, std::map, std::vector>(in, source);
    } catch (const toml::exception& e) {   // its text quotes the line, which may hold the key
        throw ScenarioError(fmt::format("{}:{}: not valid TOML", source, e.location().line()));
    }
    const Reader r(source);
    const Table& root = doc.as_table();
    r.only(root, "", {"fleet"});
    const Table* fleet = r.table(root, "fleet");
    if (!fleet) r.fail(nullptr, "fleet", "missing: the [fleet] table with key, key_index and level");
    r.only(*fleet, "fleet", {"key", "key_index", "level", "demo"});
    FleetKey k;
    k.source = source;
    read_key(r, *fleet, k.store.key);
    int index = 1, level = 5;
    r.number(*fleet, "fleet", "key_index", index, 1, 255);
    r.number(*fleet, "fleet", "level", level, 1, 7);
    if (!core::key_level_valid(uint8_t(level)))
        r.fail(scenario_toml::get(*fleet, "level"), "fleet.level",
               "4 is ENC without a MIC (nothing authenticated): use 1, 2, 3 (MIC-32/64/128) or 5, 6, 7 (ENC-MIC)");
    r.boolean(*fleet, "fleet", "demo", k.demo);
    k.store.key_index = uint8_t(index);
    k.store.level = uint8_t(level);
    return k;
}

FleetKey load_key_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(fmt::format("{}: cannot read the key file", path));
    std::string text;
    char buf[4096];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        text.append(buf, size_t(in.gcount()));
        if (text.size() > size_t(64) * 1024) throw ScenarioError(fmt::format("{}: not a key file: larger than 64 KiB", path));
    }
    return parse_key_file(text, path);
}

bool key_file_readable_by_others(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH)) != 0;
}

}  // namespace sim
