#include "run/alley_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>

#include "attack/attacker.hpp"
#include "fleet/radio_world.hpp"
#include "fleet/simulation.hpp"
#include "json/json_text.hpp"
#include "report/uart_logs.hpp"
#include "run/alley.hpp"
#include "run/alley_ticks.hpp"
#include "run/led_records.hpp"
#include "run/node_tables.hpp"
#include "run/radio_log.hpp"
#include "run/radio_on.hpp"

namespace fs = std::filesystem;

namespace sim {

namespace {

constexpr double kSlotS = 4.0;   // 1 s communication window + 3 s movement phase (app/node_app.hpp)

// Which alley, and which of its nodes (robots 0..n-1, then the assistance node), each node id is.
using Owners = std::map<uint16_t, std::pair<size_t, size_t>>;

Owners owners_of(const std::vector<Alley>& alleys, const std::vector<NodeSetup>& setups) {
    Owners owners;
    for (size_t k = 0; k < alleys.size(); ++k)
        for (size_t j = 0; j <= alleys[k].n_robots; ++j) {
            const uint16_t id = setups[alleys[k].first + j].node_id;
            if (!owners.emplace(id, std::make_pair(k, j)).second)
                throw SimError(fmt::format("node id {} is used in two alleys of one run", id));
        }
    return owners;
}

// The medium of the first scenario; ideal: every node a metre or so from the others, else 5 m
// apart in a line; alleys 1 km apart; foreign nodes (after the alleys' nodes) in a row below the
// first alley's; a [[node]] table's position replaces its node's.
// --extra-loss and --link-loss (by node id) on top.
RadioSetup radio_setup(const std::vector<Scenario>& scenarios, const std::vector<Alley>& alleys,
                       const AlleyRunOptions& o, const std::vector<NodeSetup>& setups) {
    RadioSetup rs;
    const Scenario& first = scenarios.front();
    rs.medium.seed = first.seed;
    if (!first.radio.ideal) {
        rs.medium.path_loss_exponent = first.radio.path_loss_exponent;
        rs.medium.ref_loss_db = first.radio.reference_loss_db;
        rs.medium.extra_loss = first.radio.extra_loss;
    }
    if (o.extra_loss >= 0) rs.medium.extra_loss = o.extra_loss;
    const auto index = [&](uint16_t id) {
        for (size_t i = 0; i < setups.size(); ++i)
            if (setups[i].node_id == id) return int(i);
        throw SimError(fmt::format("--link-loss: there is no node with id {}", id));
    };
    for (const auto& l : o.link_loss) rs.link_loss.emplace_back(index(l.from), index(l.to), l.p);
    for (size_t k = 0; k < alleys.size(); ++k) {
        const size_t n = alleys[k].n_robots + 1;
        auto pos = scenarios[k].radio.ideal ? RadioWorld::grid(n, 1.0) : RadioWorld::line(n, 5.0);
        for (size_t j = 0; j < n; ++j) {
            pos[j].y += 1000.0 * double(k);
            table_position(scenarios[k], setups[alleys[k].first + j].node_id, pos[j]);
        }
        rs.positions.insert(rs.positions.end(), pos.begin(), pos.end());
    }
    const double spacing = first.radio.ideal ? 1.0 : 5.0;
    for (size_t i = rs.positions.size(), k = 0; i < setups.size(); ++i, ++k) {
        Position p = default_foreign_position(k, spacing);
        for (const Scenario& sc : scenarios) table_position(sc, setups[i].node_id, p);
        rs.positions.push_back(p);
    }
    return rs;
}

// The output directories: out_dir (radio.pcap there), one per alley when there are several.
void make_output_dirs(const AlleyRunOptions& o, std::vector<Alley>& alleys, RadioSetup& rs) {
    if (o.out_dir.empty()) return;
    fs::create_directories(o.out_dir);
    rs.pcap_path = (fs::path(o.out_dir) / "radio.pcap").string();
    rs.pcap_tap = o.pcap_tap;
    for (size_t k = 0; k < alleys.size(); ++k) {
        alleys[k].out = alleys.size() == 1 ? fs::path(o.out_dir) : fs::path(o.out_dir) / fmt::format("alley-{}", k);
        fs::create_directories(alleys[k].out);
    }
}

// Where each node's files go (by setup index): its alley's directory; a foreign node's: out_dir.
std::vector<fs::path> node_dirs(const AlleyRunOptions& o, const std::vector<Alley>& alleys, size_t n_setups) {
    std::vector<fs::path> dirs(n_setups, fs::path(o.out_dir));
    for (const auto& a : alleys)
        for (size_t j = 0; j <= a.n_robots; ++j) dirs[a.first + j] = a.out;
    return dirs;
}

// uart.log in out_dir, node-ID.log in each node's directory.
UartLogs uart_logs(const AlleyRunOptions& o, const std::vector<fs::path>& dirs, const std::vector<NodeSetup>& setups) {
    if (o.out_dir.empty()) return {};
    std::vector<std::pair<uint16_t, fs::path>> node_dirs;
    for (size_t i = 0; i < setups.size(); ++i) node_dirs.emplace_back(setups[i].node_id, dirs[i]);
    return UartLogs(fs::path(o.out_dir) / "uart.log", node_dirs);
}

struct RunClock {
    double simulated_s = 0, wall_s = 0, cpu_s = 0;
};

// Runs second by second until every alley is done (each runs on for its last escape report and
// radio-off), the slot cap stopped it, or the longest time limit; progress on stderr.
RunClock run_to_the_end(Simulation& simulation, std::vector<Alley>& alleys, const AlleyRunOptions& o,
                        const bool& stop, const std::function<void(double)>& each_second) {
    double limit = 0;
    size_t total_robots = 0;
    for (const auto& a : alleys) {
        limit = std::max(limit, o.duration_s > 0 ? o.duration_s : a.sc->time_limit_s);
        total_robots += a.sc->robots.size();
    }
    const std::string name = alleys.size() == 1 ? alleys.front().sc->name : fmt::format("{} alleys", alleys.size());
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    double t = 0, next_progress = 0;
    while (t < limit && !stop) {
        t = std::min(limit, t + 1.0);
        simulation.run(t);
        each_second(t);
        bool finished = true;
        int escaped = 0, slot = 0;
        for (auto& a : alleys) {
            if (a.escaped == int(a.n_robots) && a.done_at < 0) a.done_at = t;
            finished = finished && a.done_at >= 0 && t >= a.done_at + kSlotS + 0.5;
            escaped += a.escaped;
            slot = std::max(slot, a.last_slot);
        }
        if (finished) break;
        if (o.progress && t >= next_progress) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "\ralley-sim: %s: %.0f s simulated, slot %d, %d/%zu escaped, %.0fx real time   ",
                         name.c_str(), t, slot, escaped, total_robots, wall > 0 ? t / wall : 0.0);
            next_progress = t + 10;
        }
    }
    RunClock c;
    c.simulated_s = t;
    c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    return c;
}

// cpu.csv beside radio.csv: each robot's CPU-awake fraction since its boot, every simulated second.
struct FileCloser {
    void operator()(std::FILE* f) const { (void)std::fclose(f); }   // only after an error: the run reports that one
};
std::unique_ptr<std::FILE, FileCloser> cpu_awake_log(const AlleyRunOptions& o) {
    if (o.out_dir.empty()) return nullptr;
    const fs::path path = fs::path(o.out_dir) / "cpu.csv";
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.string().c_str(), "w"));
    if (!f) throw OutputError(fmt::format("cannot write '{}'", path.string()));
    std::fputs("t_s,node,cpu_awake\n", f.get());
    return f;
}

void write_cpu_awake(std::FILE* f, double t, const std::vector<Alley>& alleys, Simulation& simulation) {
    for (const auto& a : alleys)
        for (size_t i = 0; i < a.n_robots; ++i) {
            auto& n = simulation.base(a.first + i);
            const double ran = double(n.global_cycle() - n.boot_cycle());
            fmt::print(f, "{:.0f},{},{:.5f}\n", t, a.sc->robots[i].id, ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0);
        }
}

// The alley's result from its nodes once the run is over.
void collect(Alley& a, Simulation& simulation, const RadioOnCounter& radio_on, const RunClock& c,
             const AlleyRunOptions& o) {
    const Scenario& sc = *a.sc;
    AlleyRunResult& res = a.res;
    res.wall_s = c.wall_s;
    res.cpu_s = c.cpu_s;
    res.simulated_s = c.simulated_s;
    res.slots = a.last_slot;
    res.all_escaped = a.escaped == int(a.n_robots);
    for (size_t i = 0; i < a.n_robots; ++i) {
        auto& n = simulation.base(a.first + i);
        const double ran = double(n.global_cycle() - n.boot_cycle());
        res.robots[i].cpu_awake = ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0;
        res.robots[i].radio_on = radio_on.fraction(a.first + i);
        if (n.state() != Node::State::Running)
            std::fprintf(stderr, "alley-sim: robot %u %s\n", sc.robots[i].id, n.stop_reason().c_str());
    }
    const core::InfoLevel level = o.level ? *o.level : (sc.robots.empty() ? core::InfoLevel::NoComm : sc.robots[0].level);
    res.trace_csv = trace_csv(sc, a.rows, level, o.run);
}

// The alley's faults on its nodes, their radios, the medium and its world.
std::unique_ptr<FaultSchedule> fault_schedule(const Alley& a, Simulation& simulation, RadioWorld& radio,
                                              const std::vector<NodeSetup>& setups) {
    FaultTargets t;
    t.timeline = &simulation;
    t.medium = &radio.medium();
    for (size_t i = 0; i < radio.size(); ++i) t.radios.push_back(&radio.radio(i));
    for (size_t j = 0; j <= a.n_robots; ++j) t.node_index[setups[a.first + j].node_id] = a.first + j;
    t.first = a.first;
    t.count = a.n_robots + 1;
    t.world = a.world.get();
    for (size_t i = 0; i < a.n_robots; ++i) t.world_index[a.sc->robots[i].id] = a.world_index[i];
    return std::make_unique<FaultSchedule>(a.sc->faults, t);
}

// The alleys' attackers, each a radio of its own in the medium, on its alley's channel; placed
// by its table or a metre east of its alley's assistance node.
std::vector<std::unique_ptr<attack::Attacker>> attackers(std::vector<Alley>& alleys, RadioWorld& radio) {
    std::vector<std::unique_ptr<attack::Attacker>> out;
    for (auto& a : alleys)
        for (const ScenarioAttacker& spec : a.sc->attackers) {
            Position p = radio.medium().position(int(a.first + a.n_robots));
            p.x += 1.0;
            if (spec.has_position) p = Position{spec.x_m, spec.y_m};
            out.push_back(std::make_unique<attack::Attacker>(spec, radio.medium(), p, a.sc->channel, a.sc->pan_id,
                                                             a.sc->beacon_id));
            a.attackers.push_back(out.back().get());
        }
    return out;
}

void write_files(const Alley& a, const AlleyRunOptions& o, const RadioWorld& radio) {
    if (a.out.empty()) return;
    const Scenario& sc = *a.sc;
    const AlleyRunResult& res = a.res;
    std::ofstream(a.out / "trace.csv") << res.trace_csv;
    std::ofstream(a.out / "space-time.svg") << space_time_svg(parse_trace(res.trace_csv, "trace.csv"));
    std::ofstream(a.out / "positions.csv") << a.positions->csv();
    std::ofstream(a.out / "positions.svg") << a.positions->svg(
        fmt::format("body positions: {}, seed {} run {} (x = bumper contact)", sc.name, sc.seed, o.run));
    std::vector<Json> robots_radio;
    for (size_t i = 0; i < a.n_robots; ++i) robots_radio.push_back(radio.counters_json(a.first + i));
    std::ofstream(a.out / "summary.json") << json_text(summary_json(sc, o.run, res, robots_radio));
    std::ofstream(a.out / "summary.txt") << format_table(sc, res);
}

// The MicaZ LEDs: node-ID.leds.csv beside each node's log, the counts in its alley's
// summary.json (the foreign nodes' in the first alley's).
void write_leds(const AlleyRunOptions& o, std::vector<Alley>& alleys, const std::vector<fs::path>& dirs,
                Simulation& simulation, const std::vector<NodeSetup>& setups) {
    const size_t game_nodes = alleys.back().first + alleys.back().n_robots + 1;
    for (size_t k = 0; k < alleys.size(); ++k) {
        Alley& a = alleys[k];
        a.res.leds = changed_leds_json(simulation, setups, [&](size_t i) {
            return (i >= a.first && i <= a.first + a.n_robots) || (k == 0 && i >= game_nodes);
        });
    }
    if (!o.out_dir.empty()) write_led_records(simulation, setups, [&](size_t i) { return dirs[i]; });
}

}  // namespace

AlleyRunResult run_alley(const Scenario& sc, const AlleyRunOptions& o) { return run_alleys({sc}, o).front(); }

std::vector<AlleyRunResult> run_alleys(const std::vector<Scenario>& scenarios, const AlleyRunOptions& o) {
    if (scenarios.empty()) throw SimError("no alley to run");
    std::vector<Alley> alleys(scenarios.size());
    std::vector<NodeSetup> setups;
    for (size_t k = 0; k < scenarios.size(); ++k) {
        alleys[k].sc = &scenarios[k];
        add_setups(alleys[k], o, setups);
    }
    for (size_t k = 0; k < scenarios.size(); ++k)
        apply_node_tables(scenarios[k], alleys[k].first, alleys[k].n_robots + 1, setups);
    const Owners owners = owners_of(alleys, setups);
    for (const Scenario& sc : scenarios) add_foreign_setups(sc, setups);   // after every alley's nodes
    apply_overrides(setups, o.overrides);
    Simulation simulation(setups, std::min<uint32_t>(o.quantum_us, RadioWorld::kMaxQuantumUs));
    if (!o.dump_eeprom_dir.empty()) dump_eeproms(simulation, o.dump_eeprom_dir);
    RadioSetup rs = radio_setup(scenarios, alleys, o, setups);
    make_output_dirs(o, alleys, rs);
    const std::vector<fs::path> dirs = node_dirs(o, alleys, setups.size());
    RadioWorld radio(simulation, rs);
    std::unique_ptr<RadioLog> radio_log;   // radio.csv beside radio.pcap
    if (!o.out_dir.empty()) {
        std::vector<uint16_t> ids;
        ids.reserve(setups.size());
        for (const NodeSetup& s : setups) ids.push_back(s.node_id);
        radio_log = std::make_unique<RadioLog>(fs::path(o.out_dir) / "radio.csv", ids);
        radio_log->attach(radio.medium());
    }
    for (auto& a : alleys) {
        a.binding = std::make_unique<world::WorldBinding>(*a.world);
        a.positions = std::make_unique<PositionRecorder>(*a.world, a.world_index);   // in scenario order
        for (size_t i = 0; i < a.n_robots; ++i) a.binding->attach(a.world_index[i], simulation.base(a.first + i));
    }
    for (auto& a : alleys) a.faults = fault_schedule(a, simulation, radio, setups);
    const auto attack = attackers(alleys, radio);
    RadioOnCounter radio_on(setups.size());
    AlleyTicks ticks(alleys, simulation.size());
    simulation.on_quantum = [&](double now_s, double dt) {
        for (auto& at : attack) at->on_quantum(uint64_t(std::llround(now_s * 1e9)));
        ticks.on_quantum(now_s, dt, simulation.ran_last_quantum());
        radio_on.on_quantum(now_s, simulation.ran_last_quantum(), radio);
    };
    UartLogs logs = uart_logs(o, dirs, setups);
    auto cpu_log = cpu_awake_log(o);
    bool stop = false;
    simulation.on_line = [&](const LogLine& l) {
        if (o.print_lines || logs.writes()) {   // (a run without files or -v reads the lines alone)
            const std::string text = simulation.format_line(l);
            if (o.print_lines) std::fputs((text + "\n").c_str(), stdout);
            logs.write(l.node_id, text);
        }
        if (auto it = owners.find(l.node_id); it != owners.end())
            on_alley_line(alleys[it->second.first], l, o, it->second.second, stop);
    };
    const RunClock clock = run_to_the_end(simulation, alleys, o, stop, [&](double t) {
        if (cpu_log) write_cpu_awake(cpu_log.get(), t, alleys, simulation);
    });
    if (cpu_log && std::fclose(cpu_log.release()) != 0)
        throw OutputError(fmt::format("cannot write '{}'", (fs::path(o.out_dir) / "cpu.csv").string()));
    radio_on.count_all();
    if (o.progress) std::fprintf(stderr, "\n");
    radio.flush();
    if (radio_log) {
        radio.medium().set_log(nullptr);
        radio_log->close();
    }
    std::vector<AlleyRunResult> results;
    write_leds(o, alleys, dirs, simulation, setups);
    for (auto& a : alleys) {
        collect(a, simulation, radio_on, clock, o);
        a.res.faults = a.faults->applied(clock.simulated_s);
        for (const attack::Attacker* at : a.attackers) a.res.attackers.push_back(at->json());
        write_files(a, o, radio);
        results.push_back(std::move(a.res));
    }
    return results;
}

std::vector<Scenario> side_by_side(const Scenario& sc, int n) {
    if (n < 1 || n > kMaxAlleys) throw SimError(fmt::format("{} copies of an alley: 1 to {}", n, kMaxAlleys));
    // Ids + 1000 k while they fit in 16 bits (up to 65 alleys), + 500 k beyond (up to 100).
    const uint32_t step = n <= 65 ? 1000u : 500u;
    std::vector<Scenario> out;
    for (int k = 0; k < n; ++k) {
        Scenario c = sc;
        if (k) {
            const uint32_t shift = step * uint32_t(k);
            for (auto& r : c.robots) {
                if (r.id + shift > 0xFFFDu) throw SimError(fmt::format("robot id {} + {} is out of range", r.id, shift));
                r.id = uint16_t(r.id + shift);
            }
            if (c.beacon_id + shift > 0xFFFDu) throw SimError("the assistance node's id is out of range for the copies");
            c.beacon_id = uint16_t(c.beacon_id + shift);
            c.seed = sc.seed + uint64_t(k);
            c.channel = uint8_t(11 + (sc.channel - 11 + k) % 16);
            c.name = fmt::format("{}#{}", sc.name, k);
            for (auto& f : c.faults)   // the same faults on the copy's nodes
                for (int* id : {&f.node, &f.from, &f.to})
                    if (*id >= 0) *id += int(shift);
            // The same images on the copy's game nodes; foreign nodes are the run's, once.
            c.nodes.erase(std::remove_if(c.nodes.begin(), c.nodes.end(),
                                         [](const ScenarioNode& n) { return n.role == NodeRole::Foreign; }),
                          c.nodes.end());
            for (auto& n : c.nodes) {
                n.id = uint16_t(n.id + shift);
                n.y_m += 1000.0 * double(k);   // as the copy's alley stands
            }
        }
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace sim
