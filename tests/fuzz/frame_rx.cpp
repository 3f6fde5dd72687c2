// Fuzz harness frame_rx: the whole receive path a robot runs, on the firmware built for the
// host HAL (app::NodeApp over board::Host, its CC2420 model on the SPI, wired as a native
// node of the simulator is), fed frames over the air from a second radio on the same medium:
//   CC2420 model (address recognition, RX FIFO, footer) -> driver (FIFOP, SPI reads) ->
//   net::decode_frame -> Flooder::on_receive (dedup, forward queue) -> slot and state
//   messages -> NodeApp's slot sync -> RobotBehavior::on_state and the game's decision.
// The robot also transmits (forwards, its own state), so the TX path runs too.
//
// Input: byte 0 picks the node: information level (bits 0-2, modulo 5), beacon image
// (bit 7) and game index 0..3 (bits 3-4) in a 2-against-2 game. Then records, each
//   gap (1 byte: the frame goes on air gap * 8 ms after the previous one ended)
//   n   (1 byte: bits 0-6 the length; bit 7 clear: n bytes of MPDU, the FCS appended
//        (n <= 125); bit 7 set: the n bytes (<= 127) are the whole MPDU, FCS as given)
//   the bytes
// At most 48 records and 16 s of simulated time per input. A sanitizer report, an uncaught
// exception or a hang is the failure. With FRAME_RX_LOG set, the node's UART log goes to stderr.
//
// Speed: a node boots once per configuration (the radio's start-up takes most of a short
// input's time); each input starts from a copy of that booted state: the Device and the
// chip model copied back, the application's bytes too (NodeApp is trivially copyable), a
// fresh medium. So every input runs from the same state: deterministic, and a crash input
// replays alone.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "app/node_app.hpp"
#include "board.hpp"
#include "core/event_loop.hpp"
#include "core/experiment_config.hpp"
#include "core/node_config.hpp"
#include "hal/host/device.hpp"
#include "net/fcs.hpp"
#include "radio/cc2420_model.hpp"
#include "radio/medium.hpp"

namespace {

using App = app::NodeApp<board::Host>;
static_assert(std::is_trivially_copyable<App>::value, "the snapshot copies the application's bytes");
using Device = hal::host::Device;
constexpr uint64_t kTicksPerMs = Device::kTicksPerSecond / 1000;   // 115.2: rounded down, fine for gaps
constexpr uint8_t kChannel = 26;

uint64_t ticks_to_ns(uint64_t t) { return t * 1000000000ull / Device::kTicksPerSecond; }
uint64_t ns_to_ticks_up(uint64_t ns) {
    return uint64_t(((unsigned __int128)ns * Device::kTicksPerSecond + 999999999u) / 1000000000u);
}

// One node with its chip, booted once; restore() puts it back to the booted state.
class Rig {
public:
    explicit Rig(uint8_t pick) : role_(pick & 0x80 ? core::Role::Beacon : core::Role::Robot) {
        chip_ = std::make_unique<sim::Cc2420Model>(sim::Cc2420Model::Env{
            [this] { return ticks_to_ns(dev_.now()); }, [this](uint64_t at) { chip_wake_ns_ = at; },
            [this](sim::Cc2420Model::Pin p, bool level) { chip_pin(p, level); }});
        sender_ = std::make_unique<sim::Cc2420Model>(sim::Cc2420Model::Env{
            [this] { return ticks_to_ns(dev_.now()); }, [](uint64_t) {}, nullptr});   // never powered
        dev_.spi_slave = [this](uint8_t b) { return chip_->spi_byte(b); };
        dev_.on_pin_write = [this](char port, uint8_t bit, bool level) {
            if (port == 'B' && bit == 0) chip_->set_csn(level);
            else if (port == 'A' && bit == 5) chip_->set_vreg_en(level);
            else if (port == 'A' && bit == 6) chip_->set_resetn(level);
        };
        dev_.on_time = [this](uint64_t) {
            if (chip_wake_ns_ != UINT64_MAX && ticks_to_ns(dev_.now()) >= chip_wake_ns_) {
                chip_wake_ns_ = UINT64_MAX;
                chip_->service();
            }
        };
        const bool log = std::getenv("FRAME_RX_LOG");
        dev_.on_uart_tx = [log](uint8_t b) {
            if (log) std::fputc(b, stderr);
        };
        configure(pick);
        new_medium();
        {
            Device::Scope scope(dev_);
            new (&app_) App(role_);
            app().boot();
        }
        run_to(dev_.now() + 20 * kTicksPerMs);   // the radio is up and listening
        saved_dev_ = dev_;
        saved_chip_ = *chip_;
        saved_wake_ = chip_wake_ns_;
        std::memcpy(&saved_app_, &app_, sizeof(App));
    }

    void restore() {
        dev_ = saved_dev_;
        *chip_ = saved_chip_;
        chip_wake_ns_ = saved_wake_;
        std::memcpy(&app_, &saved_app_, sizeof(App));
        new_medium();
    }

    void run_ms(uint64_t ms) { run_to(dev_.now() + ms * kTicksPerMs); }

    // On air from 1 ms from now; runs the node to 2 ms past the frame's end.
    void send(std::vector<uint8_t> mpdu) {
        const uint64_t start = ticks_to_ns(dev_.now()) + 1000000;
        const uint64_t air_ns = (cc2420::kSyncHeaderBytes + 1 + mpdu.size()) * 32000;
        medium_->transmit(sender_id_, start, std::move(mpdu), 0.0, kChannel);
        run_to(ns_to_ticks_up(start + air_ns) + 2 * kTicksPerMs);
    }

private:
    App& app() { return *std::launder(reinterpret_cast<App*>(&app_)); }

    void configure(uint8_t pick) {
        const uint8_t index = (pick >> 3) & 3;
        core::NodeConfig c = core::default_config(role_);
        c.node_id = role_ == core::Role::Beacon ? 254 : uint16_t(1 + index);
        c.group = index < 2 ? game::Group::kEast : game::Group::kWest;
        c.level = core::InfoLevel((pick & 7) % 5);
        uint8_t block[core::kConfigSize];
        core::encode_config(c, block);
        std::copy(block, block + sizeof block, dev_.eeprom.begin() + core::kConfigAddress);
        core::ExperimentConfig e = core::default_experiment();
        e.L = 5;
        e.k = 2;
        e.tau2 = 30;
        e.w2 = 20;
        e.n_east = 2;
        e.n_west = 2;
        e.game_index = index;
        e.queue_order = index & 1;
        e.start_slot = 1;
        uint8_t exp[core::kExperimentSize];
        core::encode_experiment(e, exp);
        std::copy(exp, exp + sizeof exp, dev_.eeprom.begin() + core::kExperimentAddress);
    }

    void new_medium() {
        medium_ = std::make_unique<sim::Medium>(sim::MediumParams{});
        medium_->attach(chip_.get(), sim::Position{0, 0});
        sender_id_ = medium_->attach(sender_.get(), sim::Position{5, 0});
    }

    void chip_pin(sim::Cc2420Model::Pin p, bool level) {
        switch (p) {
        case sim::Cc2420Model::Pin::Fifo: dev_.drive_pin('B', 7, level); break;
        case sim::Cc2420Model::Pin::Fifop:
            dev_.drive_pin('E', 6, level);
            if (level) dev_.raise(hal::kEventRadio);   // INT6, rising edge
            break;
        case sim::Cc2420Model::Pin::Sfd: dev_.drive_pin('D', 4, level); break;
        case sim::Cc2420Model::Pin::Cca: dev_.drive_pin('D', 6, level); break;
        default: break;
        }
    }

    // The main loop as a native node runs it: dispatch, kick the watchdog, sleep to the next
    // deadline or the chip's next event. A reset (watchdog, console) boots a new application.
    void run_to(uint64_t target) {
        Device::Scope scope(dev_);
        for (;;) {
            try {
                core::EventLoop<board::Host>::dispatch(app());
                board::Host::Watchdog::kick();
                if (dev_.pending()) continue;
                uint64_t wake = target;
                if (dev_.alarm_armed() && dev_.alarm_at() < wake) wake = dev_.alarm_at();
                if (chip_wake_ns_ != UINT64_MAX) {
                    const uint64_t t = ns_to_ticks_up(chip_wake_ns_);
                    if (t < wake) wake = t > dev_.now() ? t : dev_.now();
                }
                dev_.advance_to(wake);
                if (wake >= target && !dev_.pending()) return;
            } catch (const hal::host::ResetRequest& r) {
                dev_.reset(r.flags);
                new (&app_) App(role_);
                app().boot();
            }
        }
    }

    core::Role role_;
    Device dev_, saved_dev_;
    std::unique_ptr<sim::Cc2420Model> chip_, sender_;
    sim::Cc2420Model saved_chip_{sim::Cc2420Model::Env{}};
    std::unique_ptr<sim::Medium> medium_;
    int sender_id_ = 0;
    uint64_t chip_wake_ns_ = UINT64_MAX, saved_wake_ = UINT64_MAX;
    alignas(App) unsigned char app_[sizeof(App)];
    alignas(App) unsigned char saved_app_[sizeof(App)];
};

Rig& rig_for(uint8_t pick) {
    const uint8_t key = uint8_t(pick & 0x9F);
    static std::map<uint8_t, std::unique_ptr<Rig>> rigs;
    auto& r = rigs[key];
    if (!r) r = std::make_unique<Rig>(key);
    return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    Rig& rig = rig_for(data[0]);
    rig.restore();   // booted, the radio up and listening (a robot searches for the beacon)
    size_t i = 1;
    uint64_t gaps_ms = 0;
    for (int frames = 0; i + 2 <= size && frames < 48 && gaps_ms <= 16000; ++frames) {
        const uint8_t gap = data[i], n = data[i + 1];
        i += 2;
        const bool raw = n & 0x80;
        size_t len = n & 0x7F;
        if (!raw && len > 125) len = 125;
        if (len > size - i) len = size - i;
        std::vector<uint8_t> mpdu(data + i, data + i + len);
        i += len;
        if (!raw) {
            const uint16_t fcs = net::fcs16(mpdu.data(), uint8_t(mpdu.size()));
            mpdu.push_back(uint8_t(fcs));
            mpdu.push_back(uint8_t(fcs >> 8));
        }
        rig.run_ms(uint64_t(gap) * 8);
        gaps_ms += uint64_t(gap) * 8 + 6;
        rig.send(std::move(mpdu));
    }
    rig.run_ms(50);   // forwards and replies still due
    return 0;
}
