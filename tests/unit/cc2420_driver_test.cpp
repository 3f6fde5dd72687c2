// The CC2420 driver (firmware/drivers/cc2420.hpp) on the host HAL against the
// CC2420 model (host-sim/radio/cc2420_model.*) and the radio medium.
#include <gtest/gtest.h>

#include "net/fcs.hpp"
#include "net/frame.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using Radio = cc2420::Radio<board::Host, 4, 48>;

std::vector<uint8_t> data_frame(uint16_t src, uint8_t seq, uint8_t payload_len, uint16_t pan = 0xA11E,
                                uint16_t dst = net::kBroadcast) {
    std::vector<uint8_t> body(payload_len);
    for (uint8_t i = 0; i < payload_len; ++i) body[i] = uint8_t(seq + i);
    net::DataFrame f{seq, pan, dst, src, body.data(), payload_len};
    std::vector<uint8_t> out(127);
    out.resize(net::encode_frame(f, out.data(), 127, false));
    return out;
}

cc2420::TxResult send(Bench& b, Radio& r, const std::vector<uint8_t>& mpdu) {
    if (!r.prepare(mpdu.data(), uint8_t(mpdu.size()))) return cc2420::TxResult::Failed;
    auto res = r.transmit(board::Host::Clock::now());
    for (int i = 0; i < 1000 && res == cc2420::TxResult::Pending; ++i) {
        b.advance_to_tick(r.wake_at());
        res = r.poll(board::Host::Clock::now());
    }
    return res;
}

TEST(Cc2420Driver, PowersUpAndConfiguresTheChip) {
    Bench b;
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    EXPECT_EQ(r.manfid(), 0x233D);
    EXPECT_EQ(r.version(), 3);
    EXPECT_EQ(b.chip->reg(cc2420::FSCTRL) & 0x3FF, 357 + 5 * 15);   // channel 26
    EXPECT_EQ(b.chip->reg(cc2420::TXCTRL) & 0x1F, 31);
    EXPECT_EQ(b.chip->reg(cc2420::IOCFG0) & 0x7F, 127);
    EXPECT_EQ(int8_t(b.chip->reg(cc2420::RSSI) >> 8), -77 + 45);
    EXPECT_TRUE(b.chip->reg(cc2420::MDMCTRL0) & cc2420::MDMCTRL0_ADR_DECODE);
    EXPECT_TRUE(b.chip->reg(cc2420::MDMCTRL0) & cc2420::MDMCTRL0_AUTOCRC);
    EXPECT_EQ(b.chip->ram(cc2420::RAM_PANID), 0x1E);
    EXPECT_EQ(b.chip->ram(cc2420::RAM_PANID + 1), 0xA1);
    EXPECT_EQ(b.chip->ram(cc2420::RAM_SHORTADR), 7);
    EXPECT_EQ(b.chip->ram(cc2420::RAM_IEEEADR + 7), 8);
    EXPECT_FALSE(r.is_on());   // off until the communication window
    EXPECT_TRUE(r.on());
    EXPECT_TRUE(r.is_on());
}

TEST(Cc2420Driver, ReportsAMissingChip) {
    hal::host::Device dev;   // nothing on the SPI: MISO floats high
    hal::host::Device::Scope s(dev);
    Radio r;
    EXPECT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::NoChip);
}

TEST(Cc2420Driver, ReportsAWrongChipAndADeadOscillator) {
    hal::host::Device dev;
    hal::host::Device::Scope s(dev);
    dev.spi_slave = [](uint8_t) -> uint8_t { return 0x12; };
    Radio r;
    EXPECT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::WrongChip);
    // A chip that answers MANFIDL but whose crystal never becomes stable.
    int reading = 0;
    dev.spi_slave = [&](uint8_t b) -> uint8_t {
        if (reading == 1) return reading = 2, 0x23;
        if (reading == 2) return reading = 0, 0x3D;
        if (b == (cc2420::MANFIDL | cc2420::kRegRead)) reading = 1;
        return 0x00;
    };
    Radio r2;
    EXPECT_EQ(r2.init(radio_test::test_config()), cc2420::InitResult::OscillatorTimeout);
}

TEST(Cc2420Driver, TransmitsWithCsmaAndTheChipAppendsTheFcs) {
    Bench b;
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    const auto mpdu = data_frame(7, 1, 10);
    EXPECT_EQ(send(b, r, mpdu), cc2420::TxResult::Sent);
    EXPECT_EQ(r.counters().tx_sent, 1);
    const auto* air = b.medium.frame_bytes(1);
    ASSERT_NE(air, nullptr);
    ASSERT_EQ(air->size(), mpdu.size() + 2);
    EXPECT_TRUE(std::equal(mpdu.begin(), mpdu.end(), air->begin()));
    EXPECT_TRUE(net::fcs_ok(air->data(), air->size()));
    // The chip is back in RX after the frame: a second one goes too.
    EXPECT_EQ(send(b, r, data_frame(7, 2, 3)), cc2420::TxResult::Sent);
    EXPECT_EQ(b.chip->counters().tx_frames, 2u);
}

TEST(Cc2420Driver, RefusesToPrepareWhileOff) {
    Bench b;
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    const auto mpdu = data_frame(7, 1, 10);
    EXPECT_FALSE(r.prepare(mpdu.data(), uint8_t(mpdu.size())));
    EXPECT_EQ(r.transmit(0), cc2420::TxResult::Failed);
}

TEST(Cc2420Driver, ReceivesIntoTheQueueWithRssiAndCrc) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    b.advance_us(400);
    b.dev.take();
    const auto mpdu = data_frame(9, 5, 12);
    b.peer_send(peer, mpdu);
    b.advance_us(192 + (6 + mpdu.size() + 2) * 32 + 50);
    EXPECT_TRUE(b.dev.take() & hal::kEventRadio);
    r.service();
    Radio::Frame f;
    ASSERT_TRUE(r.read(f));
    EXPECT_TRUE(f.crc_ok);
    ASSERT_EQ(f.len, mpdu.size());
    EXPECT_TRUE(std::equal(mpdu.begin(), mpdu.end(), f.data));
    // 0 dBm at 10 m with 40 dB at 1 m and exponent 3: -70 dBm.
    EXPECT_NEAR(f.rssi_dbm, -70, 1);
    EXPECT_GT(f.lqi, 50);
    EXPECT_FALSE(r.read(f));
    EXPECT_EQ(r.counters().rx_frames, 1);
}

TEST(Cc2420Driver, AddressRecognitionDropsOtherPansAndUnicastToOthers) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config(7)), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    b.advance_us(400);
    b.peer_send(peer, data_frame(9, 1, 4, 0x1234));                   // another PAN
    b.advance_us(2000);
    b.peer_send(peer, data_frame(9, 2, 4, 0xA11E, 8));                // unicast to 8
    b.advance_us(2000);
    b.peer_send(peer, data_frame(9, 3, 4, 0xA11E, 7));                // unicast to us
    b.advance_us(2000);
    r.service();
    Radio::Frame f;
    ASSERT_TRUE(r.read(f));
    EXPECT_EQ(f.data[2], 3);
    EXPECT_FALSE(r.read(f));
    EXPECT_EQ(b.chip->counters().rx_address_rejected, 2u);
}

TEST(Cc2420Driver, AFrameLeftAtOffDoesNotBlockTheNextWindow) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    b.advance_us(400);
    b.peer_send(peer, data_frame(9, 1, 8));
    b.advance_us(2000);
    r.off();   // the window closed before the frame was read
    EXPECT_TRUE(b.chip->pin(sim::Cc2420Model::Pin::Fifop));
    b.dev.take();
    ASSERT_TRUE(r.on());
    EXPECT_FALSE(b.chip->pin(sim::Cc2420Model::Pin::Fifop));
    b.advance_us(400);
    b.peer_send(peer, data_frame(9, 2, 8));
    b.advance_us(2000);
    EXPECT_TRUE(b.dev.take() & hal::kEventRadio);   // a fresh edge
    r.service();
    Radio::Frame f;
    ASSERT_TRUE(r.read(f));
    EXPECT_EQ(f.data[2], 2);
    EXPECT_FALSE(r.read(f));
}

TEST(Cc2420Driver, RecoversFromRxOverflow) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    b.advance_us(400);
    // Four 42-byte frames do not fit the 128-byte RX FIFO; nobody reads in between.
    for (uint8_t i = 0; i < 4; ++i) {
        b.peer_send(peer, data_frame(9, i, 30));
        b.advance_us(2500);
    }
    EXPECT_TRUE(b.chip->pin(sim::Cc2420Model::Pin::Fifop));
    EXPECT_FALSE(b.chip->pin(sim::Cc2420Model::Pin::Fifo));
    EXPECT_EQ(b.chip->counters().rx_overflow, 1u);
    r.service();
    EXPECT_EQ(r.counters().rx_overflow, 1);
    EXPECT_EQ(b.chip->rx_fifo_bytes(), 0u);
    // Receiving works again after the flush.
    b.peer_send(peer, data_frame(9, 9, 5));
    b.advance_us(2000);
    r.service();
    Radio::Frame f;
    ASSERT_TRUE(r.read(f));
    EXPECT_EQ(f.data[2], 9);
}

TEST(Cc2420Driver, ReportsABusyChannelAfterMaxBackoffs) {
    Bench b;
    auto& j1 = b.add_peer(sim::Position{5, 0});
    auto& j2 = b.add_peer(sim::Position{5, 1});
    Radio r;
    ASSERT_EQ(r.init(radio_test::test_config()), cc2420::InitResult::Ok);
    ASSERT_TRUE(r.on());
    b.advance_us(400);
    // Two jammers with long frames, each restarting as soon as it is done,
    // half a frame apart: the channel is never clear.
    const auto jam = data_frame(9, 0, 110);
    b.peer_send(j1, jam);
    b.advance_us(2000);
    b.peer_send(j2, jam);
    b.each_tick = [&] {
        for (auto* j : {&j1, &j2})
            if (!(Bench::strobe(*j, cc2420::SNOP) & cc2420::TX_ACTIVE)) Bench::strobe(*j, cc2420::STXON);
    };
    b.advance_us(500);
    EXPECT_FALSE(r.channel_clear());
    EXPECT_EQ(send(b, r, data_frame(7, 1, 5)), cc2420::TxResult::Busy);
    EXPECT_EQ(r.counters().cca_busy, 5);   // the first CCA and macMaxCSMABackoffs = 4 retries
    EXPECT_EQ(r.counters().tx_busy, 1);
    EXPECT_EQ(b.chip->counters().tx_frames, 0u);
    // Jamming stops: the channel clears and the frame goes.
    b.each_tick = nullptr;
    b.advance_us(10000);
    EXPECT_TRUE(r.channel_clear());
    EXPECT_EQ(send(b, r, data_frame(7, 2, 5)), cc2420::TxResult::Sent);
}

}  // namespace
