#include "run/alley_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>

#include "core/experiment_config.hpp"
#include "game/world.hpp"
#include "game/run_seed.hpp"
#include "fleet/radio_world.hpp"
#include "fleet/simulation.hpp"
#include "report/space_time.hpp"
#include "world/alley_world.hpp"
#include "world/world_binding.hpp"

namespace fs = std::filesystem;

namespace sim {

namespace {

constexpr double kSlotS = 4.0;   // 1 s communication window + 3 s movement phase (app/node_app.hpp)

std::string half(int h2) { return h2 % 2 ? fmt::format("{}.5", h2 / 2) : fmt::format("{}", h2 / 2); }

const char* policy_of(core::InfoLevel l) {
    switch (l) {
        case core::InfoLevel::Random: return "random";
        case core::InfoLevel::RandomCommit: return "random-c";
        case core::InfoLevel::NoComm: return "nocomm";
        case core::InfoLevel::Types: return "types";
        case core::InfoLevel::State: return "state";
    }
    return "?";
}

struct Row {
    int slot, vehicle;
    char group;
    int x, action, collision, t_e;
};

}  // namespace

namespace {

// One alley of a run: its scenario's robots and assistance node (a contiguous range of the
// simulation's nodes), its physical world, and what its UART lines report.
struct Alley {
    const Scenario* sc = nullptr;
    size_t first = 0;           // index of its first robot in the simulation; the beacon follows the robots
    size_t n_robots = 0;
    AlleyRunResult res;
    std::unique_ptr<world::AlleyWorld> world;
    std::unique_ptr<world::WorldBinding> binding;
    std::unique_ptr<PositionRecorder> positions;   // positions.svg: the bodies in mm against time
    std::vector<int> world_index;
    std::vector<Row> rows;
    std::vector<int> last_x;
    int escaped = 0, last_slot = 0;
    double done_at = -1;
    fs::path out;               // empty: no files
};

void add_setups(Alley& a, const AlleyRunOptions& o, std::vector<NodeSetup>& setups) {
    const Scenario& sc = *a.sc;
    AlleyRunResult& res = a.res;
    int n_east = 0, n_west = 0;
    for (const auto& r : sc.robots) (r.group == game::Group::kEast ? n_east : n_west)++;
    static_assert(game::kMaxVehicles == core::kMaxGameRobots, "the game and the robot image number robots alike");
    if (n_east + n_west > core::kMaxGameRobots)
        throw SimError(fmt::format("the game numbers at most {} robots (core::kMaxGameRobots)", core::kMaxGameRobots));
    const uint64_t run_seed = game::run_seed(sc.seed, o.run);
    const int L = sc.cells, tau2 = 2 * sc.tau_or_default(), w2 = 2 * sc.w_or_default();

    std::mt19937_64 rng(sc.seed);   // power-on jitter, as alley-sim's
    // A node of this alley: its image, runner and id, and the node block's network settings.
    auto node_setup = [&](core::Role role, const std::string& runner, const std::string& elf, uint16_t id,
                          core::NodeConfig& cfg) {
        NodeSetup s;
        s.runner = o.runner.empty() ? runner : o.runner;
        s.native_role = role;
        s.elf = elf;
        s.node_id = id;
        cfg = core::default_config(role);
        cfg.node_id = id;
        cfg.channel = sc.channel;
        cfg.pan_id = sc.pan_id;
        return s;
    };
    a.first = setups.size();
    a.n_robots = sc.robots.size();
    for (const auto& r : sc.robots) {
        core::NodeConfig cfg;
        NodeSetup s = node_setup(core::Role::Robot, r.runner, o.robot_elf, r.id, cfg);
        cfg.group = r.group;
        cfg.level = o.level ? *o.level : r.level;
        s.eeprom_block = config_block(cfg);
        core::ExperimentConfig e;
        e.L = uint8_t(L);
        e.D = uint8_t(sc.sense_cells);
        e.k = uint16_t(sc.k);
        e.tau2 = uint16_t(tau2);
        e.w2 = uint16_t(w2);
        e.run_seed = run_seed;
        e.n_east = uint8_t(n_east);
        e.n_west = uint8_t(n_west);
        e.queue_order = uint8_t(r.order);
        e.game_index = uint8_t(r.group == game::Group::kEast ? r.order : n_east + r.order);
        e.start_slot = o.start_slot;
        e.state_hops = sc.radio.ideal ? 1 : 32;   // ideal radio: every robot hears every other directly
        if (!core::experiment_fields_valid(e))
            throw SimError(fmt::format("{}: robot {}: the game parameters are out of the firmware's range", sc.source, r.id));
        uint8_t eb[core::kExperimentSize];
        core::encode_experiment(e, eb);
        s.eeprom_extra.emplace_back(core::kExperimentAddress, std::vector<uint8_t>(eb, eb + core::kExperimentSize));
        if (std::find(o.blank_eeprom.begin(), o.blank_eeprom.end(), r.id) != o.blank_eeprom.end()) {
            s.eeprom_block.assign(core::kConfigSize, 0xFF);
            s.eeprom_extra.back().second.assign(core::kExperimentSize, 0xFF);
        }
        s.boot_delay_cycles = rng() % (Simulation::kTimelineHz / 20);
        setups.push_back(std::move(s));
        RobotOutcome out;
        out.id = r.id;
        out.group = r.group == game::Group::kEast ? 'E' : 'W';
        out.order = r.order;
        out.game_index = e.game_index;
        out.level = core::level_name(cfg.level).p;
        out.runner = setups.back().runner;
        res.robots.push_back(out);
    }
    core::NodeConfig cfg;
    NodeSetup b = node_setup(core::Role::Beacon, sc.beacon_runner, o.beacon_elf, sc.beacon_id, cfg);
    b.eeprom_block = config_block(cfg);
    setups.push_back(std::move(b));

    // The world: queues in each group's order.
    world::WorldParams wp;
    wp.cells = L;
    wp.cell_mm = sc.cell_mm;
    wp.body_mm = sc.body_mm;
    wp.ir_noise_mv = sc.ir_noise_mv;
    wp.seed = sc.seed;
    a.world = std::make_unique<world::AlleyWorld>(wp);
    a.world_index.assign(a.n_robots, -1);
    std::vector<size_t> by_order(a.n_robots);
    for (size_t i = 0; i < a.n_robots; ++i) by_order[i] = i;
    std::stable_sort(by_order.begin(), by_order.end(),
                     [&](size_t x, size_t y) { return sc.robots[x].order < sc.robots[y].order; });
    for (size_t i : by_order)
        a.world_index[i] = a.world->add_robot(sc.robots[i].id, sc.robots[i].group == game::Group::kEast
                                                                  ? world::Heading::East
                                                                  : world::Heading::West);
    a.last_x.resize(a.n_robots);
    for (size_t i = 0; i < a.n_robots; ++i) {
        a.last_x[i] = -(sc.robots[i].order + 1);
        a.rows.push_back(Row{0, res.robots[i].game_index, res.robots[i].group, a.last_x[i], 0, 0, 0});
    }
}

// A UART line of one of the alley's nodes: slot records, escapes, the beacon's slot boundaries.
void on_alley_line(Alley& a, const LogLine& l, const AlleyRunOptions& o, size_t local, bool& stop) {
    const Scenario& sc = *a.sc;
    AlleyRunResult& res = a.res;
    if (local == a.n_robots) {   // the assistance node
        unsigned bs = 0;
        if (std::sscanf(l.text.c_str(), "slot %u", &bs) == 1 && l.text.find(' ', 5) == std::string::npos) {
            if (int(bs) >= o.start_slot && a.positions)
                a.positions->on_slot(int(bs) - o.start_slot + 1, double(l.cycle) / Simulation::kTimelineHz);
            // A slot boundary: every robot's world cell must agree with its own x.
            if (int(bs) >= o.start_slot + 1)
                for (size_t i = 0; i < a.n_robots; ++i) {
                    if (res.robots[i].escaped) continue;
                    // How far from its cell's centre the body stands (the firmware's dead reckoning).
                    const world::Robot& body = a.world->robot(a.world_index[i]);
                    if (body.place == world::Place::InAlley) {
                        const double in_cell = body.x_mm - sc.cell_mm * std::floor(body.x_mm / sc.cell_mm);
                        res.robots[i].max_offset_mm = std::max(res.robots[i].max_offset_mm, std::fabs(in_cell - sc.cell_mm / 2));
                    }
                    const int wx = a.world->passed_distance(a.world_index[i]);
                    if (wx != a.last_x[i] && !(wx < 0 && a.last_x[i] < 0)) {
                        ++res.position_mismatches;
                        std::fprintf(stderr, "alley-sim: %s: beacon slot %u: robot %u thinks x=%d, the world has x=%d\n",
                                     sc.name.c_str(), bs, sc.robots[i].id, a.last_x[i], wx);
                    }
                }
        }
        return;
    }
    RobotOutcome& r = res.robots[local];
    int s, x, d, act, te;
    char what[8] = {};
    if (std::sscanf(l.text.c_str(), "slot %d x=%d d=%d a=%d res=%7s te=%d", &s, &x, &d, &act, what, &te) == 6) {
        const std::string res = what;   // ok, blk, col (hit at one end) or col2 (at both ends)
        const int col = res == "col2" ? 2 : res == "col" ? 1 : 0;
        a.rows.push_back(Row{s, r.game_index, r.group, x, act, col, te});
        a.last_x[local] = x;
        ++r.slots_logged;
        r.collisions += unsigned(col);
        a.last_slot = std::max(a.last_slot, s);
        if (x >= sc.cells && !r.escaped) {
            r.escaped = true;
            r.escape_slot = s;
            r.elapsed = te;
            ++a.escaped;
        }
        if (r.slots_logged >= sc.slot_cap) stop = true;
    }
    unsigned es = 0, ete = 0, ec = 0, sent = 0, heard = 0, stack = 0;
    const int got = std::sscanf(l.text.c_str(), "escaped slot %u te=%u collisions=%u sent=%u heard=%u stack_unused=%u",
                                &es, &ete, &ec, &sent, &heard, &stack);
    if (got >= 5) {
        r.sent = sent;
        r.heard = heard;
        if (got == 6 && r.runner != "native") r.stack_unused = int(stack);   // the stack paint is the AVR's
    }
}

// The trace in the model runner's format and order (slot, then vehicle).
std::string trace_csv(Alley& a, const AlleyRunOptions& o) {
    const Scenario& sc = *a.sc;
    int n_east = 0, n_west = 0;
    for (const auto& r : sc.robots) (r.group == game::Group::kEast ? n_east : n_west)++;
    const uint64_t run_seed = game::run_seed(sc.seed, o.run);
    std::stable_sort(a.rows.begin(), a.rows.end(),
                     [](const Row& x, const Row& y) { return x.slot != y.slot ? x.slot < y.slot : x.vehicle < y.vehicle; });
    const core::InfoLevel lvl = o.level ? *o.level : (sc.robots.empty() ? core::InfoLevel::NoComm : sc.robots[0].level);
    std::string csv = fmt::format(
        "# alley trace v1: policy={} L={} k={} D={} tau={} w={} east={} west={} seed={} run={} run_seed={} cap={}\n",
        policy_of(lvl), sc.cells, sc.k, sc.sense_cells, half(2 * sc.tau_or_default()), half(2 * sc.w_or_default()),
        n_east, n_west, sc.seed, o.run, run_seed, sc.slot_cap);
    csv += "slot,vehicle,group,x,action,collision,t_e\n";
    for (const Row& r : a.rows)
        csv += fmt::format("{},{},{},{},{},{},{}\n", r.slot, r.vehicle, r.group, r.x, r.action, r.collision, r.t_e);
    return csv;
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
    // Which alley, and which of its nodes, each simulation node is.
    std::map<uint16_t, std::pair<size_t, size_t>> owner_of_id;
    for (size_t k = 0; k < alleys.size(); ++k)
        for (size_t j = 0; j <= alleys[k].n_robots; ++j) {
            const uint16_t id = setups[alleys[k].first + j].node_id;
            if (!owner_of_id.emplace(id, std::make_pair(k, j)).second)
                throw SimError(fmt::format("node id {} is used in two alleys of one run", id));
        }

    Simulation simulation(setups, std::min<uint32_t>(o.quantum_us, RadioWorld::kMaxQuantumUs));
    RadioSetup rs;
    const Scenario& first = scenarios.front();
    rs.medium.seed = first.seed;
    if (!first.radio.ideal) {
        rs.medium.path_loss_exponent = first.radio.path_loss_exponent;
        rs.medium.ref_loss_db = first.radio.reference_loss_db;
        rs.medium.extra_loss = first.radio.extra_loss;
    }
    for (size_t k = 0; k < alleys.size(); ++k) {
        const size_t n = alleys[k].n_robots + 1;
        // Ideal: every node a metre or so from the others; else 5 m apart in a line. Alleys 1 km apart.
        auto pos = scenarios[k].radio.ideal ? RadioWorld::grid(n, 1.0) : RadioWorld::line(n, 5.0);
        for (auto& p : pos) p.y += 1000.0 * double(k);
        rs.positions.insert(rs.positions.end(), pos.begin(), pos.end());
    }
    if (!o.out_dir.empty()) {
        fs::create_directories(o.out_dir);
        rs.pcap_path = (fs::path(o.out_dir) / "radio.pcap").string();
        for (size_t k = 0; k < alleys.size(); ++k) {
            alleys[k].out = alleys.size() == 1 ? fs::path(o.out_dir) : fs::path(o.out_dir) / fmt::format("alley-{}", k);
            fs::create_directories(alleys[k].out);
        }
    }
    RadioWorld radio(simulation, rs);

    for (auto& a : alleys) {
        a.binding = std::make_unique<world::WorldBinding>(*a.world);
        a.positions = std::make_unique<PositionRecorder>(*a.world);
        for (size_t i = 0; i < a.n_robots; ++i) a.binding->attach(a.world_index[i], simulation.base(a.first + i));
    }
    // Radio on: in how many quanta a node's radio listened at the quantum's end. Its state
    // changes only while its node runs, so the quanta in between are counted when it runs
    // again (or every few thousand quanta), from the quanta's times.
    std::vector<uint64_t> radio_on_quanta(setups.size(), 0);
    std::vector<uint64_t> listening_from(setups.size(), UINT64_MAX);   // per node, since counted_to
    std::vector<uint64_t> counted_to(setups.size(), 0);                // quanta counted so far, per node
    std::vector<uint64_t> quantum_ns;                                   // the ends of quanta first_quantum..
    uint64_t quanta = 0, first_quantum = 0;
    auto count_radio_on = [&](size_t i, uint64_t upto) {
        const uint64_t from = counted_to[i];
        const auto begin = quantum_ns.begin() + long(from - first_quantum), end = quantum_ns.begin() + long(upto - first_quantum);
        radio_on_quanta[i] += uint64_t(end - std::lower_bound(begin, end, listening_from[i]));
        counted_to[i] = upto;
    };
    auto count_all_radio_on = [&] {
        for (size_t i = 0; i < setups.size(); ++i) count_radio_on(i, quanta);
        quantum_ns.clear();
        first_quantum = quanta;
    };
    simulation.on_quantum = [&](double now_s, double dt) {
        for (auto& a : alleys) {
            a.binding->tick(dt);
            a.positions->on_quantum(now_s);
        }
        quantum_ns.push_back(uint64_t(now_s * 1e9));
        for (size_t i : simulation.ran_last_quantum()) {
            count_radio_on(i, quanta);   // the quanta before this one, in the state it had
            listening_from[i] = radio.radio(i).listening_from();
        }
        ++quanta;
        if (quantum_ns.size() >= 8192) count_all_radio_on();
    };

    std::unique_ptr<std::ofstream> all;
    std::map<uint16_t, std::unique_ptr<std::ofstream>> per_node;
    if (!o.out_dir.empty()) {
        all = std::make_unique<std::ofstream>(fs::path(o.out_dir) / "uart.log");
        for (const auto& a : alleys)
            for (size_t j = 0; j <= a.n_robots; ++j) {
                const uint16_t id = setups[a.first + j].node_id;
                per_node[id] = std::make_unique<std::ofstream>(a.out / fmt::format("node-{}.log", id));
            }
    }
    bool stop = false;
    simulation.on_line = [&](const LogLine& l) {
        const std::string text = simulation.format_line(l);
        if (o.print_lines) std::fputs((text + "\n").c_str(), stdout);
        if (all) *all << text << '\n';
        if (auto it = per_node.find(l.node_id); it != per_node.end()) *it->second << text << '\n';
        if (auto it = owner_of_id.find(l.node_id); it != owner_of_id.end())
            on_alley_line(alleys[it->second.first], l, o, it->second.second, stop);
    };

    double limit = 0;
    size_t total_robots = 0;
    for (const auto& sc : scenarios) {
        limit = std::max(limit, o.duration_s > 0 ? o.duration_s : sc.time_limit_s);
        total_robots += sc.robots.size();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    double t = 0;
    double next_progress = 0;
    while (t < limit && !stop) {
        t = std::min(limit, t + 1.0);
        simulation.run(t);
        bool finished = true;
        int escaped = 0, slot = 0;
        for (auto& a : alleys) {
            if (a.escaped == int(a.n_robots) && a.done_at < 0) a.done_at = t;
            // Each alley runs on for its last escape report and radio-off.
            finished = finished && a.done_at >= 0 && t >= a.done_at + kSlotS + 0.5;
            escaped += a.escaped;
            slot = std::max(slot, a.last_slot);
        }
        if (finished) break;
        if (o.progress && t >= next_progress) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "\ralley-sim: %s: %.0f s simulated, slot %d, %d/%zu escaped, %.0fx real time   ",
                         alleys.size() == 1 ? first.name.c_str() : fmt::format("{} alleys", alleys.size()).c_str(), t,
                         slot, escaped, total_robots, wall > 0 ? t / wall : 0.0);
            next_progress = t + 10;
        }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    count_all_radio_on();
    if (o.progress) std::fprintf(stderr, "\n");
    radio.flush();

    std::vector<AlleyRunResult> results;
    for (auto& a : alleys) {
        const Scenario& sc = *a.sc;
        AlleyRunResult& res = a.res;
        res.wall_s = wall_s;
        res.cpu_s = cpu_s;
        res.simulated_s = t;
        res.slots = a.last_slot;
        res.all_escaped = a.escaped == int(a.n_robots);
        for (size_t i = 0; i < a.n_robots; ++i) {
            auto& n = simulation.base(a.first + i);
            const double ran = double(n.global_cycle() - n.boot_cycle());
            res.robots[i].cpu_awake = ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0;
            res.robots[i].radio_on = quanta ? double(radio_on_quanta[a.first + i]) / double(quanta) : 0.0;
            if (n.state() != Node::State::Running)
                std::fprintf(stderr, "alley-sim: robot %u %s\n", sc.robots[i].id, n.stop_reason().c_str());
        }
        res.trace_csv = trace_csv(a, o);

        if (!a.out.empty()) {
            std::ofstream(a.out / "trace.csv") << res.trace_csv;
            std::ofstream(a.out / "space-time.svg") << space_time_svg(parse_trace(res.trace_csv, "trace.csv"));
            std::ofstream(a.out / "positions.csv") << a.positions->csv();
            std::ofstream(a.out / "positions.svg") << a.positions->svg(
                fmt::format("body positions: {}, seed {} run {} (x = bumper contact)", sc.name, sc.seed, o.run));
            std::string json = fmt::format(
                "{{\n  \"scenario\": \"{}\",\n  \"seed\": {},\n  \"run\": {},\n  \"run_seed\": {},\n  \"all_escaped\": {},\n"
                "  \"slots\": {},\n  \"simulated_s\": {:.1f},\n  \"wall_s\": {:.3f},\n  \"speed\": {:.1f},\n"
                "  \"position_mismatches\": {},\n  \"robots\": [\n",
                sc.name, sc.seed, o.run, game::run_seed(sc.seed, o.run), res.all_escaped ? "true" : "false", res.slots,
                res.simulated_s, res.wall_s, res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0,
                res.position_mismatches);
            for (size_t i = 0; i < a.n_robots; ++i) {
                const RobotOutcome& r = res.robots[i];
                json += fmt::format(
                    "    {{\"id\": {}, \"group\": \"{}\", \"order\": {}, \"vehicle\": {}, \"level\": \"{}\", \"runner\": \"{}\", \"escaped\": {}, "
                    "\"escape_slot\": {}, \"elapsed\": {}, \"collisions\": {}, \"states_sent\": {}, \"states_heard\": {}, "
                    "\"cpu_awake\": {:.4f}, \"radio_on\": {:.4f}, \"stack_unused_bytes\": {}, \"max_offset_mm\": {:.1f}, \"radio\": {}}}{}\n",
                    r.id, r.group, r.order, r.game_index, r.level, r.runner, r.escaped ? "true" : "false", r.escape_slot,
                    r.elapsed, r.collisions, r.sent, r.heard, r.cpu_awake, r.radio_on, r.stack_unused,
                    r.max_offset_mm, radio.counters_json(a.first + i), i + 1 < a.n_robots ? "," : "");
            }
            json += "  ]\n}\n";
            std::ofstream(a.out / "summary.json") << json;
            std::ofstream(a.out / "summary.txt") << format_table(sc, res);
        }
        results.push_back(std::move(res));
    }
    return results;
}

std::vector<Scenario> side_by_side(const Scenario& sc, int n) {
    if (n < 1 || n > 16) throw SimError(fmt::format("{} copies of an alley: 1 to 16 (one radio channel each)", n));
    std::vector<Scenario> out;
    for (int k = 0; k < n; ++k) {
        Scenario c = sc;
        if (k) {
            const uint32_t shift = 1000u * uint32_t(k);
            for (auto& r : c.robots) {
                if (r.id + shift > 0xFFFDu) throw SimError(fmt::format("robot id {} + {} is out of range", r.id, shift));
                r.id = uint16_t(r.id + shift);
            }
            if (c.beacon_id + shift > 0xFFFDu) throw SimError("the assistance node's id is out of range for the copies");
            c.beacon_id = uint16_t(c.beacon_id + shift);
            c.seed = sc.seed + uint64_t(k);
            c.channel = uint8_t(11 + (sc.channel - 11 + k) % 16);
            c.name = fmt::format("{}#{}", sc.name, k);
        }
        out.push_back(std::move(c));
    }
    return out;
}

std::string format_table(const Scenario& sc, const AlleyRunResult& r) {
    std::string s = fmt::format("{}: {} robots, {}, {} slots, {:.0f} simulated s in {:.1f} wall s ({:.0f}x real time)\n",
                                sc.name, r.robots.size(), r.all_escaped ? "all escaped" : "NOT all escaped", r.slots,
                                r.simulated_s, r.wall_s, r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0);
    s += "robot group order level     escaped  elapsed  collisions  sent  heard  cpu-awake  radio-on  stack-unused\n";
    for (const auto& x : r.robots)
        s += fmt::format("{:>5} {:>5} {:>5} {:<9} {:>7}  {:>7}  {:>10}  {:>4}  {:>5}  {:>8.2f}%  {:>7.1f}%  {:>10}\n",
                         x.id, x.group, x.order, x.level, x.escaped ? fmt::format("slot {}", x.escape_slot) : "no",
                         x.escaped ? fmt::format("{}", x.elapsed) : "-", x.collisions, x.sent, x.heard,
                         100 * x.cpu_awake, 100 * x.radio_on,
                         x.escaped && x.stack_unused >= 0 ? fmt::format("{} B", x.stack_unused) : "-");
    if (r.position_mismatches) s += fmt::format("WARNING: {} world/robot position mismatches\n", r.position_mismatches);
    return s;
}

}  // namespace sim
