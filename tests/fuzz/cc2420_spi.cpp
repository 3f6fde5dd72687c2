// Fuzz harness cc2420_spi: the CC2420 model's SPI command stream (host-sim/radio), as a
// firmware (ours, or the public MicaZ stacks) drives it: bytes in on MOSI inside CSn frames,
// with time passing between frames so the chip's timed events (oscillator, calibration,
// transmissions) run, and the power pins toggled.
// Input: records [ctl][n][n SPI bytes]: ctl bits 0-5 the time before the frame in 32 us units
// (0..2 ms), bit 6 pulses RESETn, bit 7 toggles VREG_EN; the n bytes go in one CSn-low frame.
// The chip starts powered. It sits on a medium with a chip that listens, so what it transmits
// is received there, and one that sends a data frame every 5 ms, so that it has something to
// receive. A crash, a hang or a sanitizer report is the failure; the RX FIFO never holds more
// than the chip's 128 bytes.
#include <cstddef>
#include <cstdint>
#include <array>
#include <cstdlib>
#include <memory>

#include "drivers/cc2420_definitions.hpp"
#include "radio/cc2420_model.hpp"
#include "radio/medium.hpp"

namespace {

struct Chip {
    explicit Chip(const uint64_t& now)
        : model(sim::Cc2420Model::Env{[&now] { return now; }, [this](uint64_t at) { wake = at; }, nullptr}) {}
    sim::Cc2420Model model;
    uint64_t wake = UINT64_MAX;
};

void frame(sim::Cc2420Model& m, const uint8_t* bytes, size_t n);

// Runs every chip's due events in time order up to t; the talker strobes STXON every 5 ms.
struct Air {
    uint64_t now = 0, next_talk = 3000000;
    std::array<Chip*, 3> chips{};   // the fuzzed chip, the listener, the talker

    void run_to(uint64_t t) {
        for (int guard = 0; guard < 100000; ++guard) {
            Chip* next = nullptr;
            for (Chip* c : chips)
                if (!next || c->wake < next->wake) next = c;
            const uint64_t at = next->wake < next_talk ? next->wake : next_talk;
            if (at > t) break;
            now = at > now ? at : now;
            if (at == next_talk && next_talk <= next->wake) {
                const uint8_t stxon[] = {cc2420::STXON};
                frame(chips[2]->model, stxon, 1);
                next_talk += 5000000;
                continue;
            }
            next->wake = UINT64_MAX;
            next->model.service();
        }
        now = t;
    }
};

void frame(sim::Cc2420Model& m, const uint8_t* bytes, size_t n) {
    m.set_csn(false);
    for (size_t i = 0; i < n; ++i) m.spi_byte(bytes[i]);
    m.set_csn(true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    Air air;
    sim::Medium medium(sim::MediumParams{});
    auto chip = std::make_unique<Chip>(air.now), peer = std::make_unique<Chip>(air.now),
         talker = std::make_unique<Chip>(air.now);
    air.chips = {chip.get(), peer.get(), talker.get()};
    medium.attach(&chip->model, sim::Position{0, 0});
    medium.attach(&peer->model, sim::Position{3, 0});
    medium.attach(&talker->model, sim::Position{0, 3});
    for (Chip* c : air.chips) {
        c->model.set_vreg_en(true);
        c->model.set_resetn(true);
    }
    // The listener on channel 26, address recognition off (it takes every frame), and the
    // talker: oscillator on, MDMCTRL0 (the reset value without ADR_DECODE), tuned; the listener
    // in RX, the talker with a broadcast data frame in its TX FIFO (PAN 0xA11E, from 0x0002).
    const uint8_t osc[] = {cc2420::SXOSCON};
    frame(peer->model, osc, 1);
    frame(talker->model, osc, 1);
    air.run_to(air.now + 1000000);
    const uint16_t fsctrl = uint16_t(0x4000 | cc2420::freq_for_channel(26));
    const uint8_t tune[] = {cc2420::MDMCTRL0, 0x02, 0xE2, cc2420::FSCTRL, uint8_t(fsctrl >> 8), uint8_t(fsctrl),
                            cc2420::SRXON};
    frame(peer->model, tune, sizeof tune);
    frame(talker->model, tune, sizeof tune - 1);
    const uint8_t load[] = {cc2420::TXFIFO, 9 + 8 + 2, 0x41, 0x88, 0x01, 0x1E, 0xA1, 0xFF, 0xFF, 0x02, 0x00,
                            0x01,          0x03,       0x02, 0x00, 0x01, 0x05, 0x02, 0x00};
    frame(talker->model, load, sizeof load);
    bool vreg = true;
    for (size_t i = 0; i + 2 <= size;) {
        const uint8_t ctl = data[i], n = data[i + 1];
        i += 2;
        const size_t len = n < size - i ? n : size - i;
        air.run_to(air.now + uint64_t(ctl & 0x3F) * 32000);
        if (ctl & 0x40) {
            chip->model.set_resetn(false);
            chip->model.set_resetn(true);
        }
        if (ctl & 0x80) chip->model.set_vreg_en(vreg = !vreg);
        frame(chip->model, data + i, len);
        i += len;
        if (chip->model.rx_fifo_bytes() > cc2420::kFifoSize || peer->model.rx_fifo_bytes() > cc2420::kFifoSize)
            std::abort();
    }
    air.run_to(air.now + 10000000);   // 10 ms: transmissions end, the listener receives
    return 0;
}
