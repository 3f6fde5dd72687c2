// A scenario's alley as simulation nodes and a physical world: each node with the EEPROM
// blocks provision/ gives it (as alley flash writes them), the bodies in their queues.
#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "game/world.hpp"
#include "provision/node_eeprom.hpp"
#include "run/alley.hpp"

namespace sim {

namespace {

// A node of this alley: its image, runner and id, and the EEPROM blocks it boots from.
NodeSetup node_setup(const AlleyRunOptions& o, const NodeEeprom& n, const std::string& runner,
                     const std::string& elf) {
    NodeSetup s;
    s.runner = o.runner.empty() ? runner : o.runner;
    s.native_role = n.role;
    s.elf = elf;
    s.node_id = n.id;
    const auto blocks = n.blocks();
    s.eeprom_block = blocks.front().second;   // the node block, at core::kConfigAddress
    for (size_t i = 1; i < blocks.size(); ++i) s.eeprom_extra.push_back(blocks[i]);
    if (std::find(o.corrupt_eeprom.begin(), o.corrupt_eeprom.end(), n.id) != o.corrupt_eeprom.end())
        s.eeprom_block[2] ^= 0x5A;   // as alley-sim --corrupt-eeprom on plain nodes: the CRC fails
    for (const auto& u : o.uart_input)
        if (u.id == n.id) s.uart_input.emplace_back(u.at_s, u.bytes);
    if (std::find(o.blank_eeprom.begin(), o.blank_eeprom.end(), n.id) != o.blank_eeprom.end()) {
        s.eeprom_block.assign(s.eeprom_block.size(), 0xFF);
        for (auto& b : s.eeprom_extra) b.second.assign(b.second.size(), 0xFF);
    }
    return s;
}

RobotOutcome outcome_of(const ScenarioRobot& r, const NodeEeprom& n, const std::string& runner) {
    RobotOutcome out;
    out.id = r.id;
    out.group = game::group_letter(r.group);
    out.order = r.order;
    out.game_index = n.experiment->game_index;
    out.level = core::level_name(n.node.level).p;
    out.runner = runner;
    return out;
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
    a.rebooted.assign(a.n_robots, false);
    for (size_t i = 0; i < a.n_robots; ++i) {
        a.last_x[i] = -(sc.robots[i].order + 1);
        a.rows.push_back(TraceRow{0, int(a.res.robots[i].id), a.res.robots[i].group, a.last_x[i], 0, 0, 0});
    }
}

}  // namespace

void add_setups(Alley& a, const AlleyRunOptions& o, std::vector<NodeSetup>& setups) {
    const Scenario& sc = *a.sc;
    static_assert(game::kMaxVehicles == core::kMaxGameRobots, "the game and the robot image number robots alike");
    ProvisionOptions po;
    po.run = o.run;
    po.start_slot = o.start_slot;
    po.level = o.level;
    const std::vector<NodeEeprom> nodes = scenario_eeproms(sc, po);
    std::mt19937_64 rng(sc.seed);   // power-on jitter, as alley-sim's
    a.first = setups.size();
    a.n_robots = sc.robots.size();
    for (const NodeEeprom& n : nodes) {
        if (n.role == core::Role::Beacon) continue;
        const ScenarioRobot& r = sc.robots[size_t(n.robot)];
        NodeSetup s = node_setup(o, n, r.runner, o.robot_elf);
        s.boot_delay_cycles = rng() % (Simulation::kTimelineHz / 20);
        a.res.robots.push_back(outcome_of(r, n, s.runner));
        setups.push_back(std::move(s));
    }
    setups.push_back(node_setup(o, nodes.back(), sc.beacon_runner, o.beacon_elf));
    build_world(a);
}

}  // namespace sim
