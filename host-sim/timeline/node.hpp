#pragma once
// A node on the simulation's timeline, whatever runs it: the AVR firmware ELF
// under simavr (AvrNode) or the same firmware built for the host HAL
// (NativeNode). The timeline counts CPU cycles of the robot's 7.3728 MHz clock.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sim {

class Node {
public:
    virtual ~Node() = default;

    // Runs the node until the global timeline reaches `global_cycle`.
    virtual void run_until(uint64_t global_cycle) = 0;
    // False when the last run_until found the node asleep through it, so that nothing of it but
    // its clock changed (Timeline::ran_last_quantum leaves it out).
    virtual bool ran_last() const { return true; }
    // The node's time on the global timeline, in CPU cycles.
    virtual uint64_t global_cycle() const = 0;
    virtual uint64_t boot_cycle() const = 0;

    virtual void write_eeprom(uint16_t addr, const std::vector<uint8_t>& bytes) = 0;
    virtual std::vector<uint8_t> read_eeprom(uint16_t addr, uint16_t n) const = 0;
    // Bytes typed into UART0 at global cycle `at`.
    virtual void inject_uart(uint64_t at, const std::string& bytes) = 0;
    // Drives an input pin from the outside world (a bumper, a radio's FIFOP).
    virtual void drive_pin(char port, uint8_t bit, bool level) = 0;

    enum class State { Running, Stopped, Crashed };
    virtual State state() const = 0;
    virtual const std::string& stop_reason() const = 0;
    // Cycles spent asleep (an energy proxy; a native node's CPU takes no simulated time).
    virtual uint64_t sleep_cycles() const = 0;
    virtual const char* kind() const = 0;  // "simavr" or "native"

    // --- the robot board's I/O as the physical world sees it (boards/robot/board.hpp) ---
    // What drives the motors: per Timer1 channel the duty on its output pin
    // (OCR1A / OCR1B while COM1A1 / COM1B1 connect it, else 0: OC1A left side,
    // OC1B right side) and port C's output latch and direction (the H-bridge
    // inputs IN1/IN2 of each side on PC0-PC3).
    struct MotorOutputs {
        uint8_t duty[2] = {0, 0};
        uint8_t portc = 0, ddrc = 0;
    };
    virtual MotorOutputs motor_outputs() const = 0;
    // The node sets `bit` in *word whenever motor_outputs() may change (its firmware runs), for
    // a reader that polls them; false: it cannot, read them every time.
    virtual bool flag_outputs(uint64_t* /*word*/, uint64_t /*bit*/) { return false; }
    // The analogue input on ADCn, in millivolts (the IR ranger on ADC0). The
    // firmware reads it through the 10-bit converter against AVCC, as on the chip.
    virtual void set_adc_millivolts(uint8_t channel, uint16_t mv) = 0;
    // Or ADCn is read from `source` (millivolts) each time the firmware converts it, where the
    // node can do that (native nodes; false: feed set_adc_millivolts instead).
    virtual bool sample_adc_from(uint8_t /*channel*/, std::function<uint16_t()> /*source*/) { return false; }
    // (The front bumper closes PD0 to ground: drive_pin('D', 0, !pressed); the rear one PD1.)

    // --- for a timeline that skips nodes asleep through whole quanta (native nodes) ---
    // True: the timeline runs the node only for quanta ending at or after must_run_from() (the
    // first one it must run for; 0: every quantum), and for the quanta it skipped calls
    // catch_up(prev, now) to bring it to the boundary `now` (`prev`: the one before). The node
    // writes 0 to *flag and *any when something from outside may wake it.
    virtual bool skips_quanta() const { return false; }
    virtual uint64_t must_run_from() const { return 0; }
    virtual void set_wake_flag(uint64_t* /*flag*/, uint64_t* /*any*/) {}
    virtual void catch_up(uint64_t /*prev*/, uint64_t /*now*/) {}

    // --- faults (host-sim/faults/): what happens to the node from outside, between quanta ---
    // An external reset now: the firmware starts over, finding `mcucsr_flags` in MCUCSR (EXTRF).
    // A node powered off ignores it.
    virtual void reset(uint8_t mcucsr_flags) = 0;
    // Off: no code runs, the motor outputs read 0 (the EEPROM is kept). On: the firmware starts
    // over with `mcucsr_flags` (PORF after a power cut, BORF after a brown-out). Its radio is the
    // radio's binding's business (Cc2420Model::power_off).
    virtual void set_powered(bool on, uint8_t mcucsr_flags) = 0;
    virtual bool powered() const = 0;
    // From now on the node's crystal runs off by `ppm` (signed): its own cycles advance
    // 1 + ppm 1e-6 per cycle of the global timeline.
    virtual void set_clock_ppm(double ppm) = 0;
    // The node's own cycle count at global cycle `global` (what its timers count).
    virtual uint64_t local_cycle(uint64_t global) const = 0;

    // Called for each byte the firmware writes to UART0, with its global cycle.
    std::function<void(uint8_t byte, uint64_t global_cycle)> on_uart_byte;
};

}  // namespace sim
