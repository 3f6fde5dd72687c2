#include "cli/alley_sim_options.hpp"

#include <fmt/format.h>

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>

#include "cli/cli_common.hpp"
#include "run/alley_run.hpp"

namespace cli {

namespace {

// What runs: plain nodes or a scenario, for how long, with which images and EEPROM.
void add_run_options(CLI::App& cli, SimOptions& o) {
    cli.add_option("-n,--nodes", o.nodes, "number of robot nodes (ids 1..N; the first half group E, the rest W)")
        ->check(CLI::Range(1u, 200u));
    cli.add_option("-d,--duration", o.duration, "simulated seconds to run")->check(positive_number());
    cli.add_option("-s,--seed", o.seed, "run seed (power-on jitter; later the radio medium and sensors)")
        ->check(non_negative_integer());
    cli.add_option("-o,--out", o.out_dir, "output directory: uart.log, node-ID.log, summary.json");
    cli.add_option("--firmware", o.robot_elf, "robot firmware image (ELF or Intel HEX)");
    cli.add_option("--beacon-firmware", o.beacon_elf, "assistance node firmware image (ELF or Intel HEX)");
    cli.add_flag("--beacon", o.with_beacon, "add the assistance (beacon) node, id 254");
    cli.add_option("--quantum-us", o.quantum_us, "lock-step quantum in simulated microseconds")
        ->check(CLI::Range(1u, 100000u));
    cli.add_option("--boot-jitter-ms", o.boot_jitter_ms, "nodes power on at a random time in [0, this)")
        ->check(non_negative_number());
    cli.add_option("--image", o.image_args,
                   "node ID boots FILE (an AVR ELF or Intel HEX flash image) instead of its role's image: ID=FILE");
    cli.add_option("--eeprom", o.eeprom_args,
                   "node ID's whole EEPROM is FILE (Intel HEX, raw binary from address 0, or an ELF's .eeprom; "
                   "bytes not in it erased), instead of the blocks the run writes: ID=FILE");
    cli.add_option("--mcu", o.mcu_args, "node ID's MCU: ID=NAME (alley-sim runs the atmega128 only)");
    cli.add_option("--frequency", o.frequency_args,
                   "node ID's CPU clock in Hz instead of its image's (1000000-20000000; the MicaZ: 7372800): ID=HZ");
    cli.add_option("--dump-eeprom", o.dump_eeprom_dir,
                   "write each node's EEPROM as it boots to DIR/node-ID.eeprom.hex (Intel HEX, mode 0600: with --keys "
                   "it holds the fleet key), then run");
    cli.add_option("--corrupt-eeprom", o.corrupt, "flip a byte of this node's configuration block");
    cli.add_option("--blank-eeprom", o.blank, "leave this node's EEPROM erased");
    cli.add_option("--uart", o.uart_args, "type into a node's console: ID@SECONDS:TEXT");
    cli.add_option("--level", o.level_name, "information level written to the robots' EEPROM")
        ->check(CLI::IsMember({"RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"}));
    cli.add_option("--channel", o.channel, "radio channel written to EEPROM")->check(CLI::Range(11u, 26u));
    cli.add_option("--alleys", o.alley_copies,
                   "scenario: run N copies side by side in one simulation, 1 km apart, on channels 11-26 in turn "
                   "(ids + 1000 k, + 500 k beyond 65 copies; seed + k): fleets beyond one alley (the game "
                   "numbers at most 32 robots)")
        ->check(CLI::Range(1, sim::kMaxAlleys));
    cli.add_option("--set", o.scenario_sets,
                   "scenario: change a key before the run, KEY=VALUE (game.k=5, radio.ideal=false, robot.*.runner=native)");
    cli.add_option("--scenario", o.scenario_path,
                   "scenario TOML (scenarios/*.toml): robots, groups, levels, seed, time limit, network; "
                   "replaces --nodes/--level/--channel and adds the assistance node")
        ->check(CLI::ExistingFile);
    cli.add_option("--fault", o.fault_args,
                   "scenario: add a fault, KEY=VALUE,... as a [[fault]] table has them (kind=hang,node=254,at=40; "
                   "docs/scenarios.md); repeatable");
    cli.add_option("--keys", o.keys_path,
                   "scenario: the fleet key file (TOML [fleet] key, key_index, level; docs/security.md): every "
                   "alley node's EEPROM gets the key block; replaces the scenario's keys = \"FILE\"")
        ->check(CLI::ExistingFile);
    cli.add_flag("--check", o.check_only,
                 "scenario: read and check the scenario with its --set values and the options, run nothing "
                 "(exit 0, or 2 naming the problem; ./alley sweep checks its grid so)");
    cli.add_option("--run", o.run_index, "scenario: the model's run index (run seed = splitmix64(seed + run), as alley-model)");
    cli.add_flag("--native", o.native, "run the firmware built for the host HAL instead of under simavr: "
                                     "the robots, and with --scenario the assistance node too");
    cli.add_flag("-q,--quiet", o.quiet, "do not print the log lines");
    cli.add_flag("--speed", o.speed, "print simulated seconds per wall second on stderr at the end");
}

// Attaching to one node (docs/debugging.md), and the radio of plain nodes.
void add_attach_and_radio_options(CLI::App& cli, SimOptions& o) {
    cli.add_option("--pty", o.pty_args, "node ID's UART0 on a pseudo-terminal: ID or ID=LINK (LINK: a symlink to it)");
    cli.add_flag("--realtime", o.realtime, "pace simulated time to the wall clock (for a monitor on --pty)");
    cli.add_option("--gdb", o.gdb_arg,
                   "open simavr's gdb server for node ID on 127.0.0.1:PORT (ID:PORT; PORT 0: a free one), or on "
                   "another IPv4 address (ID:ADDR:PORT; 0.0.0.0: every interface, reported on stderr); the node "
                   "waits for gdb")
        ->check(CLI::Validator(
            [](std::string& v) {
                GdbTarget t;
                return parse_gdb_target(v, t);
            },
            "ID:[ADDR:]PORT"));
    cli.add_option("--vcd", o.vcd_path, "write a VCD trace of --vcd-pins of --vcd-node to this file (GTKWave)");
    cli.add_option("--vcd-node", o.vcd_node, "node id traced by --vcd")->capture_default_str();
    cli.add_option("--vcd-pins", o.vcd_pins, "pins (PB4) or ports (PORTB) traced by --vcd")->delimiter(',');
    cli.add_option("--radio", o.radio_layout, "attach CC2420 radios, nodes placed in a line or a grid (in id order, "
                                            "the beacon last)")
        ->check(CLI::IsMember({"none", "line", "grid"}));
    cli.add_option("--spacing", o.spacing, "radio: metres between neighbours")->check(positive_number());
    cli.add_option("--pcap", o.pcap_path, "radio: write every frame on air to this pcap file (LINKTYPE 195)");
    cli.add_flag("--pcap-tap", o.pcap_tap,
                 "radio: write the capture (--pcap FILE, or a scenario's DIR/radio.pcap) as IEEE 802.15.4 TAP "
                 "(LINKTYPE 283): each frame with its channel and the RSS and LQI at the middle of the nodes");
    cli.add_option("--extra-loss", o.extra_loss, "radio: probability that a receiver misses a frame, every link")
        ->check(finite_number(0.0, 1.0));
    cli.add_option("--link-loss", o.link_loss_args, "radio: loss on one directed link, FROM_ID:TO_ID:P");
    cli.add_option("--path-loss-exp", o.medium_params.path_loss_exponent, "radio: log-distance path loss exponent")
        ->check(finite_number(1.0, 6.0));   // the scenario files' radio.path_loss_exponent range
    cli.add_option("--ref-loss-db", o.medium_params.ref_loss_db, "radio: path loss at 1 m in dB")
        ->check(finite_number(0.0, 120.0));
}

// A whole decimal number in [lo, hi] from all of `s`, or -1.
long whole_number(const std::string& s, long lo, long hi) {
    const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
    if (s.empty() || s.size() > 6 || !std::all_of(s.begin(), s.end(), digit)) return -1;
    const long n = std::strtol(s.c_str(), nullptr, 10);
    return n >= lo && n <= hi ? n : -1;
}

// "ID=FILE" into map[ID] = FILE (`example`: the value the message shows).
void parse_id_file(const std::vector<std::string>& args, const std::string& option, std::map<uint16_t, std::string>& map,
                   const char* what = "FILE", const char* example = "2=robot.hex") {
    for (const std::string& a : args) {
        const auto eq = a.find('=');
        const std::string id = a.substr(0, eq == std::string::npos ? 0 : eq);
        unsigned long n = 0;
        bool number = !id.empty() && std::isdigit(static_cast<unsigned char>(id[0]));
        if (number) {
            char* end = nullptr;
            n = std::strtoul(id.c_str(), &end, 10);
            number = end != nullptr && *end == '\0';
        }
        if (eq == std::string::npos || eq + 1 == a.size() || !number || n > 0xFFFF)
            throw CLI::ValidationError(option, fmt::format("expected ID={} (e.g. {} {}), got '{}'", what, option, example, a));
        if (!map.emplace(uint16_t(n), a.substr(eq + 1)).second)
            throw CLI::ValidationError(option, "node " + id + " is given twice");
    }
}

}  // namespace

void parse_node_overrides(SimOptions& o) {
    parse_id_file(o.image_args, "--image", o.overrides.image);
    parse_id_file(o.eeprom_args, "--eeprom", o.overrides.eeprom);
    parse_id_file(o.mcu_args, "--mcu", o.overrides.mcu, "NAME", "2=atmega128");
    std::map<uint16_t, std::string> hz;
    parse_id_file(o.frequency_args, "--frequency", hz, "HZ", "2=8000000");
    for (const auto& [id, text] : hz) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
        if (!std::isdigit(static_cast<unsigned char>(text[0])) || *end || v > 0xFFFFFFFFull)
            throw CLI::ValidationError("--frequency", fmt::format("expected ID=HZ, a whole number of Hz (e.g. --frequency "
                                                                  "2=8000000), got '{}={}'", id, text));
        if (v < sim::kMinCpuHz || v > sim::kMaxCpuHz)
            throw CLI::ValidationError("--frequency", fmt::format("{}={}: a node's CPU clock must be {}-{} Hz", id,
                                                                  text, sim::kMinCpuHz, sim::kMaxCpuHz));
        o.overrides.frequency[id] = uint32_t(v);
    }
    for (const auto& [id, mcu] : o.overrides.mcu)
        if (mcu != sim::kMicazMcu)
            throw CLI::ValidationError("--mcu", fmt::format("{}={}: '{}' is not runnable: the MCUs alley-sim runs are: {}",
                                                            id, mcu, mcu, sim::kMicazMcu));
}

void add_sim_options(CLI::App& cli, SimOptions& o, const std::string& firmware_dir) {
    o.robot_elf = firmware_dir + "/alley-robot.elf";
    o.beacon_elf = firmware_dir + "/alley-beacon.elf";
    add_run_options(cli, o);
    add_attach_and_radio_options(cli, o);
}

std::string parse_gdb_target(const std::string& arg, GdbTarget& out) {
    const auto first = arg.find(':'), last = arg.rfind(':');
    std::string hint = fmt::format("expected ID:PORT or ID:ADDR:PORT (2:1234, 2:0.0.0.0:1234), got '{}'", arg);
    if (first == std::string::npos) return hint;
    const long id = whole_number(arg.substr(0, first), 1, 65534);
    const long port = whole_number(arg.substr(last + 1), 0, 65535);
    if (id < 0) return hint + ": the node id is 1-65534";
    if (port < 0) return hint + ": the port is 0-65535";
    out.id = uint16_t(id);
    out.port = int(port);
    out.address = "127.0.0.1";
    if (first != last) {
        out.address = arg.substr(first + 1, last - first - 1);
        in_addr a{};
        if (inet_pton(AF_INET, out.address.c_str(), &a) != 1)
            return hint + ": '" + out.address + "' is not an IPv4 address";
    }
    return "";
}

}  // namespace cli
