// alley-sim: the alley firmware on simulated nodes: a scenario in the physical alley
// (run/alley_run.hpp), or plain nodes with optional radios, consoles, gdb and VCD traces.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <unistd.h>

#include "cli/alley_sim_checks.hpp"
#include "cli/alley_sim_options.hpp"
#include "cli/cli_common.hpp"
#include "cli/version_flag.hpp"
#include "core/node_config.hpp"
#include "debug/node_debug.hpp"
#include "debug/uart_pty.hpp"
#include "fleet/radio_world.hpp"
#include "fleet/simulation.hpp"
#include "json/json_text.hpp"
#include "provision/key_file.hpp"
#include "report/uart_logs.hpp"
#include "run/alley_run.hpp"
#include "run/led_records.hpp"
#include "run/node_tables.hpp"
#include "scenario/scenario.hpp"

#ifndef ALLEY_FIRMWARE_DIR
#define ALLEY_FIRMWARE_DIR "."
#endif

namespace fs = std::filesystem;

namespace {

// "FROM_ID:TO_ID:P" (--link-loss), the whole string: two whole numbers and a number.
bool parse_link_loss(const std::string& a, unsigned long& from, unsigned long& to, double& p) {
    const char* c = a.c_str();
    char* end = nullptr;
    if (!std::isdigit(static_cast<unsigned char>(*c))) return false;
    from = std::strtoul(c, &end, 10);
    if (*end != ':' || !std::isdigit(static_cast<unsigned char>(end[1]))) return false;
    to = std::strtoul(end + 1, &end, 10);
    if (*end != ':' || end[1] == 0) return false;
    p = std::strtod(end + 1, &end);
    return *end == 0;
}

using cli::SimOptions;

struct UartInput {
    uint16_t id;
    double at;
    std::string text;
};

// "ID@SECONDS:TEXT", e.g. "2@1.5:hang"; a newline is appended. SECONDS: within the run.
UartInput parse_uart_input(const std::string& s, double duration) {
    const auto at = s.find('@'), colon = s.find(':');
    const auto bad = [&s] { return CLI::ValidationError("--uart", "expected ID@SECONDS:TEXT, got '" + s + "'"); };
    if (at == std::string::npos || colon == std::string::npos || colon < at) throw bad();
    UartInput u;
    try {
        size_t id_end = 0, t_end = 0;
        const std::string id = s.substr(0, at), t = s.substr(at + 1, colon - at - 1);
        const unsigned long n = std::stoul(id, &id_end);
        u = UartInput{uint16_t(n), std::stod(t, &t_end), s.substr(colon + 1) + "\n"};
        if (id_end != id.size() || t_end != t.size() || n > 0xFFFF) throw bad();
    } catch (const std::logic_error&) {
        throw bad();
    }
    if (!std::isfinite(u.at) || u.at < 0 || u.at > duration)
        throw CLI::ValidationError("--uart", fmt::format("the time must be in [0, {}] s (the run's --duration), "
                                                         "got '{}'", duration, s));
    return u;
}

core::InfoLevel level_of(const std::string& name) {
    const core::InfoLevel levels[] = {core::InfoLevel::Random, core::InfoLevel::RandomCommit, core::InfoLevel::NoComm,
                                      core::InfoLevel::Types, core::InfoLevel::State};
    core::InfoLevel level = core::InfoLevel::NoComm;
    for (auto l : levels)
        if (name == core::level_name(l).p) level = l;
    return level;
}

// The same speed over the process's CPU time: on a shared machine the wall-clock
// figure depends on the other jobs, this one much less.
double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }
std::string cpu_speed(double simulated_s, double cpu) {
    return cpu > 0 ? fmt::format(" ({:.3f} CPU s = {:.1f} per CPU s)", cpu, simulated_s / cpu) : std::string();
}

void print_speed(size_t nodes, double simulated_s, double wall_s, double cpu_s) {
    std::fprintf(stderr, "speed: %zu nodes, %.1f simulated s in %.3f wall s = %.1f simulated s per wall s%s\n", nodes,
                 simulated_s, wall_s, simulated_s / wall_s, cpu_speed(simulated_s, cpu_s).c_str());
}

// A scenario run's exit code: 0 when every robot of every alley escaped, else kExitNotFinished
// with the robots that did not escape on stderr (the time limit or the slot cap came first).
int fleet_status(const std::vector<sim::Scenario>& alleys, const std::vector<sim::AlleyRunResult>& rs) {
    int rc = cli::kExitOk;
    for (size_t k = 0; k < alleys.size(); ++k) {
        std::vector<uint16_t> stuck;
        for (const auto& r : rs[k].robots)
            if (!r.escaped) stuck.push_back(r.id);
        if (stuck.empty()) continue;
        std::fprintf(stderr, "alley-sim: %s: the fleet did not finish: robot%s %s did not escape (%.0f simulated s, %d slots)\n",
                     alleys[k].name.c_str(), stuck.size() > 1 ? "s" : "", cli::id_list(stuck).c_str(),
                     rs[k].simulated_s, rs[k].slots);
        rc = cli::kExitNotFinished;
    }
    return rc;
}

// --- a scenario: the narrow alley end to end (run/alley_run.hpp); main reports what it throws --
int run_scenario(const SimOptions& o, const sim::Scenario& scenario, std::optional<core::InfoLevel> level) {
    sim::AlleyRunOptions ao;
    ao.out_dir = o.out_dir;
    ao.robot_elf = o.robot_elf;
    ao.beacon_elf = o.beacon_elf;
    ao.run = o.run_index;
    ao.level = level;
    ao.duration_s = o.duration;
    ao.blank_eeprom = o.blank;
    ao.overrides = o.overrides;
    ao.dump_eeprom_dir = o.dump_eeprom_dir;
    ao.pcap_tap = o.pcap_tap;
    for (const auto& a : o.uart_args) {   // checked in run()
        const UartInput u = parse_uart_input(a, o.duration);
        ao.uart_input.push_back({u.id, u.at, u.text});
    }
    ao.corrupt_eeprom = o.corrupt;
    if (o.extra_loss_given) ao.extra_loss = o.extra_loss;
    for (const auto& a : o.link_loss_args) {
        unsigned long from = 0, to = 0;
        double p = -1;
        if (!parse_link_loss(a, from, to, p) || from > 0xFFFF || to > 0xFFFF || !(p >= 0 && p <= 1))
            throw CLI::ValidationError("--link-loss", "expected FROM_ID:TO_ID:P (P in [0, 1]), got '" + a + "'");
        ao.link_loss.push_back({uint16_t(from), uint16_t(to), p});
    }
    if (o.native) ao.runner = "native";   // every node, robots and the assistance node
    ao.print_lines = !o.quiet;
    ao.progress = !o.quiet || isatty(2);
    const std::vector<sim::Scenario> alleys = sim::side_by_side(scenario, o.alley_copies);
    const std::vector<sim::AlleyRunResult> rs = sim::run_alleys(alleys, ao);
    size_t nodes = 0;
    for (size_t k = 0; k < alleys.size(); ++k) {
        std::fputs(sim::format_table(alleys[k], rs[k]).c_str(), stdout);
        nodes += alleys[k].robots.size() + 1;
    }
    const sim::AlleyRunResult& r = rs.front();
    if (o.speed) print_speed(nodes, r.simulated_s, r.wall_s, r.cpu_s);
    return fleet_status(alleys, rs);
}

// --- plain nodes: ids 1..N (the first half E), the assistance node 254 --------------------------
std::vector<sim::NodeSetup> plain_setups(const SimOptions& o, core::InfoLevel level,
                                         const std::vector<UartInput>& uart_inputs) {
    std::mt19937_64 rng(o.seed);  // fixed algorithm: same seed, same jitter on every platform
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
        cfg.channel = uint8_t(o.channel);
        s.eeprom_block = sim::config_block(cfg);
        if (std::find(o.corrupt.begin(), o.corrupt.end(), id) != o.corrupt.end()) s.eeprom_block[2] ^= 0x5A;
        if (std::find(o.blank.begin(), o.blank.end(), id) != o.blank.end()) s.eeprom_block.assign(core::kConfigSize, 0xFF);
        const uint64_t jitter_max = uint64_t(o.boot_jitter_ms * kCpuHz / 1000.0);
        s.boot_delay_cycles = jitter_max ? rng() % jitter_max : 0;
        for (const auto& u : uart_inputs)
            if (u.id == id) s.uart_input.emplace_back(u.at, u.text);
        setups.push_back(std::move(s));
    };
    const unsigned east = (o.nodes + 1) / 2;
    for (unsigned i = 0; i < o.nodes; ++i) {
        add_node(uint16_t(i + 1), core::Role::Robot, i < east ? game::Group::kEast : game::Group::kWest, o.robot_elf);
        if (o.native) setups.back().runner = "native";
    }
    if (o.with_beacon) add_node(254, core::Role::Beacon, game::Group::kEast, o.beacon_elf);
    return setups;
}

size_t index_of(const std::vector<sim::NodeSetup>& setups, unsigned long id, const char* option) {
    std::vector<uint16_t> ids;
    for (size_t i = 0; i < setups.size(); ++i) {
        if (setups[i].node_id == id) return i;
        ids.push_back(setups[i].node_id);
    }
    throw sim::SimError(fmt::format("{}: there is no node with id {} (the nodes: {})", option, id, cli::id_list(ids)));
}

std::unique_ptr<sim::RadioWorld> make_radio(const SimOptions& o, sim::Simulation& simulation,
                                            const std::vector<sim::NodeSetup>& setups) {
    if (o.radio_layout == "none") return nullptr;
    sim::RadioSetup rs;
    rs.medium = o.medium_params;
    rs.medium.seed = o.seed;
    rs.medium.extra_loss = o.extra_loss;
    rs.positions = o.radio_layout == "line" ? sim::RadioWorld::line(setups.size(), o.spacing)
                                            : sim::RadioWorld::grid(setups.size(), o.spacing);
    rs.pcap_path = o.pcap_path;
    rs.pcap_tap = o.pcap_tap;
    for (const auto& a : o.link_loss_args) {
        unsigned long from = 0, to = 0;
        double p = -1;
        if (!parse_link_loss(a, from, to, p))
            throw sim::SimError("--link-loss: expected FROM_ID:TO_ID:P, got '" + a + "'");
        rs.link_loss.emplace_back(int(index_of(setups, from, "--link-loss")),
                                  int(index_of(setups, to, "--link-loss")), p);
    }
    return std::make_unique<sim::RadioWorld>(simulation, rs);
}

// uart.log and node-ID.log in out_dir.
sim::UartLogs uart_logs(const std::string& out_dir, const std::vector<sim::NodeSetup>& setups) {
    if (out_dir.empty()) return {};
    fs::create_directories(out_dir);
    std::vector<std::pair<uint16_t, fs::path>> node_dirs;
    for (const auto& s : setups) node_dirs.emplace_back(s.node_id, out_dir);
    return sim::UartLogs(fs::path(out_dir) / "uart.log", node_dirs);
}

// The node attachments of docs/debugging.md: UART pseudo-terminals, gdb, a VCD trace.
struct Attachments {
    std::vector<std::unique_ptr<sim::UartPty>> ptys;
    std::unique_ptr<sim::PinTrace> vcd;
};

Attachments attach(const SimOptions& o, sim::Simulation& simulation, const std::vector<sim::NodeSetup>& setups) {
    Attachments at;
    for (const auto& a : o.pty_args) {
        const auto eq = a.find('=');
        const uint16_t id = uint16_t(std::stoul(a.substr(0, eq)));
        at.ptys.push_back(std::make_unique<sim::UartPty>(eq == std::string::npos ? "" : a.substr(eq + 1)));
        at.ptys.back()->attach(simulation.base(index_of(setups, id, "--pty")));
        std::fprintf(stderr, "alley-sim: node %u UART0 on %s\n", id, at.ptys.back()->path().c_str());
    }
    if (!o.gdb_arg.empty()) {
        cli::GdbTarget g;
        if (const std::string e = cli::parse_gdb_target(o.gdb_arg, g); !e.empty()) throw sim::SimError(e);
        const size_t i = index_of(setups, g.id, "--gdb");
        const int port = sim::open_gdb_server(simulation.node(i), g.address, g.port);
        if (g.address.compare(0, 4, "127.") != 0)   // 127.0.0.0/8 is loopback
            std::fprintf(stderr,
                         "alley-sim: WARNING: node %u's gdb server listens on %s:%d, not loopback: whoever "
                         "reaches this address can read and rewrite the node's memory\n",
                         g.id, g.address.c_str(), port);
        const std::string target =
            g.address == "127.0.0.1" ? fmt::format(":{}", port) : fmt::format("{}:{}", g.address, port);
        std::fprintf(stderr, "alley-sim: node %u halted, waiting for gdb: avr-gdb -ex 'target remote %s' %s\n", g.id,
                     target.c_str(), setups[i].elf.c_str());
    }
    if (!o.vcd_path.empty())
        at.vcd = std::make_unique<sim::PinTrace>(simulation.node(index_of(setups, o.vcd_node, "--vcd-node")), o.vcd_path,
                                                 o.vcd_pins);
    return at;
}

// summary.json of a plain run; rc 3 if a node stopped or crashed.
int nodes_summary(const SimOptions& o, sim::Simulation& simulation, const std::vector<sim::NodeSetup>& setups,
                  const sim::RadioWorld* radio_world, sim::Json& summary) {
    int rc = 0;
    summary = {{"seed", o.seed}, {"duration_s", sim::number(o.duration)}, {"quantum_us", o.quantum_us}};
    sim::Json nodes = sim::Json::array();
    for (size_t i = 0; i < simulation.size(); ++i) {
        auto& n = simulation.base(i);
        const char* state = n.state() == sim::Node::State::Running   ? "running"
                            : n.state() == sim::Node::State::Stopped ? "stopped"
                                                                     : "crashed";
        if (n.state() != sim::Node::State::Running) {
            std::fprintf(stderr, "alley-sim: node %u %s\n", setups[i].node_id, n.stop_reason().c_str());
            rc = 3;
        }
        const double ran = double(n.global_cycle() - n.boot_cycle());
        const double awake = ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0;
        sim::Json node = {{"id", setups[i].node_id},
                          {"runner", n.kind()},
                          {"elf", n.kind() == std::string("native") ? "" : setups[i].elf},
                          {"state", state},
                          {"cpu_awake", sim::rounded(awake, 6)}};
        if (sim::Json leds = sim::node_leds_json(n); !leds.is_null()) node["leds"] = leds;
        if (radio_world) node["radio"] = radio_world->counters_json(i);
        nodes.push_back(node);
    }
    summary["nodes"] = nodes;
    return rc;
}

int run_nodes(const SimOptions& o, const std::vector<sim::NodeSetup>& setups) {
    sim::Simulation simulation(setups, o.quantum_us);
    if (!o.dump_eeprom_dir.empty()) sim::dump_eeproms(simulation, o.dump_eeprom_dir);
    std::unique_ptr<sim::RadioWorld> radio_world = make_radio(o, simulation, setups);
    sim::UartLogs logs = uart_logs(o.out_dir, setups);
    simulation.on_line = [&](const sim::LogLine& l) {
        const std::string text = simulation.format_line(l);
        if (!o.quiet) std::fputs((text + "\n").c_str(), stdout);
        logs.write(l.node_id, text);
    };
    Attachments at = attach(o, simulation, setups);
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_now();
    if (!at.ptys.empty() || o.realtime) {
        // Every 10 simulated ms: typed input to the nodes, and the wall-clock pace.
        auto previous = simulation.on_quantum;
        simulation.on_quantum = [&, previous, next_poll = 0.0](double now_s, double dt_s) mutable {
            if (previous) previous(now_s, dt_s);
            if (now_s < next_poll) return;
            next_poll = now_s + 0.01;
            for (auto& p : at.ptys) p->poll_input();
            if (o.realtime) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(now_s));
        };
    }
    simulation.run(o.duration);
    at.vcd.reset();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (radio_world) radio_world->flush();
    if (!o.out_dir.empty()) sim::write_led_records(simulation, setups, [&](size_t) { return fs::path(o.out_dir); });
    sim::Json summary;
    const int rc = nodes_summary(o, simulation, setups, radio_world.get(), summary);
    if (!o.out_dir.empty() && !(std::ofstream(fs::path(o.out_dir) / "summary.json") << sim::json_text(summary)))
        throw sim::OutputError("cannot write " + (fs::path(o.out_dir) / "summary.json").string());
    if (o.speed) print_speed(simulation.size(), o.duration, wall, cpu_now() - cpu0);
    return rc;
}

// The output directory, made before the run: one that cannot be written fails now, not after it.
void prepare_out_dir(const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!ec && access(dir.c_str(), W_OK) != 0) ec = std::error_code(errno, std::generic_category());
    if (ec) throw sim::OutputError(fmt::format("cannot write the output directory '{}': {}", dir, ec.message()));
}

// --fault KEY=VALUE,...: each checked as a [[fault]] table is (ScenarioError: exit 2), its
// nodes against the scenario's, then added to the scenario's faults.
void add_cli_faults(const SimOptions& o, sim::Scenario& scenario) {
    std::vector<uint16_t> nodes{scenario.beacon_id}, robots;
    for (const auto& r : scenario.robots) {
        nodes.push_back(r.id);
        robots.push_back(r.id);
    }
    for (const auto& a : o.fault_args) {
        sim::Fault f = sim::parse_fault_arg(a);
        sim::check_fault_nodes(f, nodes, robots);
        scenario.faults.push_back(std::move(f));
    }
}

// Security off is said loudly, once; a demo key or a key file others can read, too. Never the key.
void warn_security(const std::optional<sim::FleetKey>& key) {
    if (!key) {
        std::fprintf(stderr, "alley-sim: security OFF: no key file (--keys); anyone in radio range can steer the fleet\n");
    } else if (key->demo) {
        std::fprintf(stderr, "alley-sim: security on with the demo key of %s: a published key, for tests only\n",
                     key->source.c_str());
    } else if (sim::key_file_readable_by_others(key->source)) {
        std::fprintf(stderr, "alley-sim: warning: the key file %s can be read by others (chmod 600 it)\n",
                     key->source.c_str());
    }
}

// The run the options ask for: a scenario, or plain nodes.
int run(const CLI::App& cli, SimOptions& o) {
    if (o.radio_layout != "none" && o.quantum_us > sim::RadioWorld::kMaxQuantumUs) o.quantum_us = 160;   // exact cross-node delivery
    cli::parse_node_overrides(o);   // --image/--eeprom ID=FILE: a CLI::ValidationError, exit 2
    const core::InfoLevel level = level_of(o.level_name);
    if (!o.scenario_path.empty()) {
        sim::Scenario scenario = sim::load_scenario(o.scenario_path, o.scenario_sets);
        if (cli.count("--seed") == 0) o.seed = scenario.seed;
        if (cli.count("--duration") == 0) o.duration = scenario.time_limit_s;
        scenario.seed = o.seed;
        std::vector<uint16_t> robot_ids;
        for (const auto& a : sim::side_by_side(scenario, o.alley_copies))
            for (const auto& r : a.robots) robot_ids.push_back(r.id);
        cli::check_scenario_options(cli, o, robot_ids);
        if (o.pcap_tap && o.out_dir.empty())
            throw CLI::ValidationError("--pcap-tap", "sets the format of DIR/radio.pcap: give -o DIR");
        add_cli_faults(o, scenario);
        std::vector<uint16_t> uart_ids, node_ids{scenario.beacon_id};
        for (const auto& r : scenario.robots) node_ids.push_back(r.id);
        for (const auto& a : o.uart_args) uart_ids.push_back(parse_uart_input(a, o.duration).id);
        cli::check_scenario_node_ids(o, uart_ids, node_ids);
        o.extra_loss_given = cli.count("--extra-loss") > 0;
        sim::check_node_files(scenario);   // a bad [[node]] file: exit 2 before any output
        if (!o.keys_path.empty()) scenario.keys = o.keys_path;
        const std::optional<sim::FleetKey> key =
            scenario.keys.empty() ? std::nullopt : std::optional<sim::FleetKey>(sim::load_key_file(scenario.keys));
        if (o.check_only) return cli::kExitOk;
        prepare_out_dir(o.out_dir);
        warn_security(key);
        return run_scenario(o, scenario, cli.count("--level") ? std::optional<core::InfoLevel>(level) : std::nullopt);
    }
    if (o.check_only)
        throw CLI::ValidationError("--check", "applies to scenario runs (--scenario FILE), not to plain nodes");
    if (!o.fault_args.empty())
        throw CLI::ValidationError("--fault", "applies to scenario runs (--scenario FILE), not to plain nodes");
    if (!o.keys_path.empty())
        throw CLI::ValidationError("--keys", "applies to scenario runs (--scenario FILE), not to plain nodes");
    std::vector<UartInput> uart_inputs;
    std::vector<uint16_t> uart_ids;
    for (const auto& a : o.uart_args) {
        uart_inputs.push_back(parse_uart_input(a, o.duration));
        uart_ids.push_back(uart_inputs.back().id);
    }
    cli::check_plain_ids(o, uart_ids);
    if (o.pcap_tap && o.pcap_path.empty())
        throw CLI::ValidationError("--pcap-tap", "sets the format of the capture: give --pcap FILE");
    prepare_out_dir(o.out_dir);
    std::vector<sim::NodeSetup> setups = plain_setups(o, level, uart_inputs);
    sim::apply_overrides(setups, o.overrides);
    return run_nodes(o, setups);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"alley-sim: the alley firmware on simulated ATmega128 nodes (simavr)", "alley-sim"};
    cli.footer(cli::exit_status_footer(
        "  3  the run did not finish: with --scenario, a robot had not escaped at the time limit or the\n"
        "     slot cap (stderr names the robots); plain nodes: a node stopped or crashed before the end\n"));
    SimOptions o;
    cli::add_sim_options(cli, o, ALLEY_FIRMWARE_DIR);
    cli::add_version_flag(cli);
    if (const int rc = cli::parse(cli, argc, argv); rc >= 0) return rc;
    try {
        return run(cli, o);
    } catch (const CLI::ParseError& e) {   // a value the run does not allow (an id, a time)
        return cli::exit_code(cli, e);
    } catch (const sim::OutputError& e) {
        std::fprintf(stderr, "alley-sim: %s\n", e.what());
        return cli::kExitFailure;
    } catch (const std::filesystem::filesystem_error& e) {
        std::fprintf(stderr, "alley-sim: %s\n", e.what());
        return cli::kExitFailure;
    } catch (const sim::ScenarioError& e) {
        std::fprintf(stderr, "alley-sim: %s\n", e.what());
        return cli::kExitUsage;
    } catch (const sim::SimError& e) {   // a bad image, an unknown node, a bad option value
        return cli::usage_error(cli, e.what());
    } catch (const std::logic_error& e) {  // std::stoul on a malformed --pty/--gdb id or port
        return cli::usage_error(cli, fmt::format("bad --pty or --gdb value ({})", e.what()));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "alley-sim: %s\n", e.what());
        return cli::kExitFailure;
    }
}
