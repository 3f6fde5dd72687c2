#include "simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/node_config.hpp"
#include "native_node.hpp"

namespace sim {

Simulation::Simulation(const std::vector<NodeSetup>& setups, uint32_t quantum_us) : frequency_(kTimelineHz) {
    if (setups.empty()) throw SimError("a simulation needs at least one node");
    std::map<std::string, std::shared_ptr<const Firmware>> images;
    for (size_t i = 0; i < setups.size(); ++i) {
        const NodeSetup& s = setups[i];
        std::unique_ptr<Node> node;
        if (s.runner == "native") {
            node = std::make_unique<NativeNode>(s.native_role, s.boot_delay_cycles, s.reset_flags);
        } else if (s.runner == "simavr") {
            std::shared_ptr<const Firmware> fw = s.firmware;
            if (!fw) {
                auto& cached = images[s.elf];
                if (!cached) cached = Firmware::load(s.elf);
                fw = cached;
            }
            if (fw->frequency != kTimelineHz)
                throw SimError(fmt::format("'{}' runs at {} Hz: the robots' timeline runs at {} Hz",
                                           fw->path.empty() ? s.elf : fw->path, fw->frequency, kTimelineHz));
            node = std::make_unique<AvrNode>(int(i), fw, s.boot_delay_cycles, s.reset_flags);
        } else {
            throw SimError(fmt::format("node {}: unknown runner '{}' (simavr or native)", s.node_id, s.runner));
        }
        if (!s.eeprom_block.empty()) node->write_eeprom(core::kConfigAddress, s.eeprom_block);
        for (const auto& [addr, bytes] : s.eeprom_extra) node->write_eeprom(addr, bytes);
        for (const auto& [t, bytes] : s.uart_input) node->inject_uart(uint64_t(t * frequency_), bytes);
        node->on_uart_byte = [this, i](uint8_t b, uint64_t cycle) {
            Pending& p = partial_[i];
            if (b == '\n') {
                ready_.push_back(LogLine{p.first_cycle, int(i), ids_[i], p.text});
                p.text.clear();
            } else if (b != '\r') {
                if (p.text.empty()) p.first_cycle = cycle;
                p.text.push_back((b >= 0x20 && b < 0x7F) ? char(b) : '?');
            }
        };
        nodes_.push_back(std::move(node));
        ids_.push_back(s.node_id);
    }
    partial_.resize(nodes_.size());
    run_from_.assign(nodes_.size(), 0);
    native_.assign(nodes_.size(), nullptr);
    for (size_t i = 0; i < nodes_.size(); ++i)
        if (auto* n = dynamic_cast<NativeNode*>(nodes_[i].get())) {
            native_[i] = n;
            n->set_wake_flag(&run_from_[i], &earliest_);
        }
    quantum_cycles_ = std::max<uint64_t>(1, uint64_t(frequency_) * quantum_us / 1000000);
}

std::vector<uint8_t> config_block(const core::NodeConfig& cfg) {
    uint8_t block[core::kConfigSize];
    core::encode_config(cfg, block);
    return std::vector<uint8_t>(block, block + core::kConfigSize);
}

AvrNode& Simulation::node(size_t i) {
    auto* n = dynamic_cast<AvrNode*>(nodes_[i].get());
    if (!n) throw SimError(fmt::format("node {} is a native node, not a simavr one", ids_[i]));
    return *n;
}

double Simulation::now_seconds() const { return double(now_) / frequency_; }

std::string Simulation::format_line(const LogLine& l) const {
    const uint64_t us = l.cycle * 1000000 / frequency_;
    return fmt::format("{:6}.{:06} n{:<3} {}", us / 1000000, us % 1000000, l.node_id, l.text);
}

void Simulation::step_quantum(uint64_t until) {
    // In node order, as ever: a node woken by an earlier one's doing in this quantum (a frame
    // announced) runs in it.
    ran_.clear();
    if (earliest_ <= until) {   // else every node sleeps through this quantum
        earliest_ = UINT64_MAX;
        uint64_t earliest = UINT64_MAX;
        for (size_t i = 0; i < nodes_.size(); ++i) {
            if (run_from_[i] <= until) {
                ran_.push_back(i);
                if (NativeNode* n = native_[i]) {
                    n->catch_up(prev_, now_);
                    n->run_until(until);
                    run_from_[i] = n->must_run_from();
                } else {
                    nodes_[i]->run_until(until);
                }
            }
            earliest = std::min(earliest, run_from_[i]);
        }
        earliest_ = std::min(earliest_, earliest);   // (a node woken after its turn set 0)
    }
    const uint64_t dt = until - now_;
    prev_ = now_;
    now_ = until;
    if (on_quantum) on_quantum(double(now_) / frequency_, double(dt) / frequency_);
    emit_lines(false);
}

// Lines are stamped with the time of their first byte but complete later (a
// banner takes ~9 ms at 115200 baud). A completed line is held back while
// another node has an earlier line still being written, so the output is in
// time order; a line left unfinished for over a second stops holding others.
void Simulation::emit_lines(bool all) {
    if (ready_.empty()) return;
    uint64_t horizon = now_;
    if (!all)
        for (const Pending& p : partial_)
            if (!p.text.empty() && p.first_cycle + frequency_ > now_) horizon = std::min(horizon, p.first_cycle);
    std::stable_sort(ready_.begin(), ready_.end(), [](const LogLine& a, const LogLine& b) {
        return a.cycle != b.cycle ? a.cycle < b.cycle : a.node < b.node;
    });
    size_t n = 0;
    while (n < ready_.size() && (all || ready_[n].cycle < horizon)) ++n;
    if (on_line)
        for (size_t i = 0; i < n; ++i) on_line(ready_[i]);
    ready_.erase(ready_.begin(), ready_.begin() + long(n));
}

void Simulation::run(double seconds) {
    const uint64_t end = uint64_t(seconds * frequency_);
    while (now_ < end) step_quantum(std::min(end, now_ + quantum_cycles_));
    catch_up_sleepers();
    emit_lines(true);
}

// Between runs every node shows the time the simulation reached (global_cycle, sleep_cycles).
void Simulation::catch_up_sleepers() {
    for (NativeNode* n : native_)
        if (n) n->catch_up(prev_, now_);
}

}  // namespace sim
