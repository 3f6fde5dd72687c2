// alley-sim: runs firmware ELFs on simulated ATmega128 nodes under simavr.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/os.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <thread>
#include <unistd.h>

#include "run/alley_run.hpp"
#include "core/node_config.hpp"
#include "debug/node_debug.hpp"
#include "scenario/scenario.hpp"
#include "fleet/radio_world.hpp"
#include "fleet/simulation.hpp"
#include "debug/uart_pty.hpp"

#ifndef ALLEY_FIRMWARE_DIR
#define ALLEY_FIRMWARE_DIR "."
#endif

namespace fs = std::filesystem;

namespace {

struct UartInput {
    uint16_t id;
    double at;
    std::string text;
};

// "ID@SECONDS:TEXT", e.g. "2@1.5:hang"; a newline is appended.
UartInput parse_uart_input(const std::string& s) {
    const auto at = s.find('@'), colon = s.find(':');
    if (at == std::string::npos || colon == std::string::npos || colon < at)
        throw CLI::ValidationError("--uart", "expected ID@SECONDS:TEXT, got '" + s + "'");
    try {
        return UartInput{uint16_t(std::stoul(s.substr(0, at))), std::stod(s.substr(at + 1, colon - at - 1)),
                         s.substr(colon + 1) + "\n"};
    } catch (const std::exception&) {
        throw CLI::ValidationError("--uart", "expected ID@SECONDS:TEXT, got '" + s + "'");
    }
}

// The same speed over the process's CPU time: on a shared machine the wall-clock
// figure depends on the other jobs, this one much less.
double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }
std::string cpu_speed(double simulated_s, double cpu) {
    return cpu > 0 ? fmt::format(" ({:.3f} CPU s = {:.1f} per CPU s)", cpu, simulated_s / cpu) : std::string();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"alley-sim: the alley firmware on simulated ATmega128 nodes (simavr)"};
    unsigned nodes = 3;
    double duration = 10.0;
    uint64_t seed = 1;
    std::string out_dir;
    std::string robot_elf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-robot.elf";
    std::string beacon_elf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-beacon.elf";
    bool with_beacon = false;
    uint32_t quantum_us = 1000;
    double boot_jitter_ms = 50.0;
    std::vector<uint16_t> corrupt, blank;
    std::vector<std::string> uart_args;
    bool quiet = false, speed = false;
    std::string level_name = "NOCOMM";
    unsigned channel = core::kDefaultChannel;

    cli.add_option("-n,--nodes", nodes, "number of robot nodes (ids 1..N; the first half group E, the rest W)")
        ->check(CLI::Range(1u, 200u));
    cli.add_option("-d,--duration", duration, "simulated seconds to run")->check(CLI::PositiveNumber);
    cli.add_option("-s,--seed", seed, "run seed (power-on jitter; later the radio medium and sensors)");
    cli.add_option("-o,--out", out_dir, "output directory: uart.log, node-ID.log, summary.json");
    cli.add_option("--firmware", robot_elf, "robot firmware ELF");
    cli.add_option("--beacon-firmware", beacon_elf, "assistance node firmware ELF");
    cli.add_flag("--beacon", with_beacon, "add the assistance (beacon) node, id 254");
    cli.add_option("--quantum-us", quantum_us, "lock-step quantum in simulated microseconds")
        ->check(CLI::Range(1u, 100000u));
    cli.add_option("--boot-jitter-ms", boot_jitter_ms, "nodes power on at a random time in [0, this)")
        ->check(CLI::NonNegativeNumber);
    cli.add_option("--corrupt-eeprom", corrupt, "flip a byte of this node's configuration block");
    cli.add_option("--blank-eeprom", blank, "leave this node's EEPROM erased");
    cli.add_option("--uart", uart_args, "type into a node's console: ID@SECONDS:TEXT");
    cli.add_option("--level", level_name, "information level written to the robots' EEPROM")
        ->check(CLI::IsMember({"RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"}));
    cli.add_option("--channel", channel, "radio channel written to EEPROM")->check(CLI::Range(11u, 26u));
    std::string scenario_path;
    std::vector<std::string> scenario_sets;
    int alley_copies = 1;
    cli.add_option("--alleys", alley_copies,
                   "scenario: run N copies side by side in one simulation, each on its own channel (ids + 1000 k, "
                   "seed + k): fleets beyond one alley (the game numbers at most 32 robots)")
        ->check(CLI::Range(1, 16));
    cli.add_option("--set", scenario_sets,
                   "scenario: change a key before the run, KEY=VALUE (game.k=5, radio.ideal=false, robot.*.runner=native)");
    cli.add_option("--scenario", scenario_path,
                   "scenario TOML (scenarios/*.toml): robots, groups, levels, seed, time limit, network; "
                   "replaces --nodes/--level/--channel and adds the assistance node")
        ->check(CLI::ExistingFile);
    uint32_t run_index = 0;
    cli.add_option("--run", run_index, "scenario: the model's run index (run seed = splitmix64(seed + run), as alley-model)");
    bool native = false;
    cli.add_flag("--native", native, "run the firmware built for the host HAL instead of under simavr: "
                                     "the robots, and with --scenario the assistance node too");
    cli.add_flag("-q,--quiet", quiet, "do not print the log lines");
    cli.add_flag("--speed", speed, "print simulated seconds per wall second on stderr at the end");
    // Attaching to one robot (docs/debugging.md): its UART on a pty, gdb, VCD pin traces.
    std::vector<std::string> pty_args;
    bool realtime = false;
    std::string gdb_arg, vcd_path;
    uint16_t vcd_node = 1;
    std::vector<std::string> vcd_pins;
    cli.add_option("--pty", pty_args, "node ID's UART0 on a pseudo-terminal: ID or ID=LINK (LINK: a symlink to it)");
    cli.add_flag("--realtime", realtime, "pace simulated time to the wall clock (for a monitor on --pty)");
    cli.add_option("--gdb", gdb_arg, "open simavr's gdb server for node ID on PORT (ID:PORT); the node waits for gdb");
    cli.add_option("--vcd", vcd_path, "write a VCD trace of --vcd-pins of --vcd-node to this file (GTKWave)");
    cli.add_option("--vcd-node", vcd_node, "node id traced by --vcd")->capture_default_str();
    cli.add_option("--vcd-pins", vcd_pins, "pins (PB4) or ports (PORTB) traced by --vcd")->delimiter(',');
    // Radio (issue 4): a CC2420 model per node on a shared medium.
    std::string radio_layout = "none";
    double spacing = 30.0, extra_loss = 0.0;
    std::string pcap_path;
    std::vector<std::string> link_loss_args;
    sim::MediumParams medium_params;
    cli.add_option("--radio", radio_layout, "attach CC2420 radios, nodes placed in a line or a grid (in id order, "
                                            "the beacon last)")
        ->check(CLI::IsMember({"none", "line", "grid"}));
    cli.add_option("--spacing", spacing, "radio: metres between neighbours")->check(CLI::PositiveNumber);
    cli.add_option("--pcap", pcap_path, "radio: write every frame on air to this pcap file (LINKTYPE 195)");
    cli.add_option("--extra-loss", extra_loss, "radio: probability that a receiver misses a frame, every link")
        ->check(CLI::Range(0.0, 1.0));
    cli.add_option("--link-loss", link_loss_args, "radio: loss on one directed link, FROM_ID:TO_ID:P");
    cli.add_option("--path-loss-exp", medium_params.path_loss_exponent, "radio: log-distance path loss exponent");
    cli.add_option("--ref-loss-db", medium_params.ref_loss_db, "radio: path loss at 1 m in dB");
    CLI11_PARSE(cli, argc, argv);
    const bool radio = radio_layout != "none";
    if (radio && quantum_us > sim::RadioWorld::kMaxQuantumUs) quantum_us = 160;   // exact cross-node delivery

    std::vector<UartInput> uart_inputs;
    try {
        for (const auto& a : uart_args) uart_inputs.push_back(parse_uart_input(a));
    } catch (const CLI::Error& e) {
        return cli.exit(e);
    }

    const core::InfoLevel levels[] = {core::InfoLevel::Random, core::InfoLevel::RandomCommit, core::InfoLevel::NoComm,
                                      core::InfoLevel::Types, core::InfoLevel::State};
    core::InfoLevel level = core::InfoLevel::NoComm;
    for (auto l : levels)
        if (level_name == core::level_name(l).p) level = l;

    std::optional<sim::Scenario> scenario;
    if (!scenario_path.empty()) {
        try {
            scenario = sim::load_scenario(scenario_path, scenario_sets);
        } catch (const sim::ScenarioError& e) {
            std::fprintf(stderr, "alley-sim: %s\n", e.what());
            return 2;
        }
        if (cli.count("--seed") == 0) seed = scenario->seed;
        if (cli.count("--duration") == 0) duration = scenario->time_limit_s;
        channel = scenario->channel;
        scenario->seed = seed;
    }
    if (scenario) {
        // The narrow alley end to end: robots in the physical alley, beacon, radio (host-sim/src/alley_run.hpp).
        sim::AlleyRunOptions ao;
        ao.out_dir = out_dir;
        ao.robot_elf = robot_elf;
        ao.beacon_elf = beacon_elf;
        ao.run = run_index;
        if (cli.count("--level")) ao.level = level;
        ao.duration_s = duration;
        ao.blank_eeprom = blank;
        if (native) ao.runner = "native";   // every node, robots and the assistance node
        ao.print_lines = !quiet;
        ao.progress = !quiet || isatty(2);
        try {
            const std::vector<sim::Scenario> alleys = sim::side_by_side(*scenario, alley_copies);
            const std::vector<sim::AlleyRunResult> rs = sim::run_alleys(alleys, ao);
            size_t nodes = 0;
            for (size_t k = 0; k < alleys.size(); ++k) {
                std::fputs(sim::format_table(alleys[k], rs[k]).c_str(), stdout);
                nodes += alleys[k].robots.size() + 1;
            }
            const sim::AlleyRunResult& r = rs.front();
            if (speed)
                std::fprintf(stderr, "speed: %zu nodes, %.1f simulated s in %.3f wall s = %.1f simulated s per wall s%s\n",
                             nodes, r.simulated_s, r.wall_s, r.simulated_s / r.wall_s,
                             cpu_speed(r.simulated_s, r.cpu_s).c_str());
            return 0;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "alley-sim: %s\n", e.what());
            return 2;
        }
    }

    std::mt19937_64 rng(seed);  // fixed algorithm: same seed, same jitter on every platform
    const uint32_t kCpuHz = 7372800;
    std::vector<sim::NodeSetup> setups;
    auto add_node = [&](uint16_t id, core::Role role, game::Group group, const std::string& elf) {
        sim::NodeSetup s;
        s.elf = elf;
        s.node_id = id;
        s.native_role = role;
        core::NodeConfig cfg = core::default_config(role);
        cfg.node_id = id;
        cfg.group = group;
        cfg.level = level;
        cfg.channel = uint8_t(channel);
        s.eeprom_block = sim::config_block(cfg);
        if (std::find(corrupt.begin(), corrupt.end(), id) != corrupt.end()) s.eeprom_block[2] ^= 0x5A;
        if (std::find(blank.begin(), blank.end(), id) != blank.end()) s.eeprom_block.assign(core::kConfigSize, 0xFF);
        const uint64_t jitter_max = uint64_t(boot_jitter_ms * kCpuHz / 1000.0);
        s.boot_delay_cycles = jitter_max ? rng() % jitter_max : 0;
        for (const auto& u : uart_inputs)
            if (u.id == id) s.uart_input.emplace_back(u.at, u.text);
        setups.push_back(std::move(s));
    };
    // (A scenario ran above, in the alley: from here on, plain nodes without a world.)
    {
        const unsigned east = (nodes + 1) / 2;
        for (unsigned i = 0; i < nodes; ++i)
        {
            add_node(uint16_t(i + 1), core::Role::Robot, i < east ? game::Group::kEast : game::Group::kWest, robot_elf);
            if (native) setups.back().runner = "native";
        }
        if (with_beacon) add_node(254, core::Role::Beacon, game::Group::kEast, beacon_elf);
    }

    try {
        sim::Simulation simulation(setups, quantum_us);
        std::unique_ptr<sim::RadioWorld> radio_world;
        if (radio) {
            sim::RadioSetup rs;
            rs.medium = medium_params;
            rs.medium.seed = seed;
            rs.medium.extra_loss = extra_loss;
            rs.positions = radio_layout == "line" ? sim::RadioWorld::line(setups.size(), spacing)
                                                  : sim::RadioWorld::grid(setups.size(), spacing);
            rs.pcap_path = pcap_path;
            auto index_of = [&](unsigned long id) {
                for (size_t i = 0; i < setups.size(); ++i)
                    if (setups[i].node_id == id) return int(i);
                throw sim::SimError(fmt::format("--link-loss: no node with id {}", id));
            };
            for (const auto& a : link_loss_args) {
                unsigned long from = 0, to = 0;
                double p = -1;
                if (std::sscanf(a.c_str(), "%lu:%lu:%lf", &from, &to, &p) != 3)
                    throw sim::SimError("--link-loss: expected FROM_ID:TO_ID:P, got '" + a + "'");
                rs.link_loss.emplace_back(index_of(from), index_of(to), p);
            }
            radio_world = std::make_unique<sim::RadioWorld>(simulation, rs);
        }
        std::unique_ptr<std::ofstream> all;
        std::map<uint16_t, std::unique_ptr<std::ofstream>> per_node;
        if (!out_dir.empty()) {
            fs::create_directories(out_dir);
            all = std::make_unique<std::ofstream>(fs::path(out_dir) / "uart.log");
            for (const auto& s : setups)
                per_node[s.node_id] =
                    std::make_unique<std::ofstream>(fs::path(out_dir) / fmt::format("node-{}.log", s.node_id));
        }
        simulation.on_line = [&](const sim::LogLine& l) {
            const std::string text = simulation.format_line(l);
            if (!quiet) std::fputs((text + "\n").c_str(), stdout);
            if (all) *all << text << '\n';
            if (auto it = per_node.find(l.node_id); it != per_node.end()) *it->second << text << '\n';
        };

        auto index_of = [&](uint16_t id) -> size_t {
            for (size_t i = 0; i < setups.size(); ++i)
                if (setups[i].node_id == id) return i;
            throw sim::SimError(fmt::format("there is no node with id {}", id));
        };
        auto node_by_id = [&](uint16_t id) -> sim::AvrNode& { return simulation.node(index_of(id)); };
        std::vector<std::unique_ptr<sim::UartPty>> ptys;
        for (const auto& a : pty_args) {
            const auto eq = a.find('=');
            const uint16_t id = uint16_t(std::stoul(a.substr(0, eq)));
            ptys.push_back(std::make_unique<sim::UartPty>(eq == std::string::npos ? "" : a.substr(eq + 1)));
            ptys.back()->attach(simulation.base(index_of(id)));
            std::fprintf(stderr, "alley-sim: node %u UART0 on %s\n", id, ptys.back()->path().c_str());
        }
        if (!gdb_arg.empty()) {
            const auto colon = gdb_arg.find(':');
            if (colon == std::string::npos) throw sim::SimError("--gdb expects ID:PORT, got '" + gdb_arg + "'");
            const uint16_t id = uint16_t(std::stoul(gdb_arg.substr(0, colon)));
            const int gport = std::stoi(gdb_arg.substr(colon + 1));
            sim::open_gdb_server(node_by_id(id), gport);
            std::fprintf(stderr, "alley-sim: node %u halted, waiting for gdb: avr-gdb -ex 'target remote :%d' %s\n",
                         id, gport, setups[index_of(id)].elf.c_str());
        }
        std::unique_ptr<sim::PinTrace> vcd;
        if (!vcd_path.empty()) vcd = std::make_unique<sim::PinTrace>(node_by_id(vcd_node), vcd_path, vcd_pins);

        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = cpu_now();
        if (!ptys.empty() || realtime) {
            // Every 10 simulated ms: typed input to the nodes, and the wall-clock pace.
            auto previous = simulation.on_quantum;
            double next_poll = 0;
            simulation.on_quantum = [&, previous](double now_s, double dt_s) {
                if (previous) previous(now_s, dt_s);
                if (now_s < next_poll) return;
                next_poll = now_s + 0.01;
                for (auto& p : ptys) p->poll_input();
                if (realtime) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(now_s));
            };
        }
        simulation.run(duration);
        vcd.reset();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (radio_world) radio_world->flush();

        int rc = 0;
        std::string json = fmt::format("{{\n  \"seed\": {},\n  \"duration_s\": {},\n  \"quantum_us\": {},\n  \"nodes\": [\n",
                                       seed, duration, quantum_us);
        for (size_t i = 0; i < simulation.size(); ++i) {
            auto& n = simulation.base(i);
            const char* state = n.state() == sim::Node::State::Running ? "running"
                                : n.state() == sim::Node::State::Stopped ? "stopped" : "crashed";
            if (n.state() != sim::Node::State::Running) {
                std::fprintf(stderr, "alley-sim: node %u %s\n", setups[i].node_id, n.stop_reason().c_str());
                rc = 3;
            }
            const double ran = double(n.global_cycle() - n.boot_cycle());
            const double awake = ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0;
            const std::string radio_json = radio_world ? ", \"radio\": " + radio_world->counters_json(i) : "";
            json += fmt::format("    {{\"id\": {}, \"runner\": \"{}\", \"elf\": \"{}\", \"state\": \"{}\", "
                                "\"cpu_awake\": {:.6f}{}}}{}\n",
                                setups[i].node_id, n.kind(), n.kind() == std::string("native") ? "" : setups[i].elf,
                                state, awake, radio_json,
                                i + 1 < simulation.size() ? "," : "");
        }
        json += "  ]\n}\n";
        if (!out_dir.empty()) std::ofstream(fs::path(out_dir) / "summary.json") << json;
        if (speed)
            std::fprintf(stderr, "speed: %u nodes, %.1f simulated s in %.3f wall s = %.1f simulated s per wall s%s\n",
                         unsigned(simulation.size()), duration, wall, duration / wall,
                         cpu_speed(duration, cpu_now() - cpu0).c_str());
        return rc;
    } catch (const sim::SimError& e) {
        std::fprintf(stderr, "alley-sim: %s\n", e.what());
        return 2;
    } catch (const std::logic_error& e) {  // std::stoul on a malformed --pty/--gdb id or port
        std::fprintf(stderr, "alley-sim: bad --pty or --gdb value (%s)\n", e.what());
        return 2;
    }
}
