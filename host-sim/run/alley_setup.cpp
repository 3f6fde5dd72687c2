// A scenario's alley as simulation nodes and a physical world: the node and experiment
// EEPROM blocks each robot boots from, the assistance node, the bodies in their queues.
#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "core/experiment_config.hpp"
#include "game/run_seed.hpp"
#include "game/world.hpp"
#include "run/alley.hpp"

namespace sim {

namespace {

struct GroupSizes {
    int east = 0, west = 0;
};

GroupSizes group_sizes(const Scenario& sc) {
    GroupSizes g;
    for (const auto& r : sc.robots) (r.group == game::Group::kEast ? g.east : g.west)++;
    return g;
}

// A node of this alley: its image, runner and id, and the node block's network settings.
NodeSetup node_setup(const Scenario& sc, const AlleyRunOptions& o, core::Role role, const std::string& runner,
                     const std::string& elf, uint16_t id, core::NodeConfig& cfg) {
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
}

// The experiment block robot `r` reads its game from.
core::ExperimentConfig experiment_of(const Scenario& sc, const AlleyRunOptions& o, const ScenarioRobot& r,
                                     GroupSizes g) {
    core::ExperimentConfig e;
    e.L = uint8_t(sc.cells);
    e.D = uint8_t(sc.sense_cells);
    e.k = uint16_t(sc.k);
    e.tau2 = uint16_t(2 * sc.tau_or_default());
    e.w2 = uint16_t(2 * sc.w_or_default());
    e.run_seed = game::run_seed(sc.seed, o.run);
    e.n_east = uint8_t(g.east);
    e.n_west = uint8_t(g.west);
    e.queue_order = uint8_t(r.order);
    e.game_index = uint8_t(r.group == game::Group::kEast ? r.order : g.east + r.order);
    e.start_slot = o.start_slot;
    e.state_hops = sc.radio.ideal ? 1 : 32;   // ideal radio: every robot hears every other directly
    if (!core::experiment_fields_valid(e))
        throw SimError(fmt::format("{}: robot {}: the game parameters are out of the firmware's range", sc.source, r.id));
    return e;
}

NodeSetup robot_setup(const Scenario& sc, const AlleyRunOptions& o, const ScenarioRobot& r, GroupSizes g,
                      RobotOutcome& out) {
    core::NodeConfig cfg;
    NodeSetup s = node_setup(sc, o, core::Role::Robot, r.runner, o.robot_elf, r.id, cfg);
    cfg.group = r.group;
    cfg.level = o.level ? *o.level : r.level;
    s.eeprom_block = config_block(cfg);
    const core::ExperimentConfig e = experiment_of(sc, o, r, g);
    uint8_t eb[core::kExperimentSize];
    core::encode_experiment(e, eb);
    s.eeprom_extra.emplace_back(core::kExperimentAddress, std::vector<uint8_t>(eb, eb + core::kExperimentSize));
    if (std::find(o.blank_eeprom.begin(), o.blank_eeprom.end(), r.id) != o.blank_eeprom.end()) {
        s.eeprom_block.assign(core::kConfigSize, 0xFF);
        s.eeprom_extra.back().second.assign(core::kExperimentSize, 0xFF);
    }
    out.id = r.id;
    out.group = game::group_letter(r.group);
    out.order = r.order;
    out.game_index = e.game_index;
    out.level = core::level_name(cfg.level).p;
    out.runner = s.runner;
    return s;
}

// The world: queues in each group's order.
void build_world(Alley& a) {
    const Scenario& sc = *a.sc;
    world::WorldParams wp;
    wp.cells = sc.cells;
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
        a.rows.push_back(TraceRow{0, a.res.robots[i].game_index, a.res.robots[i].group, a.last_x[i], 0, 0, 0});
    }
}

}  // namespace

void add_setups(Alley& a, const AlleyRunOptions& o, std::vector<NodeSetup>& setups) {
    const Scenario& sc = *a.sc;
    const GroupSizes g = group_sizes(sc);
    static_assert(game::kMaxVehicles == core::kMaxGameRobots, "the game and the robot image number robots alike");
    if (g.east + g.west > core::kMaxGameRobots)
        throw SimError(fmt::format("the game numbers at most {} robots (core::kMaxGameRobots)", core::kMaxGameRobots));
    std::mt19937_64 rng(sc.seed);   // power-on jitter, as alley-sim's
    a.first = setups.size();
    a.n_robots = sc.robots.size();
    for (const auto& r : sc.robots) {
        RobotOutcome out;
        NodeSetup s = robot_setup(sc, o, r, g, out);
        s.boot_delay_cycles = rng() % (Simulation::kTimelineHz / 20);
        setups.push_back(std::move(s));
        a.res.robots.push_back(out);
    }
    core::NodeConfig cfg;
    NodeSetup b = node_setup(sc, o, core::Role::Beacon, sc.beacon_runner, o.beacon_elf, sc.beacon_id, cfg);
    b.eeprom_block = config_block(cfg);
    setups.push_back(std::move(b));
    build_world(a);
}

}  // namespace sim
