#include "faults/fault_schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "timeline/sim_error.hpp"

namespace sim {

namespace {
// MCUCSR (ATmega128 datasheet): what the firmware finds after each kind of restart.
constexpr uint8_t kPorf = 0x01, kExtrf = 0x02, kBorf = 0x04;

bool is_world(FaultKind k) { return k == FaultKind::Ir || k == FaultKind::Wheel || k == FaultKind::Bumper; }

uint64_t ns(double s) { return s >= 1e300 ? UINT64_MAX : uint64_t(std::llround(s * 1e9)); }
}  // namespace

FaultSchedule::FaultSchedule(std::vector<Fault> faults, FaultTargets targets)
    : faults_(std::move(faults)), t_(std::move(targets)), active_(faults_.size(), false) {
    for (size_t k = 0; k < faults_.size(); ++k) {
        const Fault& f = faults_[k];
        if (f.node >= 0) index_of(f.node);   // throws for an id the run does not have
        if (is_world(f.kind) && (!t_.world || !t_.world_index.count(uint16_t(f.node))))
            throw SimError(fmt::format("{}: node {} is not a robot in the alley", f.origin, f.node));
        switch (f.kind) {
        case FaultKind::Hang:   // the console command: the firmware stops feeding its watchdog
            t_.timeline->base(index_of(f.node)).inject_uart(uint64_t(f.at * Timeline::kTimelineHz), "hang\n");
            break;
        case FaultKind::Loss:
            if (t_.medium) {
                LossWindow w;
                w.from = f.from >= 0 ? int(index_of(f.from)) : -1;
                w.to = f.to >= 0 ? int(index_of(f.to)) : -1;
                w.lo = int(t_.first);
                w.hi = int(t_.first + t_.count);
                w.start_ns = ns(f.at);
                w.end_ns = ns(f.end_s());
                w.gilbert = f.gilbert;
                w.p = f.p;
                w.p_bad = f.p_bad;
                w.p_good = f.p_good;
                w.loss_bad = f.loss_bad;
                w.loss_good = f.loss_good;
                t_.medium->add_loss_window(w);
            }
            break;
        default:
            events_.push_back(Event{f.at, k, true});
            if (f.duration >= 0 && f.kind != FaultKind::Reset && f.kind != FaultKind::Crystal)
                events_.push_back(Event{f.end_s(), k, false});
        }
    }
    std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
}

size_t FaultSchedule::index_of(int id) const {
    auto it = t_.node_index.find(uint16_t(id));
    if (id < 0 || it == t_.node_index.end()) throw SimError(fmt::format("fault: no node has id {}", id));
    return it->second;
}

void FaultSchedule::apply(const Event& e) {
    const Fault& f = faults_[e.fault];
    if (is_world(f.kind)) {
        active_[e.fault] = e.start;
        update_body(uint16_t(f.node));
        return;
    }
    const size_t i = index_of(f.node);
    Node& n = t_.timeline->base(i);
    Cc2420Model* radio = i < t_.radios.size() ? t_.radios[i] : nullptr;
    switch (f.kind) {
    case FaultKind::Reset:
        n.reset(kExtrf);
        if (radio) radio->rearm();
        break;
    case FaultKind::Power:
    case FaultKind::Brownout:
        if (e.start) {
            n.set_powered(false, 0);
            if (radio) radio->power_off();
        } else {
            if (radio) radio->power_on();
            n.set_powered(true, f.kind == FaultKind::Power ? kPorf : kBorf);
            if (radio) radio->rearm();
        }
        break;
    case FaultKind::Crystal:
        n.set_clock_ppm(f.ppm);
        break;
    default:
        break;
    }
}

// The robot's body faults: those of its open windows, later ones over earlier ones.
void FaultSchedule::update_body(uint16_t robot_id) {
    world::BodyFaults b;
    for (size_t k = 0; k < faults_.size(); ++k) {
        const Fault& f = faults_[k];
        if (!active_[k] || f.node != robot_id) continue;
        if (f.kind == FaultKind::Ir) {
            b.ir = f.mode == "stuck" ? world::BodyFaults::Ir::Stuck : world::BodyFaults::Ir::Noisy;
            b.ir_mv = f.mv;
            b.ir_noise_mv = f.noise_mv;
        } else if (f.kind == FaultKind::Wheel) {
            for (int side = 0; side < 2; ++side) {
                if (f.side != "both" && f.side != (side == 0 ? "left" : "right")) continue;
                b.stall[side] = f.mode == "stall";
                b.slip[side] = f.mode == "slip" ? f.slip : 0.0;
            }
        } else if (f.kind == FaultKind::Bumper) {
            b.bumper[f.end == "front" ? 0 : 1] = f.pressed ? 1 : 0;
        }
    }
    t_.world->set_faults(t_.world_index.at(robot_id), b);
}

std::vector<Fault> FaultSchedule::applied(double now_s) const {
    std::vector<Fault> out;
    for (const Fault& f : faults_)
        if (f.at <= now_s) out.push_back(f);
    return out;
}

}  // namespace sim
