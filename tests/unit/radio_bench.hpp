#pragma once
// Test bench: the CC2420 driver on the host HAL against the CC2420 model, plus
// "peer" chips on the same medium driven byte by byte by the test (a second
// transmitter, jammers). One clock: the host Device's.
#include <functional>
#include <memory>
#include <vector>

#include "board.hpp"
#include "radio/cc2420_model.hpp"
#include "drivers/cc2420.hpp"
#include "hal/host/device.hpp"
#include "radio/medium.hpp"

namespace radio_test {

using Model = sim::Cc2420Model;

inline uint64_t ticks_to_ns(uint64_t t) { return t * 1000000000ull / hal::host::Device::kTicksPerSecond; }

class Bench {
public:
    explicit Bench(sim::MediumParams p = {}) : medium(p), scope_(dev) {
        chip = make_model(&chip_wake_, [this](Model::Pin pin, bool level) { drive(pin, level); });
        medium.attach(chip.get(), sim::Position{0, 0});
        dev.spi_slave = [this](uint8_t b) { return chip->spi_byte(b); };
        dev.on_pin_write = [this](char port, uint8_t bit, bool level) {
            if (port == 'B' && bit == 0) chip->set_csn(level);
            if (port == 'A' && bit == 5) chip->set_vreg_en(level);
            if (port == 'A' && bit == 6) chip->set_resetn(level);
        };
        dev.on_time = [this](uint64_t) { run_models(); };
    }

    // A chip the test drives directly, at `pos`, powered, oscillator started.
    Model& add_peer(sim::Position pos) {
        peers_.push_back(std::make_unique<Peer>());
        Peer& p = *peers_.back();
        p.model = make_model(&p.wake, nullptr);
        medium.attach(p.model.get(), pos);
        p.model->set_vreg_en(true);
        p.model->set_resetn(true);
        strobe(*p.model, cc2420::SXOSCON);
        write_reg(*p.model, cc2420::FSCTRL, uint16_t(0x4000 | cc2420::freq_for_channel(26)));
        advance_us(1000);
        return *p.model;
    }

    static uint8_t spi(Model& m, std::initializer_list<uint8_t> bytes) {
        m.set_csn(false);
        uint8_t last = 0;
        for (uint8_t b : bytes) last = m.spi_byte(b);
        m.set_csn(true);
        return last;
    }
    static uint8_t strobe(Model& m, uint8_t s) { return spi(m, {s}); }
    static void write_reg(Model& m, uint8_t r, uint16_t v) { spi(m, {r, uint8_t(v >> 8), uint8_t(v)}); }

    // Loads `mpdu_without_fcs` and strobes STXON (AUTOCRC appends the FCS).
    void peer_send(Model& m, const std::vector<uint8_t>& mpdu) {
        strobe(m, cc2420::SFLUSHTX);
        m.set_csn(false);
        m.spi_byte(cc2420::TXFIFO);
        m.spi_byte(uint8_t(mpdu.size() + 2));
        for (uint8_t b : mpdu) m.spi_byte(b);
        m.set_csn(true);
        strobe(m, cc2420::STXON);
    }

    // Time moves tick by tick so peers driven from each_tick see every tick.
    void advance_ticks(uint64_t n) {
        for (uint64_t i = 0; i < n; ++i) dev.advance_to(dev.now() + 1);
    }
    void advance_us(uint64_t us) { advance_ticks((us * hal::host::Device::kTicksPerSecond + 999999) / 1000000); }
    void advance_to_tick(uint32_t t) {
        const int32_t d = int32_t(t - uint32_t(dev.now()));
        if (d > 0) advance_ticks(uint64_t(d));
    }

    std::function<void()> each_tick;   // e.g. a jammer re-arming itself

    hal::host::Device dev;
    sim::Medium medium;
    std::unique_ptr<Model> chip;

private:
    struct Peer {
        std::unique_ptr<Model> model;
        uint64_t wake = UINT64_MAX;
    };

    std::unique_ptr<Model> make_model(uint64_t* wake, std::function<void(Model::Pin, bool)> set_pin) {
        Model::Env e;
        e.now_ns = [this] { return ticks_to_ns(dev.now()); };
        e.wake_at = [wake](uint64_t at) { *wake = at; };
        e.set_pin = std::move(set_pin);
        return std::make_unique<Model>(std::move(e));
    }

    void drive(Model::Pin pin, bool level) {
        switch (pin) {
        case Model::Pin::Fifo: dev.drive_pin('B', 7, level); break;
        case Model::Pin::Fifop:
            dev.drive_pin('E', 6, level);
            if (level) dev.raise(hal::kEventRadio);   // INT6, rising edge
            break;
        case Model::Pin::Sfd: dev.drive_pin('D', 4, level); break;
        case Model::Pin::Cca: dev.drive_pin('D', 6, level); break;
        default: break;
        }
    }

    void run_models() {
        const uint64_t t = ticks_to_ns(dev.now());
        // Run every chip's due events in time order until none is due.
        for (int guard = 0; guard < 1000; ++guard) {
            uint64_t* best = nullptr;
            Model* which = nullptr;
            if (chip_wake_ <= t) {
                best = &chip_wake_;
                which = chip.get();
            }
            for (auto& p : peers_)
                if (p->wake <= t && (!best || p->wake < *best)) {
                    best = &p->wake;
                    which = p->model.get();
                }
            if (!best) break;
            *best = UINT64_MAX;
            which->service();
        }
        if (each_tick) each_tick();
    }

    uint64_t chip_wake_ = UINT64_MAX;
    std::vector<std::unique_ptr<Peer>> peers_;
    hal::host::Device::Scope scope_;
};

inline cc2420::Config test_config(uint16_t addr = 7) {
    return cc2420::Config{26, 0xA11E, addr, {1, 2, 3, 4, 5, 6, 7, 8}, -77, 31};
}

}  // namespace radio_test
