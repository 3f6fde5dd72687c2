#pragma once
// Several nodes on one timeline, advanced in lock-step quanta. Each node's UART0 log is cut
// into lines stamped with simulated time and emitted in (time, node) order, so the output is
// the same byte for byte for the same inputs, however fast the host runs. The timeline knows
// nodes only through the Node interface: what runs them (simavr, the host build) is the
// fleet's business (fleet/simulation.hpp).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "timeline/node.hpp"

namespace sim {

struct LogLine {
    uint64_t cycle;     // global cycle of the line's first byte
    int node;           // index in the simulation
    uint16_t node_id;   // the id it was configured with
    std::string text;
};

class Timeline {
public:
    static constexpr uint32_t kTimelineHz = 7372800;  // the robot board's CPU clock

    // Takes the nodes over, in this order; ids[i] names node i in the log lines.
    Timeline(std::vector<std::unique_ptr<Node>> nodes, std::vector<uint16_t> ids, uint32_t quantum_us);
    Timeline(const Timeline&) = delete;   // the nodes' UART callbacks point here
    Timeline& operator=(const Timeline&) = delete;
    virtual ~Timeline() = default;

    // Runs until `seconds` of simulated time have passed (from 0).
    void run(double seconds);
    double now_seconds() const;
    uint32_t frequency() const { return frequency_; }

    std::function<void(const LogLine&)> on_line;
    // Called after every quantum with the simulated time reached (seconds) and
    // the quantum's length: the physics tick of the world model.
    std::function<void(double now_s, double dt_s)> on_quantum;

    // The nodes that ran in the last quantum, in order (a node asleep through it did not, skipped
    // or not (Node::ran_last): its state, its radio's included, stayed as it was).
    const std::vector<size_t>& ran_last_quantum() const { return ran_; }

    Node& base(size_t i) { return *nodes_[i]; }
    size_t size() const { return nodes_.size(); }
    uint16_t id(size_t i) const { return ids_[i]; }

    std::string format_line(const LogLine& l) const;

private:
    void step_quantum(uint64_t until);
    void emit_lines(bool all);
    void catch_up_sleepers();

    struct Pending {
        std::string text;
        uint64_t first_cycle = 0;
    };

    std::vector<std::unique_ptr<Node>> nodes_;
    // Nodes that sleep through whole quanta are not run for them (most native nodes most of the
    // time): per node the first quantum end it must run for (Node::must_run_from; 0: every
    // quantum, which a wake-up from outside sets), and the node if it can skip quanta.
    std::vector<uint64_t> run_from_;
    std::vector<Node*> skipping_;
    uint64_t prev_ = 0;   // the quantum boundary before now_
    std::vector<size_t> ran_;   // the nodes run in the last quantum
    uint64_t earliest_ = 0;     // no node of run_from_ is due before (a wake-up sets 0)
    std::vector<uint16_t> ids_;
    std::vector<Pending> partial_;
    std::vector<LogLine> ready_;
    uint32_t frequency_;
    uint64_t quantum_cycles_ = 0;
    uint64_t now_ = 0;
};

}  // namespace sim
