#pragma once
// alley-sim's command line: every option, its default and its help text, in one place.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "fleet/simulation.hpp"
#include "radio/medium.hpp"

namespace cli {

struct SimOptions {
    // Plain nodes (no scenario): how many, what they boot, for how long.
    unsigned nodes = 3;
    double duration = 10.0;
    uint64_t seed = 1;
    std::string out_dir;
    std::string robot_elf, beacon_elf;
    bool with_beacon = false;
    uint32_t quantum_us = 1000;
    double boot_jitter_ms = 50.0;
    std::vector<uint16_t> corrupt, blank;
    std::vector<std::string> uart_args;
    bool quiet = false, speed = false;
    bool check_only = false;   // --check: read and check the scenario and the options, run nothing
    std::string level_name = "NOCOMM";
    unsigned channel = core::kDefaultChannel;
    bool native = false;
    // Single nodes: another image, a whole EEPROM (ID=FILE each), and the EEPROM every node boots with.
    std::vector<std::string> image_args, eeprom_args, mcu_args, frequency_args;
    sim::NodeOverrides overrides;   // the four above by node id (parse_node_overrides)
    std::string dump_eeprom_dir;
    // A scenario.
    std::string scenario_path;
    std::vector<std::string> scenario_sets;
    std::vector<std::string> fault_args;   // --fault KEY=VALUE,... (scenario/fault.hpp)
    std::string keys_path;                 // --keys FILE: the fleet key file (provision/key_file.hpp)
    int alley_copies = 1;
    uint32_t run_index = 0;
    // Attaching to one node (docs/debugging.md): its UART on a pty, gdb, VCD pin traces.
    std::vector<std::string> pty_args;
    bool realtime = false;
    std::string gdb_arg, vcd_path;
    uint16_t vcd_node = 1;
    std::vector<std::string> vcd_pins;
    // Radio: a CC2420 model per node on a shared medium.
    std::string radio_layout = "none";
    double spacing = 30.0, extra_loss = 0.0;
    bool extra_loss_given = false;   // a scenario run: --extra-loss replaces radio.extra_loss
    std::string pcap_path;
    bool pcap_tap = false;           // the capture as LINKTYPE 283: channel, RSS and LQI per frame
    std::vector<std::string> link_loss_args;
    sim::MediumParams medium_params;
};

// Declares every option on `cli`, bound to `o`; `firmware_dir` holds the default images.
void add_sim_options(CLI::App& cli, SimOptions& o, const std::string& firmware_dir);

// Fills o.overrides from --image, --eeprom, --mcu and --frequency; throws CLI::ValidationError
// for a value that is not ID=VALUE (--frequency: a whole number of Hz) or an id given twice.
void parse_node_overrides(SimOptions& o);

// A --gdb value: ID:PORT (the gdb server on loopback) or ID:ADDR:PORT (on IPv4 address ADDR;
// 0.0.0.0 = every interface). PORT 0: a free port.
struct GdbTarget {
    uint16_t id = 0;
    std::string address = "127.0.0.1";
    int port = 0;
};

// Parses a --gdb value into `out`; returns what is wrong with it, or "" if nothing.
std::string parse_gdb_target(const std::string& arg, GdbTarget& out);

}  // namespace cli
