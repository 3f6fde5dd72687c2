#include "roster.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <optional>

#include "eeprom_image.hpp"

namespace eeprom {

namespace {

const std::vector<std::string> kColumns = {"id", "port", "label", "group", "level", "role"};

std::string trim(const std::string& s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// One CSV line into fields (RFC 4180 quoting within the line); nullopt on a broken quote.
std::optional<std::vector<std::string>> split_csv(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false, was_quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
            else if (c == '"') quoted = false;
            else cur += c;
        } else if (c == '"' && trim(cur).empty()) {
            quoted = was_quoted = true;
            cur.clear();
        } else if (c == ',') {
            out.push_back(was_quoted ? cur : trim(cur));
            cur.clear();
            was_quoted = false;
        } else {
            if (was_quoted && !std::isspace(static_cast<unsigned char>(c))) return std::nullopt;
            cur += c;
        }
    }
    if (quoted) return std::nullopt;
    out.push_back(was_quoted ? cur : trim(cur));
    return out;
}

struct Row {
    int line;
    std::map<std::string, std::string> cells;
};

struct Table {
    std::vector<std::string> header;
    std::vector<Row> rows;
};

Table read_table(const std::string& text, const std::string& src, std::vector<std::string>& errors) {
    Table t;
    int line_no = 0;
    int header_line = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
        size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) nl = text.size();
        std::string line = text.substr(pos, nl - pos);
        pos = nl + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string t_line = trim(line);
        if (t_line.empty() || t_line[0] == '#') continue;
        const auto fields = split_csv(line);
        if (!fields) {
            errors.push_back(fmt::format("{}:{}: a double quote is not closed", src, line_no));
            continue;
        }
        if (t.header.empty()) {
            header_line = line_no;
            for (const std::string& f : *fields) {
                const std::string col = trim(f);
                if (std::find(kColumns.begin(), kColumns.end(), col) == kColumns.end())
                    errors.push_back(fmt::format("{}:{}: unknown column '{}' (the columns are id, port, label, "
                                                 "group, level, role)", src, line_no, col));
                else if (std::find(t.header.begin(), t.header.end(), col) != t.header.end())
                    errors.push_back(fmt::format("{}:{}: column '{}' appears twice", src, line_no, col));
                t.header.push_back(col);
            }
            if (std::find(t.header.begin(), t.header.end(), "id") == t.header.end())
                errors.push_back(fmt::format("{}:{}: the header has no 'id' column", src, line_no));
            continue;
        }
        if (fields->size() != t.header.size()) {
            errors.push_back(fmt::format("{}:{}: {} fields, but the header (line {}) names {} columns", src, line_no,
                                         fields->size(), header_line, t.header.size()));
            continue;
        }
        Row r{line_no, {}};
        for (size_t i = 0; i < fields->size(); ++i) r.cells[t.header[i]] = (*fields)[i];
        t.rows.push_back(r);
    }
    if (t.header.empty()) errors.push_back(fmt::format("{}: no header line (e.g. 'id,port,label')", src));
    return t;
}

const sim::NodeEeprom* node_of(const std::vector<sim::NodeEeprom>& nodes, long id) {
    for (const auto& n : nodes)
        if (n.id == id) return &n;
    return nullptr;
}

std::string node_ids(const std::vector<sim::NodeEeprom>& nodes) {
    std::string robots, beacon;
    for (const auto& n : nodes) {
        if (n.role != core::Role::Robot) beacon = std::to_string(n.id);
        else robots += (robots.empty() ? "" : ", ") + std::to_string(n.id);
    }
    return fmt::format("robots {}; assistance node {}", robots, beacon);
}

// The checks of one row against the scenario; appends to `errors`.
void check_row(const Row& r, const std::string& src, const sim::NodeEeprom& n, std::vector<std::string>& errors) {
    const auto where = [&](const std::string& col) { return fmt::format("{}:{}: column '{}'", src, r.line, col); };
    const auto cell = [&](const std::string& col) -> std::string {
        auto it = r.cells.find(col);
        return it == r.cells.end() ? "" : it->second;
    };
    const std::string role = upper(cell("role"));
    const bool is_robot = n.role == core::Role::Robot;
    if (!role.empty() && role != "ROBOT" && role != "BEACON" && role != "ASSISTANCE")
        errors.push_back(fmt::format("{}: '{}' is not a role (robot, beacon)", where("role"), cell("role")));
    else if (!role.empty() && (role == "ROBOT") != is_robot)
        errors.push_back(fmt::format("{}: node {} is {} in the scenario, not {}", where("role"), n.id,
                                     is_robot ? "a robot" : "the assistance node (beacon)", cell("role")));
    if (!is_robot) {
        if (!cell("group").empty() || !cell("level").empty())
            errors.push_back(fmt::format("{}:{}: the assistance node {} has no group or level", src, r.line, n.id));
        return;
    }
    const std::string group = upper(cell("group"));
    const char want_group = game::group_letter(n.node.group);
    if (!group.empty() && !(group == std::string(1, want_group) || group == (want_group == 'E' ? "EAST" : "WEST")))
        errors.push_back(fmt::format("{}: robot {} is in group {} in the scenario, the roster says '{}'",
                                     where("group"), n.id, want_group, cell("group")));
    const std::string level = upper(cell("level"));
    if (!level.empty() && level != core::level_name(n.node.level).p)
        errors.push_back(fmt::format("{}: robot {} plays at level {} in the scenario, the roster says '{}'",
                                     where("level"), n.id, core::level_name(n.node.level).p, cell("level")));
}

}  // namespace

std::vector<RosterEntry> parse_roster(const std::string& text, const std::string& src, const sim::Scenario& sc,
                                      const std::vector<sim::NodeEeprom>& nodes) {
    std::vector<std::string> errors;
    const Table t = read_table(text, src, errors);
    std::map<uint16_t, RosterEntry> by_id;
    std::map<std::string, std::pair<int, uint16_t>> labels;   // label -> (line, id)
    for (const Row& r : t.rows) {
        const std::string id_text = r.cells.count("id") ? r.cells.at("id") : "";
        char* end = nullptr;
        const long id = id_text.empty() ? -1 : std::strtol(id_text.c_str(), &end, 10);
        if (id_text.empty() || *end != '\0' || id < 0 || id > 0xFFFF) {
            errors.push_back(fmt::format("{}:{}: column 'id': '{}' is not a node id", src, r.line, id_text));
            continue;
        }
        const sim::NodeEeprom* n = node_of(nodes, id);
        const bool reserved = id == 0 || id == 254 || id == 255;
        if (reserved && (!n || n->role == core::Role::Robot)) {
            errors.push_back(fmt::format("{}:{}: column 'id': {} is reserved (0, 254 and 255 are never robots)", src,
                                         r.line, id));
            continue;
        }
        if (!n) {
            errors.push_back(fmt::format("{}:{}: column 'id': {} is not a node of scenario '{}' ({})", src, r.line,
                                         id, sc.name, node_ids(nodes)));
            continue;
        }
        if (by_id.count(uint16_t(id))) {
            errors.push_back(fmt::format("{}:{}: column 'id': node {} is listed twice (lines {} and {})", src, r.line,
                                         id, by_id[uint16_t(id)].line, r.line));
            continue;
        }
        check_row(r, src, *n, errors);
        RosterEntry e;
        e.id = uint16_t(id);
        e.line = r.line;
        if (r.cells.count("port")) e.port = r.cells.at("port");
        if (r.cells.count("label")) e.label = r.cells.at("label");
        if (!e.label.empty() && labels.count(e.label))
            errors.push_back(fmt::format("{}:{}: column 'label': '{}' is already node {}'s label (line {})", src,
                                         r.line, e.label, labels[e.label].second, labels[e.label].first));
        else if (!e.label.empty())
            labels[e.label] = {r.line, e.id};
        by_id[e.id] = e;
    }
    std::vector<RosterEntry> out;
    for (const auto& n : nodes) {
        auto it = by_id.find(n.id);
        if (it != by_id.end()) out.push_back(it->second);
        else if (!t.header.empty())
            errors.push_back(n.role == core::Role::Robot
                                 ? fmt::format("{}: scenario robot {} (group {}) is not in the roster", src, n.id,
                                               game::group_letter(n.node.group))
                                 : fmt::format("{}: the scenario's assistance node {} is not in the roster", src, n.id));
    }
    if (!errors.empty()) {
        std::string all;
        for (const auto& e : errors) all += (all.empty() ? "" : "\n") + e;
        throw InputError(all);
    }
    return out;
}

std::vector<RosterEntry> read_roster(const std::string& path, const sim::Scenario& sc,
                                     const std::vector<sim::NodeEeprom>& nodes) {
    constexpr size_t kMaxRosterBytes = 1 << 20;
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(fmt::format("cannot open roster '{}'", path));
    std::string text(kMaxRosterBytes + 1, '\0');
    f.read(text.data(), std::streamsize(text.size()));
    text.resize(size_t(f.gcount()));
    if (text.size() > kMaxRosterBytes) throw InputError(fmt::format("roster '{}' is larger than 1 MiB", path));
    return parse_roster(text, path, sc, nodes);
}

}  // namespace eeprom
