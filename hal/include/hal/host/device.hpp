#pragma once
// The host HAL's simulated microcontroller: one Device per node holds every
// peripheral's state (clock, alarm, events, EEPROM, UART, pins, SPI, ADC, PWM,
// watchdog). The static HAL facades in hal/host/hal.hpp act on the Device made
// active by a Device::Scope, so several nodes run in one process, each with its
// own state, and the firmware keeps the same static calls as on the AVR.
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hal/events.hpp"

namespace hal {
namespace host {

// Thrown by Watchdog::force_reset() (and by a watchdog that expires) to unwind
// the firmware back to whoever runs the node, which then reboots it.
struct ResetRequest {
    uint8_t flags;
};

class Device {
public:
    static constexpr uint32_t kTicksPerSecond = 115200;  // same tick as the AVR board's Timer3
    static constexpr uint16_t kEepromSize = 4096;
    static constexpr uint32_t kWatchdogTicks = kTicksPerSecond * 19 / 10;  // ~1.9 s, as WDTO_2S

    Device();

    // --- clock and alarm ---------------------------------------------------
    uint64_t now() const { return now_; }
    // Called whenever simulated time moves on (device models run their timed events).
    std::function<void(uint64_t now)> on_time;
    // Moves simulated time forward; raises kEventAlarm when the deadline is
    // reached. Throws ResetRequest when the enabled watchdog expires.
    void advance_to(uint64_t t);
    // Sets the time with none of that: for a scheduler that knows nothing falls due up to t.
    void skip_to(uint64_t t) { now_ = t; }
    void set_alarm(uint32_t deadline);
    void cancel_alarm() { alarm_armed_ = false; }
    bool alarm_armed() const { return alarm_armed_; }
    uint64_t alarm_at() const { return alarm_at_; }

    // --- events ------------------------------------------------------------
    void raise(uint8_t bits) { pending_ |= bits; }
    uint8_t take() {
        uint8_t e = pending_;
        pending_ = 0;
        return e;
    }
    uint8_t pending() const { return pending_; }

    // --- sleep -------------------------------------------------------------
    // Power::idle() with nothing pending calls on_idle if set (a simulator's
    // scheduler); otherwise it advances time to the alarm, if one is armed.
    std::function<void(Device&)> on_idle;
    void idle();

    // --- EEPROM ------------------------------------------------------------
    // (Out of line, as eeprom_writes: a simulation holds a thousand devices, whose hot fields stay
    // close together.)
    std::vector<uint8_t> eeprom = std::vector<uint8_t>(kEepromSize, 0xFF);   // erased: 0xFF
    // One byte's write time, 8.5 ms as the ATmega128's (datasheet: 8448 cycles of the
    // calibrated 1 MHz oscillator).
    static constexpr uint32_t kEepromByteTicks = kTicksPerSecond * 85 / 10000;
    // The asynchronous byte write (Eeprom::write_byte): busy for kEepromByteTicks after it.
    bool eeprom_busy() const { return now_ < eeprom_busy_until_; }
    void eeprom_write_byte(uint16_t addr, uint8_t b);
    // Byte writes per address (wear), by either write path.
    std::vector<uint32_t> eeprom_writes = std::vector<uint32_t>(kEepromSize, 0);

    // --- UART0 (log) -------------------------------------------------------
    std::function<void(uint8_t)> on_uart_tx;
    std::string uart_tx_log;  // everything written, when on_uart_tx is not set
    void inject_uart(std::string_view bytes);
    bool uart_read(uint8_t& b);
    void uart_write(uint8_t b);

    // --- GPIO --------------------------------------------------------------
    struct Port {
        uint8_t port = 0, ddr = 0;
        uint8_t external = 0;   // levels the outside world drives
        uint8_t driven = 0;     // pins the outside world drives at all
    };
    std::array<Port, 7> ports{};  // A..G
    static size_t port_index(char name) { return size_t(name - 'A'); }
    // Input level seen by the firmware: an output reads back its latch; an
    // input reads what the outside drives, or its pull-up (PORTx bit) when
    // nothing drives it.
    bool read_pin(char port, uint8_t bit) const;
    void write_pin(char port, uint8_t bit, bool level);
    void set_ddr(char port, uint8_t bit, bool output);
    // From the outside world. An edge on an enabled INTn line raises its event.
    void drive_pin(char port, uint8_t bit, bool level);
    std::function<void(char port, uint8_t bit, bool level)> on_pin_write;

    // --- external interrupts INT0-INT7 (PD0-PD3, PE4-PE7 on the mega128) ---
    // The event each line raises is the one its AVR ISR raises (hal/src/avr/isr.cpp).
    enum class Edge : uint8_t { Off, Rising, Falling };
    void ext_int_enable(uint8_t n, Edge e) { ext_int_[n & 7] = e; }
    Edge ext_int_edge(uint8_t n) const { return ext_int_[n & 7]; }

    // --- SPI master --------------------------------------------------------
    std::function<uint8_t(uint8_t)> spi_slave;  // none: reads 0xFF (floating MISO)
    uint8_t spi_transfer(uint8_t out) { return spi_slave ? spi_slave(out) : 0xFF; }

    // --- ADC and PWM --------------------------------------------------------
    // The analogue input of each ADC channel in millivolts; the firmware reads
    // it through a 10-bit conversion (hal::host::Adc), as on the AVR.
    std::array<uint16_t, 8> adc_mv{};
    // A channel with a source is read from it at each conversion instead (a model that
    // computes its input only when the firmware samples it).
    std::array<std::function<uint16_t()>, 8> adc_source{};
    uint16_t adc_input(uint8_t channel) const {
        const auto& src = adc_source[channel & 7];
        return src ? src() : adc_mv[channel & 7];
    }
    // Timer1's two outputs: the duty each drives (0: output disconnected, as
    // the AVR's Pwm::set(ch, 0) clears COM1x1).
    std::array<uint8_t, 2> pwm{};

    // --- watchdog and reset ------------------------------------------------
    void watchdog_enable() {
        wdt_enabled_ = true;
        watchdog_kick();
    }
    void watchdog_disable() { wdt_enabled_ = false; }
    void watchdog_kick() { wdt_deadline_ = now_ + kWatchdogTicks; }
    bool watchdog_enabled() const { return wdt_enabled_; }
    uint8_t reset_flags = kResetPowerOn;
    // Puts the peripherals back to their reset state (EEPROM and time survive).
    void reset(uint8_t flags);

    // --- activation --------------------------------------------------------
    class Scope {
    public:
        explicit Scope(Device& d);
        ~Scope();
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;
    private:
        Device* previous_;
    };
    static Device& active();

private:
    uint64_t now_ = 0;
    uint64_t alarm_at_ = 0;
    bool alarm_armed_ = false;
    uint8_t pending_ = 0;
    bool wdt_enabled_ = false;
    uint64_t wdt_deadline_ = 0;
    uint64_t eeprom_busy_until_ = 0;
    std::deque<uint8_t> uart_rx_;
    std::array<Edge, 8> ext_int_{};
};

}  // namespace host
}  // namespace hal
