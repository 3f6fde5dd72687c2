#pragma once
// Several simulated nodes on one timeline, advanced in lock-step quanta. Each
// node's UART0 log is cut into lines stamped with simulated time and emitted
// in (time, node) order, so the output is the same byte for byte for the same
// inputs, however fast the host runs. A node runs the AVR firmware under
// simavr or the same firmware built for the host HAL (a native node).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "avr_node.hpp"
#include "core/node_config.hpp"

namespace sim {

class NativeNode;

struct LogLine {
    uint64_t cycle;     // global cycle of the line's first byte
    int node;           // index in the simulation
    uint16_t node_id;   // the id it was configured with
    std::string text;
};

struct NodeSetup {
    std::string runner = "simavr";       // or "native": the host build of the firmware
    std::string elf;                     // simavr: the firmware image
    std::shared_ptr<const Firmware> firmware;  // simavr: an image already in memory (e.g. what a programmer flashed); overrides `elf`
    core::Role native_role = core::Role::Robot;  // native: which application it runs
    uint16_t node_id = 0;
    std::vector<uint8_t> eeprom_block;  // written at core::kConfigAddress (empty: leave as the ELF has it)
    std::vector<std::pair<uint16_t, std::vector<uint8_t>>> eeprom_extra;  // more blocks (address, bytes), e.g. the experiment block
    uint64_t boot_delay_cycles = 0;
    uint8_t reset_flags = 0x01;  // MCUCSR at the first boot: PORF (power-on); 0x04 BORF for a brown-out
    std::vector<std::pair<double, std::string>> uart_input;  // (simulated seconds, bytes)
};

// The node configuration block as NodeSetup::eeprom_block holds it.
std::vector<uint8_t> config_block(const core::NodeConfig& cfg);

class Simulation {
public:
    static constexpr uint32_t kTimelineHz = 7372800;  // the robot board's CPU clock
    Simulation(const std::vector<NodeSetup>& nodes, uint32_t quantum_us);

    // Runs until `seconds` of simulated time have passed (from 0).
    void run(double seconds);
    double now_seconds() const;
    uint32_t frequency() const { return frequency_; }

    std::function<void(const LogLine&)> on_line;
    // Called after every quantum with the simulated time reached (seconds) and
    // the quantum's length: the physics tick of the world model.
    std::function<void(double now_s, double dt_s)> on_quantum;

    // The nodes that ran in the last quantum, in order (a native node asleep through it did
    // not: its state, its radio's included, stayed as it was).
    const std::vector<size_t>& ran_last_quantum() const { return ran_; }

    // A simavr node (throws SimError for a native one).
    AvrNode& node(size_t i);
    // Any node.
    Node& base(size_t i) { return *nodes_[i]; }
    size_t size() const { return nodes_.size(); }

    std::string format_line(const LogLine& l) const;

private:
    void step_quantum(uint64_t until);
    void emit_lines(bool all);

    struct Pending {
        std::string text;
        uint64_t first_cycle = 0;
    };
    void catch_up_sleepers();

    std::vector<std::unique_ptr<Node>> nodes_;
    // Native nodes asleep through a quantum are not run for it (most of them most of the
    // time): per node the first quantum end it must run for (NativeNode::must_run_from; 0:
    // every quantum, which a wake-up from outside sets), and the native node itself.
    std::vector<uint64_t> run_from_;
    std::vector<NativeNode*> native_;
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
