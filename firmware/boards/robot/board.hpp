#pragma once
// The robot board: an ATmega128 at 7.3728 MHz with a CC2420 wired as on the
// MicaZ (docs/radio.md), two DC-motor sides on
// Timer1 fast PWM with H-bridge direction pins on port C, the front Sharp
// GP2Y0A21 IR ranger on ADC0, bumper switches on INT0 (front) and INT1 (rear) and the log on UART0.
// Every pin and clock choice of the robot lives here.
#include <stdint.h>

#include "boards/robot_mechanics.hpp"

#include "hal/avr/adc.hpp"
#include "hal/avr/clock.hpp"
#include "hal/avr/eeprom.hpp"
#include "hal/avr/extint.hpp"
#include "hal/avr/gpio.hpp"
#include "hal/avr/irq.hpp"
#include "hal/avr/power.hpp"
#include "hal/avr/pwm.hpp"
#include "hal/avr/spi.hpp"
#include "hal/avr/uart.hpp"
#include "hal/avr/watchdog.hpp"

// F_CPU comes from the build (firmware/CMakeLists.txt, ALLEY_F_CPU) so avr-libc sees it too.
static_assert(F_CPU == 7372800UL, "the robot board runs at 7.3728 MHz (MicaZ crystal, exact UART rates)");

namespace board {

struct Robot : RobotMechanics {
    static constexpr const char* kName = "robot";
    static constexpr uint32_t kCpuHz = F_CPU;
    static constexpr uint16_t kVccMillivolts = 3300;   // also AVCC = ADC reference

    using Clock = hal::avr::Clock;
    using Events = hal::avr::Events;
    using Power = hal::avr::Power;
    using Irq = hal::avr::Irq;
    using Reset = hal::avr::Reset;
    using Watchdog = hal::avr::Watchdog;
    using Eeprom = hal::avr::Eeprom;
    using Spi = hal::avr::Spi;
    using Adc = hal::avr::Adc<kVccMillivolts>;
    using Pwm = hal::avr::Pwm;
    using LogUart = hal::avr::Uart0<115200>;

    // CC2420, MicaZ wiring
    using RadioCsn = hal::avr::Pin<hal::avr::PortB, 0>;
    using RadioFifo = hal::avr::Pin<hal::avr::PortB, 7>;
    using RadioFifop = hal::avr::Pin<hal::avr::PortE, 6>;  // INT6
    using RadioFifopIrq = hal::avr::ExtInt<6>;
    using RadioSfd = hal::avr::Pin<hal::avr::PortD, 4>;
    using RadioCca = hal::avr::Pin<hal::avr::PortD, 6>;
    using RadioVregEn = hal::avr::Pin<hal::avr::PortA, 5>;
    using RadioResetn = hal::avr::Pin<hal::avr::PortA, 6>;

    // Motors: PWM channel 0 = OC1A (PB5) left side, 1 = OC1B (PB6) right side;
    // H-bridge inputs IN1/IN2 per side on port C (IN1 high = forward).
    static constexpr uint8_t kPwmLeft = 0;
    static constexpr uint8_t kPwmRight = 1;
    using MotorLeftIn1 = hal::avr::Pin<hal::avr::PortC, 0>;
    using MotorLeftIn2 = hal::avr::Pin<hal::avr::PortC, 1>;
    using MotorRightIn1 = hal::avr::Pin<hal::avr::PortC, 2>;
    using MotorRightIn2 = hal::avr::Pin<hal::avr::PortC, 3>;

    // Sensors
    static constexpr uint8_t kAdcIrFront = 0;              // PF0 / ADC0
    // Bumpers, front and rear (along the robot's heading): a switch each, closing to ground
    // (pull-up on); a closure is a falling edge. Two, because a robot can be hit at both ends
    // in one slot, and the contract prices each collision.
    using Bumper = hal::avr::Pin<hal::avr::PortD, 0>;       // INT0
    using BumperIrq = hal::avr::ExtInt<0>;
    using BumperRear = hal::avr::Pin<hal::avr::PortD, 1>;   // INT1
    using BumperRearIrq = hal::avr::ExtInt<1>;
};

}  // namespace board
