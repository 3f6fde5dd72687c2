#pragma once
// The host board: the robot board's pin map on the host HAL, for unit tests and
// for native nodes in the simulator. Same names as boards/robot/board.hpp.
#include <stdint.h>

#include "boards/robot_mechanics.hpp"

#include "hal/host/hal.hpp"

namespace board {

struct Host : RobotMechanics {
    static constexpr const char* kName = "host";
    static constexpr uint32_t kCpuHz = 7372800;
    static constexpr uint16_t kVccMillivolts = 3300;

    using Clock = hal::host::Clock;
    using Events = hal::host::Events;
    using Power = hal::host::Power;
    using Irq = hal::host::Irq;
    using Reset = hal::host::Reset;
    using Watchdog = hal::host::Watchdog;
    using Eeprom = hal::host::Eeprom;
    using Spi = hal::host::Spi;
    using Adc = hal::host::Adc<kVccMillivolts>;
    using Pwm = hal::host::Pwm;
    using LogUart = hal::host::LogUart;

    using RadioCsn = hal::host::Pin<'B', 0>;
    using RadioFifo = hal::host::Pin<'B', 7>;
    using RadioFifop = hal::host::Pin<'E', 6>;
    using RadioFifopIrq = hal::host::ExtInt<6>;
    using RadioSfd = hal::host::Pin<'D', 4>;
    using RadioCca = hal::host::Pin<'D', 6>;
    using RadioVregEn = hal::host::Pin<'A', 5>;
    using RadioResetn = hal::host::Pin<'A', 6>;

    static constexpr uint8_t kPwmLeft = 0;
    static constexpr uint8_t kPwmRight = 1;
    using MotorLeftIn1 = hal::host::Pin<'C', 0>;
    using MotorLeftIn2 = hal::host::Pin<'C', 1>;
    using MotorRightIn1 = hal::host::Pin<'C', 2>;
    using MotorRightIn2 = hal::host::Pin<'C', 3>;

    static constexpr uint8_t kAdcIrFront = 0;
    using Bumper = hal::host::Pin<'D', 0>;                   // front
    using BumperIrq = hal::host::ExtInt<0>;                  // bumper closure: falling edge
    using BumperRear = hal::host::Pin<'D', 1>;
    using BumperRearIrq = hal::host::ExtInt<1>;
};

}  // namespace board
