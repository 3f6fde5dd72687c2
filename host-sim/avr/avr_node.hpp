#pragma once
// One simulated ATmega128 running a firmware image (avr/firmware.hpp) under simavr, with the
// workarounds for simavr 1.6 that our firmware can hit (docs/simavr-workarounds.md).
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "avr/firmware.hpp"
#include "timeline/local_clock.hpp"
#include "timeline/node.hpp"
#include "timeline/sim_error.hpp"

struct avr_t;
struct avr_irq_t;

namespace sim {

class AdcOnDemand;
class MicazLeds;
class SharedFlash;
class Timer0Async;
class TimerHold;
class WatchdogFix;

class AvrNode : public Node {
public:
    // `index` is the node's place in the simulation (0-based), `boot_cycle`
    // the global cycle at which it powers on, `reset_flags` the MCUCSR bits the
    // firmware finds at its first boot (PORF for a power-on).
    AvrNode(int index, std::shared_ptr<const Firmware> fw, uint64_t boot_cycle, uint8_t reset_flags = 0x01);
    ~AvrNode();
    AvrNode(const AvrNode&) = delete;
    AvrNode& operator=(const AvrNode&) = delete;

    int index() const { return index_; }
    uint32_t frequency() const { return fw_->frequency; }
    uint64_t boot_cycle() const { return boot_cycle_; }
    // The node's time on the global timeline, in CPU cycles.
    uint64_t global_cycle() const;

    void write_eeprom(uint16_t addr, const std::vector<uint8_t>& bytes);
    std::vector<uint8_t> read_eeprom(uint16_t addr, uint16_t n) const;

    // Drives an input pin from the outside world (a bumper, a radio's FIFOP).
    // Uses simavr's "external" port state so a later PORTx write (pull-up on)
    // cannot override the level, as simavr 1.6 otherwise does.
    void drive_pin(char port, uint8_t bit, bool level);

    // Bytes typed into UART0 at global cycle `at`.
    void inject_uart(uint64_t at, const std::string& bytes);

    // Runs the node until the global timeline reaches `global_cycle`.
    void run_until(uint64_t global_cycle);
    bool ran_last() const override { return ran_last_; }

    State state() const { return state_; }
    const std::string& stop_reason() const { return stop_reason_; }
    uint64_t sleep_cycles() const { return sleep_cycles_; }
    // The most cycles a quantum ran past its end (an instruction's worth at most).
    uint64_t max_overshoot() const { return max_overshoot_; }
    // Calls into simavr's core (avr_run_one or a sleep's jump) so far.
    uint64_t steps() const { return steps_; }
    // On (the default): avr_run_one runs on from one instruction to the next up to the next
    // cycle timer or interrupt; off: one instruction a call, as simavr 1.6 has it. The run is
    // the same either way (avr_node.cpp, kRunOnCycles).
    void set_run_on(bool on) { run_on_ = on; }

    const char* kind() const { return "simavr"; }

    // The robot I/O read from and fed into simavr's registers and IRQs.
    MotorOutputs motor_outputs() const override;
    // The world reads motor_outputs() only after the firmware ran (or a reset or a power change).
    bool flag_outputs(uint64_t* word, uint64_t bit) override;
    void set_adc_millivolts(uint8_t channel, uint16_t mv) override;
    // simavr samples a conversion when the firmware reads ADCL: the source gives the
    // millivolts then (before simavr's own read), so nothing feeds the channel in between.
    bool sample_adc_from(uint8_t channel, std::function<uint16_t()> source) override;

    // Faults (timeline/node.hpp): simavr's reset with the flags in MCUCSR, power, the crystal.
    void reset(uint8_t mcucsr_flags) override;
    void set_powered(bool on, uint8_t mcucsr_flags) override;
    bool powered() const override;
    void set_clock_ppm(double ppm) override;
    uint64_t local_cycle(uint64_t global) const override;

    avr_t* avr() { return avr_; }
    // The node's own flash array in avr()->flash, not the one it shares with the nodes that run
    // the same program (avr/shared_flash.hpp): before anything may write the flash (gdb).
    void own_flash();
    MicazLeds& leds() { return *leds_; }   // PA0-PA2 as the MicaZ LEDs (avr/micaz_leds.hpp)
    // Simulate Timer1's output waveform (off by default: see drop_timer1_events), e.g.
    // for a VCD trace of PB5/PB6 or a debugger looking at TCNT1.
    void simulate_timer1_waveform(bool on) {
        timer1_waveform_ = on;
        timer1_may_run_ = true;
    }

private:
    static void uart_out_hook(avr_irq_t* irq, uint32_t value, void* param);
    static void spdr_write_hook(avr_t* avr, uint16_t addr, uint8_t v, void* param);
    static void sleep_hook(avr_t* avr, uint64_t how_long);
    void deliver_uart_input();
    void restart(uint8_t mcucsr_flags);
    void drop_timer1_events();
    void outputs_changed();
    std::string crash_reason(uint32_t pc) const;

    int index_;
    std::shared_ptr<const Firmware> fw_;
    uint64_t boot_cycle_;
    avr_t* avr_ = nullptr;
    void* spi_module_ = nullptr;
    void* timer1_ = nullptr;   // simavr's Timer1 module (avr_io_t)
    std::unique_ptr<SharedFlash> shared_flash_;   // avr_->flash: the program's one copy
    std::unique_ptr<WatchdogFix> watchdog_fix_;   // the reset flags and watchdog as on the chip
    std::unique_ptr<TimerHold> timer_hold_;       // a stopped timer keeps its count
    std::unique_ptr<Timer0Async> timer0_async_;   // Timer0's asynchronous busy flags
    std::unique_ptr<AdcOnDemand> adc_on_demand_;   // sample_adc_from's sources (made at the first)
    bool timer1_waveform_ = false;
    // The firmware ran (or the node was reset) since Timer1's events were last dropped: only
    // then can it have started them again (drop_timer1_events).
    bool timer1_may_run_ = true;
    uint64_t* outputs_word_ = nullptr;   // flagged when the firmware runs (not the fast path): flag_outputs
    uint64_t outputs_bit_ = 0;
    State state_ = State::Running;
    std::string stop_reason_;
    std::string last_error_;   // simavr's latest error line for this core (avr/simavr_errors.hpp)
    uint64_t sleep_cycles_ = 0;
    uint64_t max_overshoot_ = 0;
    uint64_t steps_ = 0;
    bool ran_last_ = true;          // the last run_until ran code (not asleep through it)
    bool run_on_ = true;
    std::deque<std::pair<uint64_t, std::string>> uart_input_;
    uint8_t external_mask_[7] = {}, external_value_[7] = {};
    LocalClock clock_;              // the node's cycles (avr_->cycle) against the global timeline
    bool powered_ = true;
    uint64_t off_global_ = 0;       // while off: the global cycle the timeline reached
    std::unique_ptr<MicazLeds> leds_;
    LogExpander log_expander_;      // UART0's log tokens back to text (avr/log_text.hpp)
};

}  // namespace sim
