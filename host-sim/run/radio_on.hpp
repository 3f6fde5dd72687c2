#pragma once
// The radio-on fraction of each node: in how many quanta its radio listened at the quantum's
// end. A radio's state changes only while its node runs, so the quanta in between are counted
// when it runs again (or every few thousand quanta), from the quanta's end times.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fleet/radio_world.hpp"

namespace sim {

class RadioOnCounter {
public:
    explicit RadioOnCounter(size_t nodes)
        : on_quanta_(nodes, 0), listening_from_(nodes, UINT64_MAX), counted_to_(nodes, 0) {}

    // After every quantum: `ran` are the nodes that ran in it.
    void on_quantum(double now_s, const std::vector<size_t>& ran, RadioWorld& radio) {
        quantum_ns_.push_back(uint64_t(now_s * 1e9));
        for (size_t i : ran) {
            count(i, quanta_);   // the quanta before this one, in the state it had
            listening_from_[i] = radio.radio(i).listening_from();
        }
        ++quanta_;
        if (quantum_ns_.size() >= 8192) count_all();
    }
    // Brings every node's count up to the last quantum.
    void count_all() {
        for (size_t i = 0; i < on_quanta_.size(); ++i) count(i, quanta_);
        quantum_ns_.clear();
        first_quantum_ = quanta_;
    }
    double fraction(size_t i) const { return quanta_ ? double(on_quanta_[i]) / double(quanta_) : 0.0; }

private:
    void count(size_t i, uint64_t upto) {
        const uint64_t from = counted_to_[i];
        const auto begin = quantum_ns_.begin() + long(from - first_quantum_);
        const auto end = quantum_ns_.begin() + long(upto - first_quantum_);
        on_quanta_[i] += uint64_t(end - std::lower_bound(begin, end, listening_from_[i]));
        counted_to_[i] = upto;
    }

    std::vector<uint64_t> on_quanta_;
    std::vector<uint64_t> listening_from_;   // per node, since counted_to_
    std::vector<uint64_t> counted_to_;       // quanta counted so far, per node
    std::vector<uint64_t> quantum_ns_;       // the ends of quanta first_quantum_..
    uint64_t quanta_ = 0, first_quantum_ = 0;
};

}  // namespace sim
