#pragma once
// Two PWM outputs on Timer1 in 8-bit fast PWM (mode 5), OC1A (PB5) and OC1B
// (PB6), clk/8: 3.6 kHz at 7.3728 MHz. simavr 1.6 lacks the phase-correct
// modes. Duty 0 disconnects the output (fast PWM would still emit a spike).
// Timer1's clock runs only while an output is connected: a free-running timer
// wakes nothing on the chip, but under simavr it is an event every period even
// while the CPU sleeps, which keeps a simulated idle robot from skipping time.
#include <avr/io.h>
#include <stdint.h>

namespace hal {
namespace avr {

struct Pwm {
    static constexpr uint8_t kChannels = 2;
    static void init() {
        PORTB &= uint8_t(~((1 << PB5) | (1 << PB6)));
        DDRB |= (1 << PB5) | (1 << PB6);
        TCCR1A = (1 << WGM10);
        TCCR1B = (1 << WGM12);   // clock stopped until set() connects an output
        OCR1A = 0;
        OCR1B = 0;
    }
    static void set(uint8_t channel, uint8_t duty) {
        const uint8_t com = channel == 0 ? (1 << COM1A1) : (1 << COM1B1);
        if (channel == 0) OCR1A = duty; else OCR1B = duty;
        if (duty) TCCR1A |= com; else TCCR1A &= uint8_t(~com);
        if (TCCR1A & ((1 << COM1A1) | (1 << COM1B1)))
            TCCR1B |= (1 << CS11);
        else
            TCCR1B &= uint8_t(~((1 << CS12) | (1 << CS11) | (1 << CS10)));
    }
    static uint8_t get(uint8_t channel) {
        if (channel == 0) return (TCCR1A & (1 << COM1A1)) ? uint8_t(OCR1A) : 0;
        return (TCCR1A & (1 << COM1B1)) ? uint8_t(OCR1B) : 0;
    }
};

}  // namespace avr
}  // namespace hal
