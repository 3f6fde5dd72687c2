// The CC2420 model on its own: reset values, status, timing, the MicaZ-stack
// SPI habits it must accept, and the radio medium's reception rules.
#include <gtest/gtest.h>

#include <cmath>

#include "net/fcs.hpp"
#include "net/frame.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using Model = sim::Cc2420Model;
namespace c = cc2420;

uint16_t read_reg(Model& m, uint8_t r) {
    m.set_csn(false);
    m.spi_byte(uint8_t(r | c::kRegRead));
    const uint8_t hi = m.spi_byte(0), lo = m.spi_byte(0);
    m.set_csn(true);
    return uint16_t(hi << 8 | lo);
}

std::vector<uint8_t> frame(uint8_t seq, uint8_t n, uint16_t src = 9) {
    std::vector<uint8_t> body(n, seq);
    net::DataFrame f{seq, 0xA11E, net::kBroadcast, src, body.data(), n};
    std::vector<uint8_t> out(127);
    out.resize(net::encode_frame(f, out.data(), 127, false));
    return out;
}

// A peer set up as a receiver on the alley PAN, RX on.
void listen(Bench& b, Model& m) {
    m.set_csn(false);
    const uint8_t pan[2] = {0x1E, 0xA1};
    m.spi_byte(uint8_t(c::kRamAccess | (c::RAM_PANID & 0x7F)));
    m.spi_byte(uint8_t((c::RAM_PANID >> 1) & 0xC0));
    m.spi_byte(pan[0]);
    m.spi_byte(pan[1]);
    m.set_csn(true);
    Bench::strobe(m, c::SRXON);
    b.advance_us(400);
}

TEST(Cc2420Model, ResetValuesAndManfid) {
    Bench b;
    Model& m = b.add_peer({0, 0});
    EXPECT_EQ(read_reg(m, c::MANFIDL), 0x233D);
    EXPECT_EQ(read_reg(m, c::MANFIDH), 0x3000);
    EXPECT_EQ(read_reg(m, c::MAIN), 0xF800);
    EXPECT_EQ(read_reg(m, c::MDMCTRL0), 0x0AE2);
    EXPECT_EQ(read_reg(m, c::IOCFG0), 0x0040);
    EXPECT_EQ(read_reg(m, c::TXCTRL), 0xA0FF);
    EXPECT_EQ(read_reg(m, c::SYNCWORD), 0xA70F);
    Bench::write_reg(m, c::MANFIDL, 0x1111);   // read only
    EXPECT_EQ(read_reg(m, c::MANFIDL), 0x233D);
    // A software reset through MAIN.RESETn puts the registers back.
    Bench::write_reg(m, c::IOCFG0, 0x007F);
    Bench::write_reg(m, c::MAIN, 0x0000);
    Bench::write_reg(m, c::MAIN, 0xF800);
    EXPECT_EQ(read_reg(m, c::IOCFG0), 0x0040);
}

TEST(Cc2420Model, OscillatorStartsAfter860us) {
    Bench b;
    Model& m = b.add_peer({0, 0});
    Bench::strobe(m, c::SXOSCOFF);
    EXPECT_FALSE(Bench::strobe(m, c::SNOP) & c::XOSC16M_STABLE);
    Bench::strobe(m, c::SXOSCON);
    b.advance_us(800);
    EXPECT_FALSE(Bench::strobe(m, c::SNOP) & c::XOSC16M_STABLE);
    b.advance_us(100);
    EXPECT_TRUE(Bench::strobe(m, c::SNOP) & c::XOSC16M_STABLE);
}

TEST(Cc2420Model, AcceptsAnExtraByteAfterARegisterWrite) {
    Bench b;
    Model& m = b.add_peer({0, 0});
    Bench::spi(m, {c::IOCFG0, 0x00, 0x7F, 0x00});   // the trailing 0x00 is an SNOP
    EXPECT_EQ(read_reg(m, c::IOCFG0), 0x007F);
    // Two accesses in one CSn frame work too.
    Bench::spi(m, {c::IOCFG1, 0x00, 0x05, c::MDMCTRL1, 0x05, 0x00});
    EXPECT_EQ(read_reg(m, c::IOCFG1), 0x0005);
    EXPECT_EQ(read_reg(m, c::MDMCTRL1), 0x0500);
}

TEST(Cc2420Model, TwoStepTxLoadAndSfdTiming) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    const auto mpdu = frame(1, 8);
    Bench::strobe(tx, c::SFLUSHTX);
    Bench::spi(tx, {c::TXFIFO, uint8_t(mpdu.size() + 2)});   // the length byte alone
    tx.set_csn(false);
    tx.spi_byte(c::TXFIFO);
    for (uint8_t x : mpdu) tx.spi_byte(x);
    tx.set_csn(true);
    Bench::strobe(tx, c::STXON);
    EXPECT_TRUE(Bench::strobe(tx, c::SNOP) & c::TX_ACTIVE);
    b.advance_us(340);   // turnaround 192 us + preamble and SFD 160 us = 352 us
    EXPECT_FALSE(tx.pin(Model::Pin::Sfd));
    b.advance_us(30);
    EXPECT_TRUE(tx.pin(Model::Pin::Sfd));
    b.advance_us((1 + mpdu.size() + 2) * 32 - 60);
    EXPECT_TRUE(tx.pin(Model::Pin::Sfd));
    b.advance_us(60);
    EXPECT_FALSE(tx.pin(Model::Pin::Sfd));
    EXPECT_FALSE(Bench::strobe(tx, c::SNOP) & c::TX_ACTIVE);
    const auto* air = b.medium.frame_bytes(1);
    ASSERT_NE(air, nullptr);
    EXPECT_TRUE(std::equal(mpdu.begin(), mpdu.end(), air->begin()));
    EXPECT_TRUE(net::fcs_ok(air->data(), air->size()));
}

TEST(Cc2420Model, RxFifoReadSpreadOverSeveralCsnFrames) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    Model& rx = b.add_peer({5, 0});
    listen(b, rx);
    Bench::write_reg(rx, c::IOCFG0, 127);
    const auto mpdu = frame(4, 6);
    b.peer_send(tx, mpdu);
    b.advance_us(1500);
    ASSERT_TRUE(rx.pin(Model::Pin::Fifop));
    ASSERT_TRUE(rx.pin(Model::Pin::Fifo));
    rx.set_csn(false);
    rx.spi_byte(c::RXFIFO | c::kRegRead);
    const uint8_t len = rx.spi_byte(0);
    rx.set_csn(true);
    ASSERT_EQ(len, mpdu.size() + 2);
    std::vector<uint8_t> got;
    rx.set_csn(false);
    rx.spi_byte(c::RXFIFO | c::kRegRead);
    for (size_t i = 0; i < mpdu.size(); ++i) got.push_back(rx.spi_byte(0));
    rx.set_csn(true);
    EXPECT_EQ(got, mpdu);
    rx.set_csn(false);
    rx.spi_byte(c::RXFIFO | c::kRegRead);
    const int8_t rssi = int8_t(rx.spi_byte(0));
    const uint8_t crc_corr = rx.spi_byte(0);
    rx.set_csn(true);
    EXPECT_TRUE(crc_corr & 0x80);
    EXPECT_NEAR(rssi + c::kRssiOffset, -40 - 30 * std::log10(5.0), 1.0);
    EXPECT_FALSE(rx.pin(Model::Pin::Fifo));
    EXPECT_FALSE(rx.pin(Model::Pin::Fifop));
}

TEST(Cc2420Model, FifopFollowsThresholdAndPolarity) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    Model& rx = b.add_peer({5, 0});
    listen(b, rx);
    Bench::write_reg(rx, c::IOCFG0, uint16_t(c::IOCFG0_FIFOP_POLARITY | 127));   // active low, as TinyOS sets it
    EXPECT_TRUE(rx.pin(Model::Pin::Fifop));
    b.peer_send(tx, frame(1, 4));
    b.advance_us(1500);
    EXPECT_FALSE(rx.pin(Model::Pin::Fifop));
}

TEST(Medium, OqpskBitErrorModel) {
    EXPECT_GT(sim::Medium::oqpsk_ber(std::pow(10.0, -10.0 / 10)), 0.3);   // near chance far below the noise
    double prev = 1;
    for (double db = -10; db <= 10; db += 1) {
        const double ber = sim::Medium::oqpsk_ber(std::pow(10.0, db / 10));
        EXPECT_LE(ber, prev);
        prev = ber;
    }
    EXPECT_LT(sim::Medium::oqpsk_ber(std::pow(10.0, 6.0 / 10)), 1e-6);
    EXPECT_GT(sim::Medium::packet_error_rate(-3.0, 30), 0.95);
    EXPECT_NEAR(sim::Medium::packet_error_rate(0.0, 30), 0.039, 0.002);   // the waterfall sits near 0 dB
    EXPECT_LT(sim::Medium::packet_error_rate(4.0, 30), 1e-7);
}

// Three peers on a line at x = xa, xm, xc metres (nodes 1, 2, 3; node 0 is the bench's own
// chip), the middle one listening.
struct Line {
    Bench b;
    Model& a;
    Model& m;
    Model& c;
    Line(double xa, double xm, double xc)
        : a(b.add_peer({xa, 0})), m(b.add_peer({xm, 0})), c(b.add_peer({xc, 0})) {
        listen(b, m);
    }
};

// A - B - C: A and C cannot hear each other; B hears both.
TEST(Medium, HiddenTerminalsCollideAtTheMiddle) {
    Line l(0, 40, 80);
    EXPECT_LT(l.b.medium.rx_power_dbm(1, 3, 0), -95);   // out of range
    EXPECT_GT(l.b.medium.rx_power_dbm(1, 2, 0), -95);
    l.b.peer_send(l.a, frame(1, 20));
    l.b.advance_us(200);
    l.b.peer_send(l.c, frame(2, 20));
    l.b.advance_us(3000);
    EXPECT_FALSE(l.m.pin(Model::Pin::Fifop));
    EXPECT_EQ(l.m.counters().rx_ok, 0u);
    EXPECT_GE(l.b.medium.counters(2).collisions, 1u);
    // One at a time, both arrive.
    l.b.peer_send(l.a, frame(3, 20));
    l.b.advance_us(3000);
    l.b.peer_send(l.c, frame(4, 20));
    l.b.advance_us(3000);
    EXPECT_EQ(l.m.counters().rx_ok, 2u);
}

// A sender 5 km off reaches a listener at -151 dBm, 51 dB under the noise (past the medium's
// interaction range, 40 dB under it): the frame is not on that listener's air at all, neither
// in its energy nor bringing it events (nothing to lock on, not counted below sensitivity). At
// 300 m (-114 dBm) it is on the air, and counted below sensitivity.
TEST(Medium, AFaintFrameIsNotOnAFarListenersAir) {
    Line l(0, 300, 5000);   // a sends; m (node 2) is near, c (node 3) far
    Bench& b = l.b;
    listen(b, l.c);
    const double quiet = b.medium.energy_dbm(3, radio_test::ticks_to_ns(b.dev.now()));
    b.peer_send(l.a, frame(1, 20));
    b.advance_us(400);   // on air, past the SFD
    EXPECT_EQ(b.medium.energy_dbm(3, radio_test::ticks_to_ns(b.dev.now())), quiet);
    EXPECT_GT(b.medium.energy_dbm(2, radio_test::ticks_to_ns(b.dev.now())), quiet);
    b.advance_us(3000);
    EXPECT_EQ(b.medium.counters(3).below_sensitivity, 0u);
    EXPECT_EQ(b.medium.counters(2).below_sensitivity, 1u);
}

TEST(Medium, AStrongFrameCapturesTheReceiver) {
    Line l(0, 3, 60);   // m listens 3 m from a, 57 m from c
    l.b.peer_send(l.a, frame(1, 20));
    l.b.advance_us(100);
    l.b.peer_send(l.c, frame(2, 20));
    l.b.advance_us(3000);
    EXPECT_EQ(l.m.counters().rx_ok, 1u);
    EXPECT_EQ(l.b.medium.counters(2).collisions, 0u);
}

TEST(Medium, ExtraLossIsSeededAndNearItsRate) {
    auto run = [](uint64_t seed) {
        sim::MediumParams p;
        p.extra_loss = 0.2;
        p.seed = seed;
        Bench b(p);
        Model& tx = b.add_peer({0, 0});
        Model& rx = b.add_peer({5, 0});
        listen(b, rx);
        Bench::write_reg(rx, c::MDMCTRL0, uint16_t(c::kResetMdmctrl0 & ~c::MDMCTRL0_ADR_DECODE));
        for (int i = 0; i < 400; ++i) {
            b.peer_send(tx, frame(uint8_t(i), 5));
            b.advance_us(1200);
            Bench::strobe(rx, c::SFLUSHRX);
        }
        return b.medium.counters(2).link_losses;
    };
    const uint64_t lost = run(7);
    EXPECT_EQ(lost, run(7));   // same seed, same losses
    EXPECT_GT(lost, 50u);
    EXPECT_LT(lost, 110u);
}

}  // namespace
