#include "hal/host/device.hpp"
#include "hal/host/hal.hpp"

#include <cstring>

namespace hal {
namespace host {

namespace {
thread_local Device* g_active = nullptr;  // HAL glue: which node's peripherals the facades act on
}

Device::Device() = default;

Device::Scope::Scope(Device& d) : previous_(g_active) { g_active = &d; }
Device::Scope::~Scope() { g_active = previous_; }

Device& Device::active() {
    if (!g_active) throw std::logic_error("host HAL used with no active Device (use Device::Scope)");
    return *g_active;
}

void Device::advance_to(uint64_t t) {
    if (t < now_) return;
    if (wdt_enabled_ && t >= wdt_deadline_) {
        now_ = wdt_deadline_;
        throw ResetRequest{kResetWatchdog};
    }
    now_ = t;
    if (on_time) on_time(now_);
    if (alarm_armed_ && now_ >= alarm_at_) {
        alarm_armed_ = false;
        pending_ |= kEventAlarm;
    }
}

void Device::set_alarm(uint32_t deadline) {
    // The firmware speaks 32-bit ticks that wrap; place the deadline on the
    // 64-bit timeline relative to now, as the AVR's signed compare does.
    const int32_t delta = int32_t(deadline - uint32_t(now_));
    if (delta <= 0) {
        alarm_armed_ = false;
        pending_ |= kEventAlarm;
        return;
    }
    alarm_at_ = now_ + uint64_t(delta);
    alarm_armed_ = true;
}

void Device::idle() {
    if (pending_) return;
    if (on_idle) {
        on_idle(*this);
        return;
    }
    if (alarm_armed_) advance_to(alarm_at_);
}

void Device::inject_uart(std::string_view bytes) {
    for (char c : bytes) uart_rx_.push_back(uint8_t(c));
    if (!bytes.empty()) pending_ |= kEventUartRx;
}

bool Device::uart_read(uint8_t& b) {
    if (uart_rx_.empty()) return false;
    b = uart_rx_.front();
    uart_rx_.pop_front();
    return true;
}

void Device::uart_write(uint8_t b) {
    if (on_uart_tx) on_uart_tx(b);
    else uart_tx_log.push_back(char(b));
}

bool Device::read_pin(char port, uint8_t bit) const {
    const Port& p = ports[port_index(port)];
    const uint8_t m = uint8_t(1u << bit);
    if (p.ddr & m) return p.port & m;       // output: reads back its own level
    if (p.driven & m) return (p.external & m) != 0;   // input: what the outside drives
    return (p.port & m) != 0;               // undriven input: the pull-up if it is on
}

void Device::write_pin(char port, uint8_t bit, bool level) {
    Port& p = ports[port_index(port)];
    const uint8_t m = uint8_t(1u << bit);
    p.port = level ? uint8_t(p.port | m) : uint8_t(p.port & ~m);
    if (on_pin_write) on_pin_write(port, bit, level);
}

void Device::set_ddr(char port, uint8_t bit, bool output) {
    Port& p = ports[port_index(port)];
    const uint8_t m = uint8_t(1u << bit);
    p.ddr = output ? uint8_t(p.ddr | m) : uint8_t(p.ddr & ~m);
}

namespace {
// INTn -> (port, bit) on the mega128, and the event its ISR raises (hal/src/avr/isr.cpp).
struct ExtIntLine {
    char port;
    uint8_t bit;
    uint8_t event;
};
constexpr ExtIntLine kExtInt[8] = {{'D', 0, kEventBumper}, {'D', 1, kEventBumperRear}, {'D', 2, 0}, {'D', 3, 0},
                                   {'E', 4, 0},            {'E', 5, 0}, {'E', 6, kEventRadio}, {'E', 7, 0}};
}  // namespace

void Device::drive_pin(char port, uint8_t bit, bool level) {
    const bool before = read_pin(port, bit);
    Port& p = ports[port_index(port)];
    const uint8_t m = uint8_t(1u << bit);
    p.driven |= m;
    p.external = level ? uint8_t(p.external | m) : uint8_t(p.external & ~m);
    const bool after = read_pin(port, bit);
    if (before == after) return;
    for (uint8_t n = 0; n < 8; ++n) {
        if (kExtInt[n].port != port || kExtInt[n].bit != bit) continue;
        const Edge e = ext_int_[n];
        if ((e == Edge::Rising && after) || (e == Edge::Falling && !after)) pending_ |= kExtInt[n].event;
    }
}

void Device::reset(uint8_t flags) {
    reset_flags = flags;
    alarm_armed_ = false;
    pending_ = 0;
    wdt_enabled_ = false;
    uart_rx_.clear();
    for (auto& p : ports) p.port = p.ddr = 0;
    pwm.fill(0);
    ext_int_.fill(Edge::Off);
}

void Eeprom::read(uint16_t addr, uint8_t* dst, uint16_t n) {
    auto& e = Device::active().eeprom;
    for (uint16_t i = 0; i < n; ++i) dst[i] = uint32_t(addr) + i < e.size() ? e[addr + i] : 0xFF;
}

void Eeprom::write(uint16_t addr, const uint8_t* src, uint16_t n) {
    auto& d = Device::active();
    for (uint16_t i = 0; i < n && uint32_t(addr) + i < d.eeprom.size(); ++i) {
        if (d.eeprom[addr + i] != src[i]) ++d.eeprom_writes[addr + i];   // an update, as the AVR's
        d.eeprom[addr + i] = src[i];
    }
}

void Device::eeprom_write_byte(uint16_t addr, uint8_t b) {
    if (eeprom_busy()) throw std::logic_error("EEPROM byte write while the last one is still going (poll busy())");
    if (addr >= eeprom.size()) return;
    eeprom[addr] = b;
    ++eeprom_writes[addr];
    eeprom_busy_until_ = now_ + kEepromByteTicks;
}

}  // namespace host
}  // namespace hal
