#pragma once
// The node firmware compiled for the host HAL, on the simulation's timeline:
// the same application code as the AVR image (app::NodeApp over board::Host),
// with its own hal::host::Device, so many run in one process without sharing
// state. The firmware's clock is the simulated clock (115200 ticks/s, 64 CPU
// cycles each); its code takes no simulated time.
#include <deque>
#include <memory>

#include "app/node_app.hpp"
#include "board.hpp"
#include "core/node_config.hpp"
#include "hal/host/device.hpp"
#include "node.hpp"

namespace sim {

class NativeNode : public Node {
public:
    static constexpr uint64_t kCyclesPerTick = 7372800 / hal::host::Device::kTicksPerSecond;

    NativeNode(core::Role image_role, uint64_t boot_cycle, uint8_t reset_flags = hal::kResetPowerOn);

    void run_until(uint64_t global_cycle) override;
    uint64_t global_cycle() const override { return boot_cycle_ + device_.now() * kCyclesPerTick; }
    uint64_t boot_cycle() const override { return boot_cycle_; }
    void write_eeprom(uint16_t addr, const std::vector<uint8_t>& bytes) override;
    std::vector<uint8_t> read_eeprom(uint16_t addr, uint16_t n) const override;
    void inject_uart(uint64_t at, const std::string& bytes) override;   // kept in time order
    void drive_pin(char port, uint8_t bit, bool level) override { device_.drive_pin(port, bit, level); }
    State state() const override { return State::Running; }
    const std::string& stop_reason() const override { return no_reason_; }
    uint64_t sleep_cycles() const override { return global_cycle() - boot_cycle_; }
    const char* kind() const override { return "native"; }
    MotorOutputs motor_outputs() const override;
    void set_adc_millivolts(uint8_t channel, uint16_t mv) override { device_.adc_mv[channel & 7] = mv; }
    bool sample_adc_from(uint8_t channel, std::function<uint16_t()> source) override {
        device_.adc_source[channel & 7] = std::move(source);
        return true;
    }

    hal::host::Device& device() { return device_; }
    // An attached device model's next event (device ticks): sleeps stop there
    // so its pins change on time (the radio model sets it).
    uint64_t wake_hint_tick = UINT64_MAX;
    unsigned boots() const { return boots_; }

private:
    using App = app::NodeApp<board::Host>;
    void boot(uint8_t reset_flags);
    void deliver_uart_input();
    uint64_t uart_input_tick() const;

    core::Role role_;
    uint64_t boot_cycle_;
    hal::host::Device device_;
    std::unique_ptr<App> app_;
    uint8_t first_reset_flags_;
    unsigned boots_ = 0;
    bool settled_ = false;   // the last run ended asleep, with nothing pending (run_until's fast path)
    std::deque<std::pair<uint64_t, std::string>> uart_input_;
    std::string no_reason_;
};

}  // namespace sim
