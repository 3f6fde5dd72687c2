#include "run/alley_ticks.hpp"

#include <algorithm>

namespace sim {

AlleyTicks::AlleyTicks(std::vector<Alley>& alleys, size_t nodes)
    : alleys_(alleys), alley_of_(nodes, -1), awake_(alleys.size(), 1) {
    for (size_t k = 0; k < alleys_.size(); ++k)
        for (size_t j = 0; j <= alleys_[k].n_robots && alleys_[k].first + j < nodes; ++j)
            alley_of_[alleys_[k].first + j] = int(k);
}

void AlleyTicks::on_quantum(double now_s, double dt, const std::vector<size_t>& ran) {
    for (size_t i : ran)   // a node that ran may have changed its drive
        if (i < alley_of_.size() && alley_of_[i] >= 0) awake_[size_t(alley_of_[i])] = 1;
    if (now_s >= next_fault_s_) apply_faults(now_s);
    for (size_t k = 0; k < alleys_.size(); ++k) {
        if (!awake_[k]) continue;
        world::WorldBinding& b = *alleys_[k].binding;
        b.tick(dt);
        awake_[k] = b.quiet() ? 0 : 1;
    }
    if (now_s + 1e-12 >= next_sample_s_) take_samples(now_s);
}

void AlleyTicks::apply_faults(double now_s) {
    next_fault_s_ = FaultSchedule::kNever;
    for (size_t k = 0; k < alleys_.size(); ++k) {
        FaultSchedule& f = *alleys_[k].faults;
        if (f.next_due_s() <= now_s) {
            f.on_quantum(now_s);
            awake_[k] = 1;   // a fault may change the world or the nodes
        }
        next_fault_s_ = std::min(next_fault_s_, f.next_due_s());
    }
}

void AlleyTicks::take_samples(double now_s) {
    next_sample_s_ = FaultSchedule::kNever;
    for (Alley& a : alleys_) {
        a.positions->on_quantum(now_s);
        next_sample_s_ = std::min(next_sample_s_, a.positions->next_sample_s());
    }
}

}  // namespace sim
