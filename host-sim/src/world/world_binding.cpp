#include "world/world_binding.hpp"

extern "C" {
#include <avr_adc.h>
#include <sim_avr.h>
#include <sim_io.h>
}

namespace world {

namespace {
// ATmega128 data-space addresses (iom128.h + 0x20).
constexpr uint16_t kTccr1a = 0x4F, kOcr1al = 0x4A, kOcr1bl = 0x48, kPortc = 0x35, kDdrc = 0x34;
constexpr uint8_t kCom1a1 = 1u << 7, kCom1b1 = 1u << 5;

int8_t bridge(uint8_t portc, uint8_t ddrc, int in1_bit) {
    const bool in1 = (ddrc >> in1_bit) & (portc >> in1_bit) & 1;
    const bool in2 = (ddrc >> (in1_bit + 1)) & (portc >> (in1_bit + 1)) & 1;
    return in1 == in2 ? 0 : in1 ? 1 : -1;  // both high brakes, both low coasts: no drive either way
}
}  // namespace

Drive WorldBinding::read_drive(sim::AvrNode& node) {
    const uint8_t* d = node.avr()->data;
    Drive out;
    // simavr 1.6 implements fast PWM but not every mode; the duty is read from
    // the compare registers, as on the chip the waveform follows them.
    out.duty_left = (d[kTccr1a] & kCom1a1) ? d[kOcr1al] : 0;
    out.duty_right = (d[kTccr1a] & kCom1b1) ? d[kOcr1bl] : 0;
    out.dir_left = bridge(d[kPortc], d[kDdrc], 0);
    out.dir_right = bridge(d[kPortc], d[kDdrc], 2);
    return out;
}

void WorldBinding::attach(int robot_index, sim::AvrNode& node) {
    links_.push_back(Link{robot_index, &node});
}

void WorldBinding::tick(double dt) {
    for (auto& l : links_) world_.robot(l.robot).drive = read_drive(*l.node);
    world_.step(dt);
    world_.gaps_ahead_mm(gaps_);
    for (auto& l : links_) {
        const int mv = world_.ir_millivolts_for_gap(gaps_[size_t(l.robot)]);
        if (mv != l.last_mv) {
            avr_raise_irq(avr_io_getirq(l.node->avr(), AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0), uint32_t(mv));
            l.last_mv = mv;
        }
        const int bumper = world_.robot(l.robot).bumper ? 1 : 0;
        if (bumper != l.last_bumper) {
            l.node->drive_pin('D', 0, bumper == 0);  // the switch closes to ground
            l.last_bumper = bumper;
        }
    }
}

}  // namespace world
