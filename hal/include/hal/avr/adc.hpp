#pragma once
// ADC with AVCC as reference, clk/64 (115 kHz at 7.3728 MHz: inside 50-200 kHz).
// A conversion takes 13 ADC clocks (~113 us); the CPU sleeps through it (idle
// mode: the ADC, Timer3 and the UART keep running) and the ADC interrupt (an
// empty ISR in isr.cpp) wakes it. With interrupts off it polls ADSC instead.
#include <avr/io.h>
#include <stdint.h>

#include "hal/adc_scale.hpp"
#include "hal/avr/power.hpp"

namespace hal {
namespace avr {

template <uint16_t VrefMillivolts>
struct Adc {
    static_assert(VrefMillivolts <= 5500, "adc_millivolts is exact up to 5.5 V");
    static void init() {
        ADMUX = (1 << REFS0);
        ADCSRA = (1 << ADEN) | (1 << ADIE) | (1 << ADPS2) | (1 << ADPS1);
    }
    static uint16_t read_raw(uint8_t channel) {
        ADMUX = uint8_t((1 << REFS0) | (channel & 0x07));
        const bool interrupts_on = SREG & (1 << SREG_I);
        ADCSRA |= (1 << ADSC);
        if (interrupts_on) {
            while (!Power::idle_unless([] { return !(ADCSRA & (1 << ADSC)); })) {
            }
        } else {
            while (ADCSRA & (1 << ADSC)) {
            }
        }
        return ADC;
    }
    static uint16_t read_mv(uint8_t channel) { return adc_millivolts(read_raw(channel), VrefMillivolts); }
};

}  // namespace avr
}  // namespace hal
