#include "world/world_binding.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace world {

namespace {
int8_t bridge(uint8_t portc, uint8_t ddrc, int in1_bit) {
    const bool in1 = (ddrc >> in1_bit) & (portc >> in1_bit) & 1;
    const bool in2 = (ddrc >> (in1_bit + 1)) & (portc >> (in1_bit + 1)) & 1;
    return int8_t(in1 == in2 ? 0 : in1 ? 1 : -1);  // both high brakes, both low coasts: no drive either way
}
}  // namespace

Drive WorldBinding::decode(const sim::Node::MotorOutputs& m) {
    Drive out;
    out.duty_left = m.duty[0];    // OC1A
    out.duty_right = m.duty[1];   // OC1B
    out.dir_left = bridge(m.portc, m.ddrc, 0);    // PC0/PC1
    out.dir_right = bridge(m.portc, m.ddrc, 2);   // PC2/PC3
    return out;
}

Drive WorldBinding::read_drive(const sim::Node& node) { return decode(node.motor_outputs()); }

void WorldBinding::attach(int robot_index, sim::Node& node) {
    Link l{robot_index, &node};
    const size_t k = links_.size();
    if (k / 64 >= kWords) throw std::length_error("WorldBinding: more than 256 robots in one alley");
    words_ = std::max(words_, k / 64 + 1);
    if (!node.flag_outputs(&ran_[k / 64], uint64_t(1) << (k % 64))) unflagged_[k / 64] |= uint64_t(1) << (k % 64);
    // Noise-free, the ranger's voltage follows from the bodies, which move only in tick(): a
    // node that can (native nodes, and simavr's when the firmware reads ADCL) computes it when
    // its firmware converts ADC0 (5 samples per slot, one per 10 ms poll of a move), the same
    // value as fed after the last tick, not for every robot at every tick. (With noise, every
    // tick draws and feeds.)
    if (world_.params().ir_noise_mv <= 0)
        l.ir_on_demand = node.sample_adc_from(0, [this, robot_index] { return world_.ir_millivolts(robot_index); });
    on_demand_ += l.ir_on_demand ? 1 : 0;
    links_.push_back(l);
}

bool WorldBinding::quiet() const {
    if (!fed_ || world_.params().ir_noise_mv > 0 || world_.noisy_ir() || world_.faults_version() != faults_seen_)
        return false;
    for (size_t w = 0; w < words_; ++w)
        if (ran_[w] | unflagged_[w]) return false;   // a node to read (or one that cannot say)
    return !world_.owes_steps() && world_.resting();   // (owed: the world moved, and still steps)
}

void WorldBinding::tick(double dt) {
    bool drives_same = true;
    // The links whose firmware ran since, 64 at a time, in link order (most words are 0).
    for (size_t w = 0; w < words_; ++w) {
        uint64_t due = ran_[w] | unflagged_[w];
        ran_[w] = 0;
        for (; due; due &= due - 1) {
            const Link& l = links_[w * 64 + size_t(__builtin_ctzll(due))];
            const Drive d = read_drive(*l.node);
            const Drive& now = world_.drive(l.robot);
            if (d.duty_left == now.duty_left && d.duty_right == now.duty_right && d.dir_left == now.dir_left &&
                d.dir_right == now.dir_right)
                continue;
            drives_same = false;
            world_.robot(l.robot).drive = d;   // (the steps owed with the drive before, first)
        }
    }
    const AlleyWorld& world = world_;   // reads below (robot(i) for writing is counted)
    // Nothing moves and nothing was changed: the step and the sensors below would change
    // nothing (noise-free: no draws either). Most ticks of most alleys, most of the time.
    // A fault that began or ended (world faults) feeds every sensor again; a noisy ranger's
    // reading changes at every tick.
    const bool faults_changed = world_.faults_version() != faults_seen_;
    faults_seen_ = world_.faults_version();
    const bool noisy = world_.params().ir_noise_mv > 0 || world_.noisy_ir();
    const bool all_on_demand = on_demand_ == links_.size();
    const bool same = drives_same && fed_ && !noisy && !faults_changed;
    // A step whose outcome only the rangers (sampled on demand) and the readers of the bodies
    // see: owed, taken when one looks (AlleyWorld::step_later).
    if (same && all_on_demand && bumpers_open_ && world_.step_later(dt)) return;
    if (same && world_.resting()) return;
    world_.step(dt);
    if (all_on_demand && bumpers_open_ && !world_.contact() && !faults_changed) return;   // nothing to feed
    // What the rangers see follows from every robot's position, place and drive direction
    // alone: with noise-free sensors and none of them changed since the last tick, the
    // readings are the ones already fed (robots at rest: the comm window, between moves).
    // (Only robots fed at each tick need it: native ones compute theirs when they sample.)
    bool still = !noisy && !faults_changed && int(seen_.size()) == world_.size();
    if (all_on_demand) seen_.clear();
    else seen_.resize(size_t(world_.size()));
    for (int i = 0; i < int(seen_.size()); ++i) {
        const Robot& r = world.robot(i);
        const Seen now{r.x_mm, r.place, r.drive.dir_left, r.drive.dir_right};
        still = still && seen_[size_t(i)] == now;
        seen_[size_t(i)] = now;
    }
    bumpers_open_ = true;
    for (auto& l : links_) {
        if (!l.ir_on_demand && !(still && l.last_mv >= 0)) {
            const int mv = world_.ir_millivolts(l.robot);
            if (mv != l.last_mv) {
                l.node->set_adc_millivolts(0, uint16_t(mv));   // ADC0: the front IR ranger
                l.last_mv = mv;
            }
        }
        const int bumpers = world.bumper_switches(l.robot);
        // The switches close to ground: front on PD0 (INT0), rear on PD1 (INT1).
        if (l.last_bumpers < 0 || ((bumpers ^ l.last_bumpers) & 1)) l.node->drive_pin('D', 0, !(bumpers & 1));
        if (l.last_bumpers < 0 || ((bumpers ^ l.last_bumpers) & 2)) l.node->drive_pin('D', 1, !(bumpers & 2));
        l.last_bumpers = bumpers;
        bumpers_open_ = bumpers_open_ && bumpers == 0;
    }
    fed_ = true;
}

}  // namespace world
