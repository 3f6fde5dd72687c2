// Fuzz harness cc2420_spi: the CC2420 model's SPI command stream (host-sim/radio), as a
// firmware (ours, or the public MicaZ stacks) drives it: bytes in on MOSI inside CSn frames,
// with time passing between frames so the chip's timed events (oscillator, calibration,
// transmissions) run, and the power pins toggled.
// Input: records [ctl][n][n SPI bytes]: ctl bits 0-5 the time before the frame in 32 us units
// (0..2 ms), bit 6 pulses RESETn, bit 7 toggles VREG_EN; the n bytes go in one CSn-low frame.
// The chip starts powered. It sits on a medium with a second chip that listens, so what it
// transmits is received there. A crash, a hang or a sanitizer report is the failure; the
// RX FIFO never holds more than the chip's 128 bytes.
#include <cstddef>
#include <cstdint>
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

void run_to(uint64_t& now, uint64_t t, Chip& a, Chip& b) {
    for (int guard = 0; guard < 100000; ++guard) {
        Chip* next = a.wake <= b.wake ? &a : &b;
        if (next->wake > t) break;
        now = next->wake > now ? next->wake : now;
        next->wake = UINT64_MAX;
        next->model.service();
    }
    now = t;
}

void frame(sim::Cc2420Model& m, const uint8_t* bytes, size_t n) {
    m.set_csn(false);
    for (size_t i = 0; i < n; ++i) m.spi_byte(bytes[i]);
    m.set_csn(true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    uint64_t now = 0;
    sim::Medium medium(sim::MediumParams{});
    auto chip = std::make_unique<Chip>(now), peer = std::make_unique<Chip>(now);
    medium.attach(&chip->model, sim::Position{0, 0});
    medium.attach(&peer->model, sim::Position{3, 0});
    bool vreg = true;
    for (Chip* c : {chip.get(), peer.get()}) {
        c->model.set_vreg_en(true);
        c->model.set_resetn(true);
    }
    // The peer listens on channel 26: oscillator on, tuned, RX on.
    const uint8_t osc[] = {cc2420::SXOSCON};
    frame(peer->model, osc, 1);
    run_to(now, now + 1000000, *chip, *peer);
    const uint16_t fsctrl = uint16_t(0x4000 | cc2420::freq_for_channel(26));
    const uint8_t tune[] = {cc2420::FSCTRL, uint8_t(fsctrl >> 8), uint8_t(fsctrl), cc2420::SRXON};
    frame(peer->model, tune, sizeof tune);
    for (size_t i = 0; i + 2 <= size;) {
        const uint8_t ctl = data[i], n = data[i + 1];
        i += 2;
        const size_t len = n < size - i ? n : size - i;
        run_to(now, now + uint64_t(ctl & 0x3F) * 32000, *chip, *peer);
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
    run_to(now, now + 10000000, *chip, *peer);   // 10 ms: transmissions end, the peer receives
    return 0;
}
