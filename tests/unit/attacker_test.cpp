// The attacker's radio on the medium (host-sim/attack/): energy bursts interfere but cannot be
// locked on, an antenna reads the frames on air, and an attacker replays, jams and forges
// through the same medium as the nodes.
#include <gtest/gtest.h>

#include "attack/attacker.hpp"
#include "attack/forge.hpp"
#include "drivers/cc2420_definitions.hpp"
#include "net/frame.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using Model = sim::Cc2420Model;
namespace c = cc2420;

std::vector<uint8_t> frame(uint8_t seq, uint8_t n) {
    std::vector<uint8_t> body(n, seq);
    net::DataFrame f{seq, 0xA11E, net::kBroadcast, 9, body.data(), n};
    std::vector<uint8_t> out(127);
    out.resize(net::encode_frame(f, out.data(), 127, false));
    return out;
}

void listen(Model& m) {
    Bench::write_reg(m, c::MDMCTRL0, uint16_t(c::kResetMdmctrl0 & ~c::MDMCTRL0_ADR_DECODE));
    Bench::strobe(m, c::SRXON);
}

uint64_t now_ns(Bench& b) { return radio_test::ticks_to_ns(b.dev.now()); }

// Runs the bench for `us` in 100 us steps, the attacker acting at each, as on a quantum.
void run(Bench& b, sim::attack::Attacker& a, uint64_t us) {
    for (uint64_t t = 0; t < us; t += 100) {
        b.advance_us(100);
        a.on_quantum(now_ns(b));
    }
}

TEST(Attack, AnEnergyBurstDestroysAFrameAndIsNeverLockedOn) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    Model& rx = b.add_peer({3, 0});
    listen(rx);
    b.advance_us(400);
    const int jammer = b.medium.attach_antenna({2, 0}, tx.channel());
    EXPECT_TRUE(b.medium.is_antenna(jammer));
    b.peer_send(tx, frame(1, 20));
    const uint64_t t = now_ns(b);
    b.medium.emit_energy(jammer, t + 600000, t + 900000, 0, tx.channel());   // inside the frame's air time
    b.advance_us(3000);
    EXPECT_EQ(rx.counters().rx_ok, 0u);
    EXPECT_GE(b.medium.counters(2).collisions, 1u);
    // Energy alone: CCA sees it, nobody locks on it, nothing is received.
    const uint64_t locked = b.medium.counters(2).locked;
    const uint64_t burst = b.medium.emit_energy(jammer, now_ns(b) + 1000, now_ns(b) + 3000000, 0, tx.channel());
    b.advance_us(1500);
    EXPECT_GT(b.medium.energy_dbm(2, now_ns(b)), -60.0);
    b.advance_us(3000);
    EXPECT_EQ(b.medium.counters(2).locked, locked);
    sim::Medium::FrameView v{};
    ASSERT_TRUE(b.medium.frame_view(burst, v));
    EXPECT_TRUE(v.bytes->empty());
    EXPECT_TRUE(v.truncated);
}

TEST(Attack, ReplaysWhatItHeardAndJamsReactively) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    Model& rx = b.add_peer({3, 0});
    listen(rx);
    b.advance_us(400);
    sim::ScenarioAttacker spec;
    spec.kind = sim::AttackKind::Replay;
    spec.delay = 0.002;
    sim::attack::Attacker replay(spec, b.medium, {1, 0}, tx.channel(), 0xA11E, 254);
    b.peer_send(tx, frame(1, 20));
    run(b, replay, 8000);
    EXPECT_EQ(replay.counters().heard, 1u);
    EXPECT_EQ(replay.counters().replayed, 1u);
    EXPECT_EQ(rx.counters().rx_ok, 2u);   // the original and the copy

    sim::ScenarioAttacker jam;
    jam.kind = sim::AttackKind::Jam;
    jam.mode = "reactive";
    jam.from = 9;
    sim::attack::Attacker jammer(jam, b.medium, {2, 0}, tx.channel(), 0xA11E, 254);
    Bench::strobe(rx, c::SFLUSHRX);
    b.peer_send(tx, frame(2, 40));
    run(b, jammer, 8000);
    EXPECT_EQ(jammer.counters().jammed_frames, 1u);
    EXPECT_EQ(rx.counters().rx_ok, 2u);   // destroyed
}

TEST(Attack, AForgedSlotMessageCopiesTheOriginsHeaderAStepAhead) {
    std::map<uint16_t, sim::attack::HeardOrigin> heard;
    sim::ScenarioAttacker a;
    a.seq_ahead = 127;
    // A slot message of 254 heard: seq 9, epoch 3.
    net::NetHeader h{net::kMsgSlot, 254, 9, 1, 3, false};
    uint8_t payload[32];
    uint8_t n = net::encode_header(h, payload, sizeof payload);
    n += net::encode_slot(net::SlotMsg{7, 100, 1000, 3000, 0}, payload + n, 16);
    net::DataFrame f{1, 0xA11E, net::kBroadcast, 254, payload, n};
    std::vector<uint8_t> m(127);
    m.resize(net::encode_frame(f, m.data(), 127, true));
    sim::attack::remember(heard, m);
    const std::vector<uint8_t> forged = sim::attack::forge_frame(a, 254, 0xA11E, 5, heard);
    net::NetHeader g{};
    const uint8_t* body = nullptr;
    uint8_t len = 0;
    ASSERT_TRUE(sim::attack::parse_heard(forged, g, body, len));   // a valid frame, FCS included
    EXPECT_EQ(g.origin, 254);
    EXPECT_EQ(g.seq, uint8_t(9 + 127));
    EXPECT_EQ(g.epoch, 3);
    net::SlotMsg s{};
    ASSERT_EQ(net::decode_slot(body, len, s), net::MsgError::Ok);
    EXPECT_EQ(s.slot, 7);
    EXPECT_EQ(sim::attack::mac_source(forged), 254);
    a.offset = 16;
    a.xor_mask = 4;
    const std::vector<uint8_t> changed = sim::attack::modified_copy(a, forged);
    ASSERT_TRUE(sim::attack::parse_heard(changed, g, body, len));   // the FCS was recomputed
    ASSERT_EQ(net::decode_slot(body, len, s), net::MsgError::Ok);
    EXPECT_EQ(s.slot, 7 ^ 4);
    a.offset = int(forged.size()) - 2;   // the FCS itself is never the byte changed
    EXPECT_TRUE(sim::attack::modified_copy(a, forged).empty());
}

}  // namespace
