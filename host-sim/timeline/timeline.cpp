#include "timeline/timeline.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "timeline/sim_error.hpp"

namespace sim {

Timeline::Timeline(std::vector<std::unique_ptr<Node>> nodes, std::vector<uint16_t> ids, uint32_t quantum_us)
    : nodes_(std::move(nodes)), ids_(std::move(ids)), frequency_(kTimelineHz) {
    if (nodes_.empty()) throw SimError("a simulation needs at least one node");
    if (ids_.size() != nodes_.size()) throw SimError("a timeline needs one id per node");
    partial_.resize(nodes_.size());
    run_from_.assign(nodes_.size(), 0);
    skipping_.assign(nodes_.size(), nullptr);
    for (size_t i = 0; i < nodes_.size(); ++i) {
        nodes_[i]->on_uart_byte = [this, i](uint8_t b, uint64_t cycle) {
            Pending& p = partial_[i];
            if (b == '\n') {
                ready_.push_back(LogLine{p.first_cycle, int(i), ids_[i], p.text});
                p.text.clear();
            } else if (b != '\r') {
                if (p.text.empty()) p.first_cycle = cycle;
                p.text.push_back((b >= 0x20 && b < 0x7F) ? char(b) : '?');
            }
        };
        if (nodes_[i]->skips_quanta()) {
            skipping_[i] = nodes_[i].get();
            skipping_[i]->set_wake_flag(&run_from_[i], &earliest_);
        }
    }
    quantum_cycles_ = std::max<uint64_t>(1, uint64_t(frequency_) * quantum_us / 1000000);
}

double Timeline::now_seconds() const { return double(now_) / frequency_; }

std::string Timeline::format_line(const LogLine& l) const {
    const uint64_t us = l.cycle * 1000000 / frequency_;
    return fmt::format("{:6}.{:06} n{:<3} {}", us / 1000000, us % 1000000, l.node_id, l.text);
}

void Timeline::step_quantum(uint64_t until) {
    // In node order, as ever: a node woken by an earlier one's doing in this quantum (a frame
    // announced) runs in it.
    ran_.clear();
    if (earliest_ <= until) {   // else every node sleeps through this quantum
        earliest_ = UINT64_MAX;
        uint64_t earliest = UINT64_MAX;
        for (size_t i = 0; i < nodes_.size(); ++i) {
            if (run_from_[i] <= until) {
                if (Node* n = skipping_[i]) {
                    n->catch_up(prev_, now_);
                    n->run_until(until);
                    run_from_[i] = n->must_run_from();
                } else {
                    nodes_[i]->run_until(until);
                }
                if (nodes_[i]->ran_last()) ran_.push_back(i);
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
void Timeline::emit_lines(bool all) {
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

void Timeline::run(double seconds) {
    const uint64_t end = uint64_t(seconds * frequency_);
    while (now_ < end) step_quantum(std::min(end, now_ + quantum_cycles_));
    catch_up_sleepers();
    emit_lines(true);
}

// Between runs every node shows the time the simulation reached (global_cycle, sleep_cycles).
void Timeline::catch_up_sleepers() {
    for (Node* n : skipping_)
        if (n) n->catch_up(prev_, now_);
}

}  // namespace sim
