#pragma once
// One scenario end to end on the real firmware: the robots (the AVR ELF under simavr, or the
// same firmware built for the host HAL: each robot's `runner`, mixed fleets allowed) in the
// physical alley (world/alley_world, bound per quantum), the assistance node, the radio
// (CC2420 models on one medium; "ideal": every node in range, nothing lost). Writes to one
// directory: summary.json and summary.txt (per robot: escape time in slots, collisions,
// messages sent and heard, CPU awake and radio-on fractions), trace.csv in the model
// runner's trace format (docs/trace-format.md), radio.pcap, uart.log and node-ID.log, and the
// space-time diagrams space-time.svg (from trace.csv) and positions.svg (bodies in mm; space_time.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "fleet/simulation.hpp"
#include "report/summary.hpp"
#include "provision/node_eeprom.hpp"
#include "scenario/scenario.hpp"

namespace sim {

struct AlleyRunOptions {
    std::string out_dir;                      // empty: no files
    std::string robot_elf, beacon_elf;
    uint32_t run = 0;                         // the model's run index: run seed = splitmix64(seed + run)
    std::optional<core::InfoLevel> level;     // overrides every robot's level
    double duration_s = -1;                   // < 0: the scenario's time limit
    uint16_t start_slot = kDefaultStartSlot;  // the beacon slot that is the game's slot 1
    uint32_t quantum_us = 160;
    bool print_lines = false;                 // every UART line on stdout
    bool progress = true;                     // progress on stderr
    std::vector<uint16_t> blank_eeprom;       // these robots get erased EEPROM (unconfigured)
    std::string runner;                       // "simavr" or "native" for every node; empty: as the scenario says
    NodeOverrides overrides;                  // by node id: another image, a whole EEPROM (replaces both blocks)
    std::string dump_eeprom_dir;              // non-empty: each node's EEPROM at boot as DIR/node-ID.eeprom.hex
    bool pcap_tap = false;                    // radio.pcap as LINKTYPE 283 (channel, RSS, LQI per frame)
    // As alley-sim's plain nodes have them (--uart, --corrupt-eeprom, --extra-loss, --link-loss):
    struct UartInput {
        uint16_t id;
        double at_s;
        std::string bytes;
    };
    std::vector<UartInput> uart_input;        // typed into node id's console at at_s
    std::vector<uint16_t> corrupt_eeprom;     // these nodes' configuration block has a byte flipped
    double extra_loss = -1;                   // >= 0: a frame's loss on every link (replaces radio.extra_loss)
    struct LinkLoss {
        uint16_t from, to;
        double p;
    };
    std::vector<LinkLoss> link_loss;          // by node id: the loss on one directed link
};

// The scenario's faults ([[fault]], scenario/fault.hpp) are applied by a fault schedule
// (host-sim/faults/); summary.json lists those that began. Throws SimError / ScenarioError on a bad set-up.
AlleyRunResult run_alley(const Scenario& sc, const AlleyRunOptions& o);

// Several alleys side by side in one simulation: one process, one timeline, one radio medium;
// each scenario its own robots, assistance node and world (for fleets beyond the game's 32
// vehicles, and to show that nodes in one process share no state). Node ids must differ across
// the alleys and their channels should (alleys on one channel hear each other's frames). With
// out_dir, alley K writes into out_dir/alley-K (one alley: into out_dir); uart.log and
// radio.pcap are shared. Runs until every alley is done or the longest time limit.
std::vector<AlleyRunResult> run_alleys(const std::vector<Scenario>& alleys, const AlleyRunOptions& o);

// `n` copies of a scenario for run_alleys: copy k (0 = the scenario itself) has its node ids
// (robots and the assistance node) + 1000 k (+ 500 k for more than 65 copies), seed + k, name
// "NAME#k" and the k-th radio channel after the scenario's (of 11-26, in turn): no two of up to
// 16 copies share a channel; beyond, copies on one channel are 16 km apart (alleys stand 1 km
// apart), far below every receiver's sensitivity.
constexpr int kMaxAlleys = 100;
std::vector<Scenario> side_by_side(const Scenario& sc, int n);

}  // namespace sim
