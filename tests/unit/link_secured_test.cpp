// app::RadioLink with a key in EEPROM against the CC2420 model's security engine: a peer
// chip sends frames secured in line (KEY0, TXNONCE, CCM at STXON), the link decrypts them in
// its RX FIFO. It takes a fresh frame, drops (and counts by reason) a replayed counter, an
// unsecured frame and a frame under another key; what it sends is secured at its level.
#include <gtest/gtest.h>

#include "app/radio_link.hpp"
#include "core/key_store.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using radio_test::Model;
using Link = app::RadioLink<board::Host>;
using E = net::FrameError;

const uint8_t kKey[16] = {0xC0, 0xC1, 0xC2, 0xC3, 0xC4, 0xC5, 0xC6, 0xC7,
                          0xC8, 0xC9, 0xCA, 0xCB, 0xCC, 0xCD, 0xCE, 0xCF};

void write_ram(Model& m, uint16_t addr, const uint8_t* b, uint8_t n) {
    m.set_csn(false);
    m.spi_byte(uint8_t(cc2420::kRamAccess | (addr & 0x7F)));
    m.spi_byte(uint8_t((addr >> 1) & 0xC0));
    for (uint8_t i = 0; i < n; ++i) m.spi_byte(b[i]);
    m.set_csn(true);
}

struct Rig {
    Bench b;
    Model& peer = b.add_peer(sim::Position{10, 0});
    Link link;
    uint8_t seq = 0;
    explicit Rig(uint8_t level = 5) {
        core::KeyStore ks{1, level, {}};
        for (uint8_t i = 0; i < 16; ++i) ks.key[i] = kKey[i];
        uint8_t block[core::kKeyStoreSize];
        core::encode_key_store(ks, block);
        std::copy(block, block + core::kKeyStoreSize, b.dev.eeprom.begin() + core::kKeyStoreAddress);
        core::NodeConfig c = core::default_config(core::Role::Robot);
        c.node_id = 5;
        link.boot(c);
        link.listen();
        b.advance_us(500);
        b.dev.take();
    }
    // The peer sends a state message from origin/source 9 with frame counter `counter`, secured
    // under `key` (the peer's chip encrypts it as it goes out), or unsecured.
    void send(uint32_t counter, const uint8_t (&key)[16], bool secured = true) {
        uint8_t body[net::kStateBodySize], msg[32];
        net::encode_state(net::StateMsg{1, 0, net::VehicleType::SR, -1, 0, net::kUndecided, 4}, body, sizeof body);
        const uint8_t s = seq++;
        net::encode_header(net::NetHeader{net::kMsgState, 9, s, 32, 1, false}, msg, sizeof msg);
        for (uint8_t i = 0; i < sizeof body; ++i) msg[net::kNetHeaderSize + i] = body[i];
        net::DataFrame d{s, core::kDefaultPanId, net::kBroadcast, 9, msg, uint8_t(net::kNetHeaderSize + sizeof body)};
        std::vector<uint8_t> f(127);
        if (!secured) {
            f.resize(net::encode_frame(d, f.data(), 127, false));
            Bench::write_reg(peer, cc2420::SECCTRL0, 0x0000);
            b.peer_send(peer, f);
        } else {
            f.resize(net::encode_secured_frame(d, net::AuxHeader{5, counter, 1}, f.data(), 127));
            f.resize(f.size() + 4);   // the MIC, written by the engine
            uint8_t rk[16], nonce[13], block[16];
            for (uint8_t i = 0; i < 16; ++i) rk[i] = key[15 - i];
            write_ram(peer, 0x100, rk, 16);
            net::make_nonce(9, counter, 5, nonce);
            block[15] = 0x09;
            for (uint8_t i = 0; i < 13; ++i) block[14 - i] = nonce[i];
            block[1] = 0;
            block[0] = 1;
            write_ram(peer, 0x140, block, 16);
            Bench::write_reg(peer, cc2420::SECCTRL1, uint16_t(15u << 8 | 15u));
            Bench::write_reg(peer, cc2420::SECCTRL0, uint16_t(0x0100 | (1u << 2) | 3u));   // CCM, M = 4, KEY0
            b.peer_send(peer, f);
        }
        b.advance_us(3000);
        link.on_radio_event(board::Host::Clock::now());
    }
};

TEST(LinkSecured, TakesFreshFramesAndDropsReplayUnsecuredAndForeignKeys) {
    Rig r;
    ASSERT_TRUE(r.link.secured());
    r.send(7, kKey);
    EXPECT_EQ(r.link.states_heard(), 1);
    EXPECT_EQ(r.link.frame_stats()[E::Ok], 1);
    r.send(7, kKey);   // the same counter again (a new flooding sequence number): a replay
    EXPECT_EQ(r.link.frame_stats()[E::Replay], 1);
    r.send(6, kKey);   // an older one
    EXPECT_EQ(r.link.frame_stats()[E::Replay], 2);
    r.send(0, kKey, false);
    EXPECT_EQ(r.link.frame_stats()[E::Unsecured], 1);
    uint8_t other[16];
    for (uint8_t i = 0; i < 16; ++i) other[i] = uint8_t(kKey[i] ^ (i == 3));
    r.send(20, other);
    EXPECT_EQ(r.link.frame_stats()[E::MicFail], 1);
    EXPECT_EQ(r.link.states_heard(), 1);   // none of the dropped ones reached the application
    r.send(8, kKey);                       // a fresh one still does
    EXPECT_EQ(r.link.states_heard(), 2);
}

TEST(LinkSecured, SendsSecuredFramesWithANewCounterEach) {
    Rig r;
    for (int i = 0; i < 2; ++i) {
        ASSERT_TRUE(r.link.send_state(net::StateMsg{2, 0, net::VehicleType::SR, -1, 0, net::kUndecided, 4},
                                      board::Host::Clock::now()));
        for (int k = 0; k < 100 && r.link.originate_pending(); ++k) {
            uint32_t t;
            if (r.link.next_wake(t)) r.b.advance_to_tick(t);
            r.link.on_timer(board::Host::Clock::now());
        }
    }
    uint32_t last = 0;
    for (uint64_t n = 1; n <= 2; ++n) {
        const auto* air = r.b.medium.frame_bytes(n);
        ASSERT_NE(air, nullptr);
        net::DataFrame d;
        net::AuxHeader a;
        ASSERT_EQ(net::decode_secured_frame(air->data(), uint8_t(air->size()), true, {5, 1}, d, a), E::Ok);
        EXPECT_EQ(d.src, 5);
        if (n > 1) {
            EXPECT_GT(a.counter, last);
        }
        last = a.counter;
        // Ciphertext: in the clear the message would start with the flooding version and type.
        EXPECT_FALSE(d.payload[0] == net::kNetVersion && d.payload[1] == net::kMsgState);
    }
}

}  // namespace
