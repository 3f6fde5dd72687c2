#pragma once
// One alley of a run, as the run's steps share it (inside run/ only): its scenario's robots
// and assistance node (a contiguous range of the simulation's nodes), its physical world, and
// what its UART lines have reported so far.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "faults/fault_schedule.hpp"
#include "fleet/simulation.hpp"
#include "report/space_time.hpp"
#include "report/summary.hpp"
#include "run/alley_run.hpp"
#include "world/alley_world.hpp"
#include "world/world_binding.hpp"

namespace sim {

namespace attack {
class Attacker;
}

struct Alley {
    const Scenario* sc = nullptr;
    size_t first = 0;           // index of its first robot in the simulation; the beacon follows the robots
    size_t n_robots = 0;
    AlleyRunResult res;
    std::unique_ptr<world::AlleyWorld> world;
    std::unique_ptr<world::WorldBinding> binding;
    std::unique_ptr<PositionRecorder> positions;   // positions.svg: the bodies in mm against time
    std::unique_ptr<FaultSchedule> faults;
    std::vector<const attack::Attacker*> attackers;   // its [[attacker]] tables' radios (owned by the run)
    std::vector<int> world_index;
    std::vector<TraceRow> rows;
    std::vector<int> last_x;
    std::vector<bool> rebooted;   // per robot: booted again since its last slot record (not checked)
    int escaped = 0, last_slot = 0;
    double done_at = -1;
    std::filesystem::path out;  // empty: no files
};

// Appends the alley's node setups (robots in scenario order, then the assistance node) to
// `setups`, with their EEPROM blocks, and builds its world; fills a.res.robots.
void add_setups(Alley& a, const AlleyRunOptions& o, std::vector<NodeSetup>& setups);

// A UART line of the alley's node `local` (its robots 0..n-1, then the assistance node):
// slot records, escapes, the beacon's slot boundaries. Sets `stop` at the scenario's slot cap.
void on_alley_line(Alley& a, const LogLine& l, const AlleyRunOptions& o, size_t local, bool& stop);

}  // namespace sim
