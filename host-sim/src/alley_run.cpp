#include "alley_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>

#include "core/experiment_config.hpp"
#include "game/world.hpp"
#include "monte_carlo.hpp"
#include "radio_world.hpp"
#include "simulation.hpp"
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

AlleyRunResult run_alley(const Scenario& sc, const AlleyRunOptions& o) {
    AlleyRunResult res;
    int n_east = 0, n_west = 0;
    for (const auto& r : sc.robots) (r.group == core::Group::East ? n_east : n_west)++;
    static_assert(game::kMaxVehicles == core::kMaxGameRobots, "the game and the robot image number robots alike");
    if (n_east + n_west > core::kMaxGameRobots)
        throw SimError(fmt::format("the game numbers at most {} robots (core::kMaxGameRobots)", core::kMaxGameRobots));
    const uint64_t run_seed = model::run_seed(sc.seed, o.run);
    const int L = sc.cells, tau2 = 2 * sc.tau_or_default(), w2 = 2 * sc.w_or_default();

    std::mt19937_64 rng(sc.seed);   // power-on jitter, as alley-sim's
    std::vector<NodeSetup> setups;
    for (const auto& r : sc.robots) {
        NodeSetup s;
        s.elf = o.robot_elf;
        s.node_id = r.id;
        core::NodeConfig cfg = core::default_config(core::Role::Robot);
        cfg.node_id = r.id;
        cfg.group = r.group;
        cfg.level = o.level ? *o.level : r.level;
        cfg.channel = sc.channel;
        cfg.pan_id = sc.pan_id;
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
        e.game_index = uint8_t(r.group == core::Group::East ? r.order : n_east + r.order);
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
        out.group = r.group == core::Group::East ? 'E' : 'W';
        out.order = r.order;
        out.game_index = e.game_index;
        out.level = core::level_name(cfg.level).p;
        res.robots.push_back(out);
    }
    {
        NodeSetup b;
        b.elf = o.beacon_elf;
        b.node_id = sc.beacon_id;
        core::NodeConfig cfg = core::default_config(core::Role::Beacon);
        cfg.node_id = sc.beacon_id;
        cfg.channel = sc.channel;
        cfg.pan_id = sc.pan_id;
        b.eeprom_block = config_block(cfg);
        setups.push_back(std::move(b));
    }
    const size_t n_robots = sc.robots.size();

    Simulation simulation(setups, std::min<uint32_t>(o.quantum_us, RadioWorld::kMaxQuantumUs));
    RadioSetup rs;
    rs.medium.seed = sc.seed;
    if (sc.radio.ideal) {
        rs.positions = RadioWorld::grid(setups.size(), 1.0);   // every node a metre or so from the others
    } else {
        rs.medium.path_loss_exponent = sc.radio.path_loss_exponent;
        rs.medium.ref_loss_db = sc.radio.reference_loss_db;
        rs.medium.extra_loss = sc.radio.extra_loss;
        rs.positions = RadioWorld::line(setups.size(), 5.0);
    }
    if (!o.out_dir.empty()) {
        fs::create_directories(o.out_dir);
        rs.pcap_path = (fs::path(o.out_dir) / "radio.pcap").string();
    }
    RadioWorld radio(simulation, rs);

    world::WorldParams wp;
    wp.cells = L;
    wp.cell_mm = sc.cell_mm;
    wp.body_mm = sc.body_mm;
    wp.ir_noise_mv = sc.ir_noise_mv;
    wp.seed = sc.seed;
    world::AlleyWorld alley(wp);
    std::vector<int> world_index(n_robots, -1);
    {
        std::vector<size_t> by_order(n_robots);
        for (size_t i = 0; i < n_robots; ++i) by_order[i] = i;
        std::stable_sort(by_order.begin(), by_order.end(),
                         [&](size_t a, size_t b) { return sc.robots[a].order < sc.robots[b].order; });
        for (size_t i : by_order)
            world_index[i] = alley.add_robot(sc.robots[i].id, sc.robots[i].group == core::Group::East
                                                                  ? world::Heading::East
                                                                  : world::Heading::West);
    }
    world::WorldBinding binding(alley);
    for (size_t i = 0; i < n_robots; ++i) binding.attach(world_index[i], simulation.node(i));
    std::vector<uint64_t> radio_on_quanta(setups.size(), 0);
    uint64_t quanta = 0;
    simulation.on_quantum = [&](double now_s, double dt) {
        binding.tick(dt);
        ++quanta;
        const uint64_t ns = uint64_t(now_s * 1e9);
        for (size_t i = 0; i < setups.size(); ++i) radio_on_quanta[i] += radio.radio(i).listening(ns) ? 1 : 0;
    };

    std::unique_ptr<std::ofstream> all;
    std::map<uint16_t, std::unique_ptr<std::ofstream>> per_node;
    if (!o.out_dir.empty()) {
        all = std::make_unique<std::ofstream>(fs::path(o.out_dir) / "uart.log");
        for (const auto& s : setups)
            per_node[s.node_id] = std::make_unique<std::ofstream>(fs::path(o.out_dir) / fmt::format("node-{}.log", s.node_id));
    }
    std::map<uint16_t, size_t> robot_of_id;
    for (size_t i = 0; i < n_robots; ++i) robot_of_id[sc.robots[i].id] = i;
    std::vector<Row> rows;
    std::vector<int> last_x(n_robots);
    for (size_t i = 0; i < n_robots; ++i) {
        last_x[i] = -(sc.robots[i].order + 1);
        rows.push_back(Row{0, res.robots[i].game_index, res.robots[i].group, last_x[i], 0, 0, 0});
    }
    int escaped = 0, last_slot = 0;
    bool stop = false;
    simulation.on_line = [&](const LogLine& l) {
        const std::string text = simulation.format_line(l);
        if (o.print_lines) std::fputs((text + "\n").c_str(), stdout);
        if (all) *all << text << '\n';
        if (auto it = per_node.find(l.node_id); it != per_node.end()) *it->second << text << '\n';
        if (l.node_id == sc.beacon_id) {
            unsigned bs = 0;
            if (std::sscanf(l.text.c_str(), "slot %u", &bs) == 1 && l.text.find(' ', 5) == std::string::npos) {
                // A slot boundary: every robot's world cell must agree with its own x.
                if (int(bs) >= o.start_slot + 1)
                    for (size_t i = 0; i < n_robots; ++i) {
                        if (res.robots[i].escaped) continue;
                        const int wx = alley.passed_distance(world_index[i]);
                        if (wx != last_x[i] && !(wx < 0 && last_x[i] < 0)) {
                            ++res.position_mismatches;
                            std::fprintf(stderr, "alley-sim: beacon slot %u: robot %u thinks x=%d, the world has x=%d\n",
                                         bs, sc.robots[i].id, last_x[i], wx);
                        }
                    }
            }
            return;
        }
        auto it = robot_of_id.find(l.node_id);
        if (it == robot_of_id.end()) return;
        RobotOutcome& r = res.robots[it->second];
        int s, x, d, a, te;
        char what[8] = {};
        if (std::sscanf(l.text.c_str(), "slot %d x=%d d=%d a=%d res=%7s te=%d", &s, &x, &d, &a, what, &te) == 6) {
            const bool col = std::string(what) == "col";
            rows.push_back(Row{s, r.game_index, r.group, x, a, col ? 1 : 0, te});
            last_x[it->second] = x;
            ++r.slots_logged;
            r.collisions += col ? 1 : 0;
            last_slot = std::max(last_slot, s);
            if (x >= L && !r.escaped) {
                r.escaped = true;
                r.escape_slot = s;
                r.elapsed = te;
                ++escaped;
            }
            if (r.slots_logged >= sc.slot_cap) stop = true;
        }
        unsigned es = 0, ete = 0, ec = 0, sent = 0, heard = 0, stack = 0;
        const int got = std::sscanf(l.text.c_str(), "escaped slot %u te=%u collisions=%u sent=%u heard=%u stack_unused=%u",
                                    &es, &ete, &ec, &sent, &heard, &stack);
        if (got >= 5) {
            r.sent = sent;
            r.heard = heard;
            if (got == 6) r.stack_unused = int(stack);
        }
    };

    const double limit = o.duration_s > 0 ? o.duration_s : sc.time_limit_s;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    double t = 0, done_at = -1;
    double next_progress = 0;
    while (t < limit && !stop) {
        t = std::min(limit, t + 1.0);
        simulation.run(t);
        if (escaped == int(n_robots) && done_at < 0) done_at = t;
        if (done_at >= 0 && t >= done_at + kSlotS + 0.5) break;   // the last escape report and radio-off
        if (o.progress && t >= next_progress) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "\ralley-sim: %s: %.0f s simulated, slot %d, %d/%zu escaped, %.0fx real time   ",
                         sc.name.c_str(), t, last_slot, escaped, n_robots, wall > 0 ? t / wall : 0.0);
            next_progress = t + 10;
        }
    }
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    res.simulated_s = t;
    res.slots = last_slot;
    res.all_escaped = escaped == int(n_robots);
    if (o.progress) std::fprintf(stderr, "\n");
    radio.flush();

    for (size_t i = 0; i < n_robots; ++i) {
        auto& n = simulation.base(i);
        const double ran = double(n.global_cycle() - n.boot_cycle());
        res.robots[i].cpu_awake = ran > 0 ? 1.0 - double(n.sleep_cycles()) / ran : 0.0;
        res.robots[i].radio_on = quanta ? double(radio_on_quanta[i]) / double(quanta) : 0.0;
        if (n.state() != Node::State::Running)
            std::fprintf(stderr, "alley-sim: robot %u %s\n", sc.robots[i].id, n.stop_reason().c_str());
    }

    // The trace, in the model runner's format and order (slot, then vehicle).
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Row& a, const Row& b) { return a.slot != b.slot ? a.slot < b.slot : a.vehicle < b.vehicle; });
    const core::InfoLevel lvl = o.level ? *o.level : (sc.robots.empty() ? core::InfoLevel::NoComm : sc.robots[0].level);
    std::string csv = fmt::format(
        "# alley trace v1: policy={} L={} k={} D={} tau={} w={} east={} west={} seed={} run={} run_seed={} cap={}\n",
        policy_of(lvl), L, sc.k, sc.sense_cells, half(tau2), half(w2), n_east, n_west, sc.seed, o.run, run_seed,
        sc.slot_cap);
    csv += "slot,vehicle,group,x,action,collision,t_e\n";
    for (const Row& r : rows)
        csv += fmt::format("{},{},{},{},{},{},{}\n", r.slot, r.vehicle, r.group, r.x, r.action, r.collision, r.t_e);
    res.trace_csv = csv;

    if (!o.out_dir.empty()) {
        std::ofstream(fs::path(o.out_dir) / "trace.csv") << csv;
        std::string json = fmt::format(
            "{{\n  \"scenario\": \"{}\",\n  \"seed\": {},\n  \"run\": {},\n  \"run_seed\": {},\n  \"all_escaped\": {},\n"
            "  \"slots\": {},\n  \"simulated_s\": {:.1f},\n  \"wall_s\": {:.3f},\n  \"speed\": {:.1f},\n"
            "  \"position_mismatches\": {},\n  \"robots\": [\n",
            sc.name, sc.seed, o.run, run_seed, res.all_escaped ? "true" : "false", res.slots, res.simulated_s, res.wall_s,
            res.wall_s > 0 ? res.simulated_s / res.wall_s : 0.0, res.position_mismatches);
        for (size_t i = 0; i < n_robots; ++i) {
            const RobotOutcome& r = res.robots[i];
            json += fmt::format(
                "    {{\"id\": {}, \"group\": \"{}\", \"order\": {}, \"vehicle\": {}, \"level\": \"{}\", \"escaped\": {}, "
                "\"escape_slot\": {}, \"elapsed\": {}, \"collisions\": {}, \"states_sent\": {}, \"states_heard\": {}, "
                "\"cpu_awake\": {:.4f}, \"radio_on\": {:.4f}, \"stack_unused_bytes\": {}, \"radio\": {}}}{}\n",
                r.id, r.group, r.order, r.game_index, r.level, r.escaped ? "true" : "false", r.escape_slot, r.elapsed,
                r.collisions, r.sent, r.heard, r.cpu_awake, r.radio_on, r.stack_unused, radio.counters_json(i),
                i + 1 < n_robots ? "," : "");
        }
        json += "  ]\n}\n";
        std::ofstream(fs::path(o.out_dir) / "summary.json") << json;
        std::ofstream(fs::path(o.out_dir) / "summary.txt") << format_table(sc, res);
    }
    return res;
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
                         100 * x.cpu_awake, 100 * x.radio_on, x.escaped ? fmt::format("{} B", x.stack_unused) : "-");
    if (r.position_mismatches) s += fmt::format("WARNING: {} world/robot position mismatches\n", r.position_mismatches);
    return s;
}

}  // namespace sim
