#pragma once
// What each node of a scenario finds in its EEPROM at power-on: the node block (id, group,
// role, radio, information level), for a robot the experiment block (the game, its run
// seed, the robot's place in it) and, when the fleet has a key file, the key block (the
// fleet key: every alley node the same). alley-sim boots its simulated nodes from these bytes and
// alley flash (through alley-eeprom fleet) writes the same bytes into real robots, so a
// flashed fleet plays the game the simulator played.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/experiment_config.hpp"
#include "core/key_store.hpp"
#include "core/node_config.hpp"
#include "scenario/scenario.hpp"

namespace sim {

// The beacon slot that is the game's slot 1: the beacon's first two slots let every robot
// that powered on with it hear a slot boundary first.
constexpr uint16_t kDefaultStartSlot = 2;

struct ProvisionOptions {
    uint64_t run = 0;                        // the run index: run seed = game::run_seed(seed, run)
    uint16_t start_slot = kDefaultStartSlot;
    std::optional<core::InfoLevel> level;    // every robot at this level instead of the scenario's
    // The fleet key for every node; unset: the scenario's key file (Scenario::keys), if any.
    std::optional<core::KeyStore> key;
    // With a key: the first counter every node's frame counter may use (its ring's first record,
    // core/frame_counter.hpp). alley flash gives one from the time, so that a node flashed again
    // (the EEPROM erased) resumes above every counter it sent before; unset: counting from 0.
    std::optional<uint32_t> counter_start;
};

// One node's EEPROM contents. Robots come in scenario order, then the assistance node.
struct NodeEeprom {
    uint16_t id = 0;
    core::Role role = core::Role::Robot;
    int robot = -1;                          // index in Scenario::robots; -1 for the assistance node
    core::NodeConfig node{};
    std::optional<core::ExperimentConfig> experiment;   // robots only
    std::optional<core::KeyStore> key;                   // the fleet key block (EEPROM 0x0300)
    std::optional<uint32_t> counter_start;               // a frame counter record (EEPROM 0x0320)

    // (EEPROM address, bytes) of each block, as the firmware's own encoders lay them out.
    std::vector<std::pair<uint16_t, std::vector<uint8_t>>> blocks() const;
};

// Throws ScenarioError (naming the scenario file and the robot) when the scenario does not
// fit the firmware: more robots than one game numbers, game parameters out of range; or
// naming the key file, line and key when Scenario::keys names a bad one.
std::vector<NodeEeprom> scenario_eeproms(const Scenario& sc, const ProvisionOptions& o);

}  // namespace sim
