#pragma once
// The alleys' work after every quantum (inside run/ only): each alley's faults that fell due, its
// world's physics tick (world_binding) and its position samples. An alley whose world stands
// still, with every sensor fed, is not ticked again until one of its nodes runs or a fault of
// its comes (its tick would change nothing: most alleys, most quanta, as most quanta no node
// runs at all); faults and samples are looked at only when the earliest of them falls due. The
// alleys touch nothing of each other's, so all faults come first, then the ticks, then the samples.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "run/alley.hpp"

namespace sim {

class AlleyTicks {
public:
    // `nodes`: the simulation's node count (the alleys own their ranges of it).
    AlleyTicks(std::vector<Alley>& alleys, size_t nodes);

    // After a quantum ending at now_s (dt long) in which the nodes `ran` ran.
    void on_quantum(double now_s, double dt, const std::vector<size_t>& ran);

private:
    void apply_faults(double now_s);
    void take_samples(double now_s);

    std::vector<Alley>& alleys_;
    std::vector<int> alley_of_;      // per node index: its alley (-1: none, a foreign node)
    std::vector<uint8_t> awake_;     // per alley: to be ticked after this quantum
    double next_fault_s_ = 0;        // no alley has a fault due before
    double next_sample_s_ = 0;       // no alley samples before
};

}  // namespace sim
