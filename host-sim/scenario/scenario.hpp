#pragma once
// A simulated run described in a TOML file (scenarios/*.toml): the alley, the
// robots (group, queue order, information level, how each is simulated), per-node
// images, EEPROM and foreign nodes ([[node]]), the game constants, sensor noise, the radio medium, seed and limits. Every key
// is checked; a broken or inconsistent file is a ScenarioError naming the file,
// the line and the key. The format is documented in docs/scenarios.md.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "scenario/fault.hpp"
#include "scenario/node_table.hpp"

namespace sim {

class ScenarioError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ScenarioRobot {
    uint16_t id = 0;
    game::Group group = game::Group::kEast;
    core::InfoLevel level = core::InfoLevel::NoComm;
    int order = 0;                  // position in its group's queue, 0 = first to enter
    std::string runner = "simavr";  // "simavr" (the AVR ELF) or "native" (host build)
};

struct ScenarioRadio {
    bool ideal = true;               // no loss, no interference: every frame to every node
    double path_loss_exponent = 3.0;
    double reference_loss_db = 40.0; // at 1 m
    double tx_power_dbm = 0.0;
    double extra_loss = 0.0;         // probability a frame is lost on each link, on top of the physics
};

struct Scenario {
    std::string name;
    std::string source;              // file it came from
    uint64_t seed = 1;
    double time_limit_s = 600.0;
    int slot_cap = 2000;
    int cells = 20;
    double cell_mm = 450.0;
    double body_mm = 300.0;
    int k = 10;
    int sense_cells = 2;             // D
    int tau = -1, w = -1;            // -1: the contract's defaults 3L and 2L
    double ir_noise_mv = 0.0;
    uint8_t channel = core::kDefaultChannel;
    uint16_t pan_id = core::kDefaultPanId;
    uint16_t beacon_id = 254;
    std::string beacon_runner = "simavr";   // how the assistance node runs, as a robot's runner
    ScenarioRadio radio;
    std::vector<ScenarioRobot> robots;
    std::vector<Fault> faults;      // [[fault]] tables (scenario/fault.hpp), in file order
    std::vector<ScenarioNode> nodes;   // [[node]] tables (scenario/node_table.hpp), in file order
    std::string keys;               // the fleet key file (provision/key_file.hpp), relative to the scenario's folder; empty: none

    int tau_or_default() const { return tau >= 0 ? tau : 3 * cells; }
    int w_or_default() const { return w >= 0 ? w : 2 * cells; }
};

// `overrides`: KEY=VALUE assignments applied to the file before it is checked (alley-sim
// --set, ./alley sweep --set): game.k=5, radio.ideal=false, robot.*.runner=native.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(const std::string& toml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {});

}  // namespace sim
