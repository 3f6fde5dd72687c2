#pragma once
// The fault schedule of one alley's run: its faults (scenario/fault.hpp: the [[fault]] tables
// and alley-sim --fault) applied at their simulated times. Node faults act through sim::Node
// (reset, power, crystal; hang is the console command "hang" typed at its time) and the node's
// CC2420 model (its supply); loss faults are windows on the radio medium (decided there from the
// seeded hash); world faults set the robot's body faults (world/alley_world.hpp). The run calls
// on_quantum after every quantum (host-sim/run/); what it applied is listed for summary.json.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "radio/cc2420_model.hpp"
#include "radio/medium.hpp"
#include "scenario/fault.hpp"
#include "timeline/timeline.hpp"
#include "world/alley_world.hpp"

namespace sim {

struct FaultTargets {
    Timeline* timeline = nullptr;             // the nodes
    Medium* medium = nullptr;                 // nullptr: no radio (loss faults then do nothing)
    std::vector<Cc2420Model*> radios;         // per simulation index (nullptr: that node has none)
    std::map<uint16_t, size_t> node_index;    // node id -> simulation index
    size_t first = 0, count = 0;              // the alley's nodes: "every node" of a loss fault
    world::AlleyWorld* world = nullptr;
    std::map<uint16_t, int> world_index;      // robot id -> the world's robot index
};

class FaultSchedule {
public:
    // Types the hang commands and opens the loss windows now; the rest waits for on_quantum.
    // Throws SimError for a node id the targets do not have.
    FaultSchedule(std::vector<Fault> faults, FaultTargets targets);

    // Applies what fell due up to `now_s` (simulated seconds). (Inline: after every quantum, for
    // every alley, mostly with nothing due.)
    void on_quantum(double now_s) {
        while (next_ < events_.size() && events_[next_].t <= now_s) apply(events_[next_++]);
    }
    // When the next event falls due (simulated seconds; kNever: none is left).
    static constexpr double kNever = 1e300;
    double next_due_s() const { return next_ < events_.size() ? events_[next_].t : kNever; }

    // The faults that began by `now_s` (for summary.json).
    std::vector<Fault> applied(double now_s) const;

private:
    struct Event {
        double t;
        size_t fault;
        bool start;
    };
    void apply(const Event& e);
    void update_body(uint16_t robot_id);
    size_t index_of(int id) const;

    std::vector<Fault> faults_;
    FaultTargets t_;
    std::vector<Event> events_;   // in time order
    size_t next_ = 0;
    std::vector<bool> active_;    // per fault: its window is open (world faults)
};

}  // namespace sim
