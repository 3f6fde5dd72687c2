#include "avr/adc_on_demand.hpp"

extern "C" {
#include <avr_adc.h>
}

namespace sim {

namespace {
constexpr uint16_t kAdcl = 0x24, kAdmux = 0x27;   // ATmega128 data space
constexpr uint8_t kAdmuxChannel = 0x1F;            // MUX4:0; 0-7 are the single-ended inputs
}  // namespace

bool AdcOnDemand::available(avr_t* avr) { return avr->io[AVR_DATA_TO_IO(kAdcl)].r.c != nullptr; }

AdcOnDemand::AdcOnDemand(avr_t* avr) {
    for (int i = 0; i < int(inputs_.size()); ++i)
        inputs_[size_t(i)] = avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + i);
    adcl_read_ = wrap_io_read(avr, kAdcl, &AdcOnDemand::on_adcl_read, this);
}

uint8_t AdcOnDemand::on_adcl_read(avr_t* avr, uint16_t addr, void* param) {
    auto* self = static_cast<AdcOnDemand*>(param);
    const uint8_t channel = avr->data[kAdmux] & kAdmuxChannel;
    if (channel < self->sources_.size() && self->sources_[channel])
        avr_raise_irq(self->inputs_[channel], uint32_t(self->sources_[channel]()));
    return self->adcl_read_(avr, addr);
}

}  // namespace sim
