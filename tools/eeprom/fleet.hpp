#pragma once
// A scenario's fleet as alley flash writes it: per node its roster entry, its image (the
// robot's or the assistance node's) and its EEPROM (provision/: the bytes alley-sim boots
// the same node from), and fleet.json describing all of it.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "provision/node_eeprom.hpp"
#include "roster.hpp"
#include "scenario/scenario.hpp"

namespace eeprom {

struct FleetNode {
    sim::NodeEeprom eeprom;
    std::optional<RosterEntry> roster;
    std::string eeprom_file;   // "node-ID.eeprom.hex"
};

struct Fleet {
    sim::Scenario scenario;
    sim::ProvisionOptions options;
    std::string roster_path;   // empty: every node of the scenario, no roster
    std::vector<FleetNode> nodes;
};

// Loads and checks everything; throws InputError or sim::ScenarioError.
Fleet plan_fleet(const std::string& scenario_path, const std::string& roster_path, const sim::ProvisionOptions& o);

nlohmann::json to_json(const Fleet& f);

// Writes DIR/node-ID.eeprom.hex for each node and DIR/fleet.json, all or nothing: into a
// temporary directory first, which then replaces DIR. DIR must be absent, empty or an earlier
// fleet directory (one holding fleet.json). Throws InputError.
void write_fleet_dir(const Fleet& f, const std::string& dir);

}  // namespace eeprom
