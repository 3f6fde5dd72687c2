#include "fleet.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include <unistd.h>

#include "eeprom_fields.hpp"
#include "eeprom_image.hpp"
#include "game/run_seed.hpp"

namespace eeprom {

namespace fs = std::filesystem;

Fleet plan_fleet(const std::string& scenario_path, const std::string& roster_path, const sim::ProvisionOptions& o) {
    Fleet f;
    f.scenario = sim::load_scenario(scenario_path);
    f.options = o;
    f.roster_path = roster_path;
    const std::vector<sim::NodeEeprom> nodes = sim::scenario_eeproms(f.scenario, o);
    std::vector<RosterEntry> roster;
    if (!roster_path.empty()) roster = read_roster(roster_path, f.scenario, nodes);
    for (size_t i = 0; i < nodes.size(); ++i) {
        FleetNode n;
        n.eeprom = nodes[i];
        if (!roster.empty()) n.roster = roster[i];   // read_roster returns one entry per node, in node order
        n.eeprom_file = fmt::format("node-{}.eeprom.hex", nodes[i].id);
        f.nodes.push_back(n);
    }
    return f;
}

nlohmann::json to_json(const Fleet& f) {
    const sim::Scenario& sc = f.scenario;
    nlohmann::json j;
    j["scenario"] = {{"name", sc.name}, {"file", sc.source}, {"seed", sc.seed}, {"run", f.options.run},
                     {"run_seed", game::run_seed(sc.seed, f.options.run)}, {"start_slot", f.options.start_slot}};
    j["roster"] = f.roster_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.roster_path);
    j["security"] = !f.nodes.empty() && f.nodes.front().eeprom.key ? "on" : "off";
    j["nodes"] = nlohmann::json::array();
    for (const FleetNode& n : f.nodes) {
        const bool robot = n.eeprom.role == core::Role::Robot;
        nlohmann::json node = {{"id", n.eeprom.id}, {"role", robot ? "robot" : "beacon"},
                               {"image", robot ? "robot" : "beacon"}, {"eeprom", n.eeprom_file}};
        if (robot) {
            const sim::ScenarioRobot& r = sc.robots[size_t(n.eeprom.robot)];
            node["group"] = std::string(1, game::group_letter(r.group));
            node["order"] = r.order;
            node["game_index"] = n.eeprom.experiment->game_index;
            node["level"] = core::level_name(n.eeprom.node.level).p;
        }
        if (n.roster) {
            node["port"] = n.roster->port;
            node["label"] = n.roster->label;
            node["roster_line"] = n.roster->line;
        }
        node["blocks"] = to_json(decode_image(blocks_image(n.eeprom.blocks())));
        j["nodes"].push_back(node);
    }
    return j;
}

namespace {

// `secret`: the owner's only (an EEPROM image with the fleet key), before any byte is in it.
void write_file(const fs::path& p, const std::string& text, bool secret = false) {
    std::ofstream out(p, std::ios::binary);
    std::error_code ec;
    if (secret) fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace, ec);
    if (ec) throw InputError(fmt::format("cannot make '{}' readable by its owner only", p.string()));
    if (!out || !out.write(text.data(), std::streamsize(text.size())) || !out.flush())
        throw InputError(fmt::format("cannot write '{}'", p.string()));
}

}  // namespace

void write_fleet_dir(const Fleet& f, const std::string& dir) {
    std::error_code ec;
    const fs::path target(dir);
    if (fs::exists(target, ec)) {
        if (!fs::is_directory(target, ec)) throw InputError(fmt::format("'{}' exists and is not a directory", dir));
        if (!fs::is_empty(target, ec) && !fs::exists(target / "fleet.json", ec))
            throw InputError(fmt::format("'{}' is not empty and holds no fleet.json: refusing to replace it", dir));
    }
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    const fs::path tmp = parent / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid());
    fs::remove_all(tmp, ec);
    if (!fs::create_directory(tmp, ec)) throw InputError(fmt::format("cannot create '{}': {}", tmp.string(), ec.message()));
    try {
        for (const FleetNode& n : f.nodes)
            write_file(tmp / n.eeprom_file, ihex::format(blocks_image(n.eeprom.blocks())), n.eeprom.key.has_value());
        write_file(tmp / "fleet.json", to_json(f).dump(2) + "\n");
    } catch (...) {
        fs::remove_all(tmp, ec);
        throw;
    }
    fs::remove_all(target, ec);
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove_all(tmp, ec);
        throw InputError(fmt::format("cannot move the fleet into '{}'", dir));
    }
}

}  // namespace eeprom
