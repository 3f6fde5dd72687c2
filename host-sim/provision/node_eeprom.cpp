#include "provision/node_eeprom.hpp"

#include <fmt/format.h>

#include "core/frame_counter.hpp"
#include "game/run_seed.hpp"
#include "provision/key_file.hpp"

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

core::NodeConfig node_block(const Scenario& sc, core::Role role, uint16_t id) {
    core::NodeConfig cfg = core::default_config(role);
    cfg.node_id = id;
    cfg.channel = sc.channel;
    cfg.pan_id = sc.pan_id;
    return cfg;
}

// The experiment block robot `r` reads its game from.
core::ExperimentConfig experiment_of(const Scenario& sc, const ProvisionOptions& o, const ScenarioRobot& r,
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
    const bool fits = sc.cells <= 255 && sc.sense_cells <= 255 && sc.k >= 0 && sc.k <= 0xFFFF &&
                      2 * sc.tau_or_default() <= 0xFFFF && 2 * sc.w_or_default() <= 0xFFFF;
    if (!fits || !core::experiment_fields_valid(e))
        throw ScenarioError(fmt::format("{}: robot {}: the game parameters are out of the firmware's range "
                                        "(L 2..120, D 1..L, k <= 1000, tau <= 4000, w 1..256)",
                                        sc.source, r.id));
    return e;
}

}  // namespace

std::vector<std::pair<uint16_t, std::vector<uint8_t>>> NodeEeprom::blocks() const {
    std::vector<std::pair<uint16_t, std::vector<uint8_t>>> out;
    uint8_t nb[core::kConfigSize];
    core::encode_config(node, nb);
    out.emplace_back(core::kConfigAddress, std::vector<uint8_t>(nb, nb + core::kConfigSize));
    if (experiment) {
        uint8_t eb[core::kExperimentSize];
        core::encode_experiment(*experiment, eb);
        out.emplace_back(core::kExperimentAddress, std::vector<uint8_t>(eb, eb + core::kExperimentSize));
    }
    if (key) {
        uint8_t kb[core::kKeyStoreSize];
        core::encode_key_store(*key, kb);
        out.emplace_back(core::kKeyStoreAddress, std::vector<uint8_t>(kb, kb + core::kKeyStoreSize));
    }
    if (key && counter_start) {
        uint8_t cb[core::kFrameCounterRecordSize];
        core::encode_counter_record(*counter_start, cb);
        out.emplace_back(core::kFrameCounterAddress, std::vector<uint8_t>(cb, cb + core::kFrameCounterRecordSize));
    }
    return out;
}

std::vector<NodeEeprom> scenario_eeproms(const Scenario& sc, const ProvisionOptions& o) {
    const GroupSizes g = group_sizes(sc);
    if (g.east + g.west > core::kMaxGameRobots)
        throw ScenarioError(fmt::format("{}: {} robots: the game numbers at most {} (core::kMaxGameRobots)",
                                        sc.source, g.east + g.west, core::kMaxGameRobots));
    std::optional<core::KeyStore> key = o.key;
    if (!key && !sc.keys.empty()) key = load_key_file(sc.keys).store;
    std::vector<NodeEeprom> out;
    for (size_t i = 0; i < sc.robots.size(); ++i) {
        const ScenarioRobot& r = sc.robots[i];
        NodeEeprom n;
        n.id = r.id;
        n.role = core::Role::Robot;
        n.robot = int(i);
        n.node = node_block(sc, core::Role::Robot, r.id);
        n.node.group = r.group;
        n.node.level = o.level ? *o.level : r.level;
        n.experiment = experiment_of(sc, o, r, g);
        n.key = key;
        n.counter_start = o.counter_start;
        out.push_back(n);
    }
    NodeEeprom b;
    b.id = sc.beacon_id;
    b.role = core::Role::Beacon;
    b.node = node_block(sc, core::Role::Beacon, sc.beacon_id);
    b.key = key;
    b.counter_start = o.counter_start;
    out.push_back(b);
    return out;
}

}  // namespace sim
