#pragma once
// Event bits that interrupt handlers (AVR) or the simulated devices (host) raise
// for the firmware's event loop. Shared by both HAL implementations so the
// firmware core sees the same set on the chip and on the host.
#include <stdint.h>

namespace hal {

enum EventBit : uint8_t {
    kEventAlarm   = 1u << 0,  // the clock reached the programmed deadline
    kEventUartRx  = 1u << 1,  // a byte arrived on the log UART
    kEventRadio   = 1u << 2,  // radio interrupt line (CC2420 FIFOP)
    kEventBumper  = 1u << 3,  // front bumper switch closed
    kEventBumperRear = 1u << 4,  // rear bumper switch closed
};

// Why the MCU last came out of reset (ATmega128 MCUCSR bits, same values).
enum ResetFlag : uint8_t {
    kResetPowerOn  = 1u << 0,  // PORF
    kResetExternal = 1u << 1,  // EXTRF
    kResetBrownOut = 1u << 2,  // BORF
    kResetWatchdog = 1u << 3,  // WDRF
    kResetJtag     = 1u << 4,  // JTRF
};

}  // namespace hal
