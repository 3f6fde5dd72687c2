#pragma once
// The ADC's inputs computed when the firmware samples them, not fed ahead. simavr 1.6 takes a
// conversion's value from its ADC input IRQs when the firmware reads ADCL; AdcOnDemand reads
// the channel ADMUX selects from its source just before simavr's own ADCL read, so a source
// is asked once per conversion instead of fed at every change (the world's rangers: a moving
// robot's reading changes at every world step, and the firmware samples it every 10 ms).
#include <array>
#include <cstdint>
#include <functional>

#include "avr/simavr_io.hpp"

namespace sim {

class AdcOnDemand {
public:
    // simavr has an ADC module to wrap (its ADCL read handler).
    static bool available(avr_t* avr);
    explicit AdcOnDemand(avr_t* avr);
    AdcOnDemand(const AdcOnDemand&) = delete;
    AdcOnDemand& operator=(const AdcOnDemand&) = delete;

    // Millivolts of single-ended input `channel` (0-7); an empty function leaves it fed.
    void set_source(uint8_t channel, std::function<uint16_t()> source) { sources_[channel & 7] = std::move(source); }

private:
    static uint8_t on_adcl_read(avr_t* avr, uint16_t addr, void* param);

    std::array<std::function<uint16_t()>, 8> sources_{};
    std::array<avr_irq_t*, 8> inputs_{};   // simavr's ADC0-ADC7 input IRQs
    IoRead adcl_read_;   // simavr's
};

}  // namespace sim
