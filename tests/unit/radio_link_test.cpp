// app::RadioLink on the host HAL against the CC2420 model: state messages out
// (send_state) and in (pop_state), duplicates dropped, slot messages give the slot position.
#include <gtest/gtest.h>

#include "app/radio_link.hpp"
#include "net/fcs.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using Link = app::RadioLink<board::Host>;

core::NodeConfig config(uint16_t id) {
    core::NodeConfig c = core::default_config(core::Role::Robot);
    c.node_id = id;
    return c;
}

// A frame as another robot's RadioLink would send it: 802.15.4 header + message.
std::vector<uint8_t> message_frame(uint16_t origin, uint8_t seq, uint8_t type, const uint8_t* body, uint8_t n,
                                   uint8_t hops = 32) {
    uint8_t msg[40];
    net::encode_header(net::NetHeader{type, origin, seq, hops, 1, false}, msg, sizeof msg);
    for (uint8_t i = 0; i < n; ++i) msg[net::kNetHeaderSize + i] = body[i];
    net::DataFrame d{seq, core::kDefaultPanId, net::kBroadcast, origin, msg, uint8_t(net::kNetHeaderSize + n)};
    std::vector<uint8_t> out(64);
    out.resize(net::encode_frame(d, out.data(), 64, false));
    return out;
}

// Runs the link's timers until its originated messages are on air.
void send_out(Bench& b, Link& link) {
    for (int i = 0; i < 100 && link.originate_pending(); ++i) {
        uint32_t t;
        if (link.next_wake(t)) b.advance_to_tick(t);
        link.on_timer(board::Host::Clock::now());
    }
}

// The state message in the `n`-th frame on air (1-based) and its network header.
::testing::AssertionResult state_on_air(const Bench& b, uint64_t n, net::NetHeader& h, net::StateMsg& m) {
    const auto* air = b.medium.frame_bytes(n);
    if (!air) return ::testing::AssertionFailure() << "no frame " << n << " on air";
    if (!net::fcs_ok(air->data(), air->size())) return ::testing::AssertionFailure() << "bad FCS";
    net::DataFrame d;
    if (net::decode_frame(air->data(), uint8_t(air->size()), true, d) != net::FrameError::Ok)
        return ::testing::AssertionFailure() << "not a data frame";
    if (d.dst != net::kBroadcast) return ::testing::AssertionFailure() << "not a broadcast: dst " << d.dst;
    const uint8_t* body;
    uint8_t blen;
    if (net::decode_message(d.payload, d.payload_len, h, body, blen) != net::MsgError::Ok)
        return ::testing::AssertionFailure() << "not a network message";
    if (h.type != net::kMsgState) return ::testing::AssertionFailure() << "message type " << int(h.type);
    if (net::decode_state(body, blen, m) != net::MsgError::Ok) return ::testing::AssertionFailure() << "bad state body";
    return ::testing::AssertionSuccess();
}

TEST(RadioLink, SendsAStateMessageAsABroadcastDataFrame) {
    Bench b;
    Link link;
    link.boot(config(5));
    ASSERT_TRUE(link.ok());
    EXPECT_FALSE(link.send_state(net::StateMsg{}, 0));   // radio off: nothing sent
    EXPECT_EQ(link.states_sent(), 0);
    link.listen();
    b.advance_us(500);
    const net::StateMsg m{5, 1, net::VehicleType::UR, 3, 17, -1, 9};
    ASSERT_TRUE(link.send_state(m, board::Host::Clock::now()));
    send_out(b, link);
    net::NetHeader h;
    net::StateMsg got;
    ASSERT_TRUE(state_on_air(b, 1, h, got));
    EXPECT_EQ(h.origin, 5);
    EXPECT_EQ(h.hops_left, Link::kHopLimit);   // by default it floods as far as any message
    EXPECT_EQ(got.id, 5);
    EXPECT_EQ(got.group, 1);
    EXPECT_EQ(got.type, net::VehicleType::UR);
    EXPECT_EQ(got.x, 3);
    EXPECT_EQ(got.t_e, 17);
    EXPECT_EQ(got.decision, -1);
    EXPECT_EQ(got.slot, 9);
    EXPECT_EQ(link.flood().counters().originated, 1);
    EXPECT_EQ(link.states_sent(), 1);
}

TEST(RadioLink, AStateGoesAsFarAsItsHopsAndWaitsItsTurn) {
    Bench b;
    Link link;
    link.boot(config(5));
    link.listen();
    b.advance_us(500);
    const uint32_t now = board::Host::Clock::now();
    ASSERT_TRUE(link.send_state(net::StateMsg{5, 0, net::VehicleType::SR, 1, 2, 1, 3}, now, 1));
    // The first is on the radio: the second is held, a third is refused until that has gone out.
    ASSERT_TRUE(link.send_state(net::StateMsg{5, 0, net::VehicleType::SR, 1, 2, 0, 3}, now, 1));
    EXPECT_FALSE(link.send_state(net::StateMsg{5, 0, net::VehicleType::SR, 1, 2, -1, 3}, now, 1));
    EXPECT_EQ(link.states_sent(), 2);
    send_out(b, link);
    net::NetHeader h;
    net::StateMsg got;
    ASSERT_TRUE(state_on_air(b, 1, h, got));
    EXPECT_EQ(h.hops_left, 1);   // every robot in range, no forwards
    EXPECT_EQ(got.decision, 1);
    ASSERT_TRUE(state_on_air(b, 2, h, got));
    EXPECT_EQ(h.hops_left, 1);
    EXPECT_EQ(got.decision, 0);
    EXPECT_EQ(b.medium.frame_bytes(3), nullptr);
    EXPECT_TRUE(link.send_state(net::StateMsg{5, 0, net::VehicleType::SR, 1, 2, -1, 3}, board::Host::Clock::now(), 1));
}

TEST(RadioLink, QueuesTheStatesItHearsAndDropsCopies) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Link link;
    link.boot(config(5));
    link.listen();
    b.advance_us(500);
    b.dev.take();
    net::StateMsg s;
    EXPECT_FALSE(link.pop_state(s));   // nothing heard yet
    uint8_t body[net::kStateBodySize];
    net::encode_state(net::StateMsg{7, 0, net::VehicleType::SR, -2, 40, 1, 11}, body, sizeof body);
    const auto f = message_frame(7, 3, net::kMsgState, body, sizeof body);
    for (int copy = 0; copy < 2; ++copy) {
        b.peer_send(peer, f);
        b.advance_us(2500);
        ASSERT_TRUE(b.dev.take() & hal::kEventRadio);
        EXPECT_FALSE(link.on_radio_event(board::Host::Clock::now()).heard);   // not a slot message
    }
    EXPECT_EQ(link.flood().counters().delivered, 1);
    EXPECT_EQ(link.flood().counters().duplicates, 1);
    EXPECT_EQ(link.flood().pending(), 1);   // queued once for forwarding
    net::encode_state(net::StateMsg{8, 1, net::VehicleType::UR, 4, 6, net::kUndecided, 11}, body, sizeof body);
    b.peer_send(peer, message_frame(8, 1, net::kMsgState, body, sizeof body));
    b.advance_us(2500);
    ASSERT_TRUE(b.dev.take() & hal::kEventRadio);
    link.on_radio_event(board::Host::Clock::now());
    EXPECT_EQ(link.states_heard(), 2);
    ASSERT_TRUE(link.pop_state(s));   // oldest first
    EXPECT_EQ(s.id, 7);
    EXPECT_EQ(s.group, 0);
    EXPECT_EQ(s.type, net::VehicleType::SR);
    EXPECT_EQ(s.x, -2);
    EXPECT_EQ(s.t_e, 40);
    EXPECT_EQ(s.decision, 1);
    EXPECT_EQ(s.slot, 11);
    ASSERT_TRUE(link.pop_state(s));
    EXPECT_EQ(s.id, 8);
    EXPECT_EQ(s.type, net::VehicleType::UR);
    EXPECT_EQ(s.decision, net::kUndecided);
    EXPECT_FALSE(link.pop_state(s));   // the copy was not queued
}

TEST(RadioLink, ASlotMessageSaysWhereTheSlotIs) {
    Bench b;
    auto& peer = b.add_peer(sim::Position{10, 0});
    Link link;
    link.boot(config(5));
    link.listen();
    b.advance_us(500);
    uint8_t body[net::kSlotBodySize];
    net::encode_slot(net::SlotMsg{4, 250000, 1000, 3000, 0}, body, sizeof body);
    b.peer_send(peer, message_frame(254, 4, net::kMsgSlot, body, sizeof body));
    b.advance_us(2500);
    const app::SlotHeard h = link.on_radio_event(board::Host::Clock::now());
    ASSERT_TRUE(h.heard);
    EXPECT_EQ(h.slot, 4);
    EXPECT_EQ(h.origin, 254);
    EXPECT_FALSE(h.standin);   // an assistance node's
    // 250 ms when loaded, plus the turnaround and the bytes on air: sync header (5), length,
    // MPDU (9-byte MAC header, network header, slot body), FCS.
    const uint32_t on_air = 5 + 1 + 9 + net::kNetHeaderSize + net::kSlotBodySize + 2;
    const uint32_t us = Link::ticks_to_us(h.elapsed_ticks);
    EXPECT_GE(us, 250000u + 192 + on_air * 32 - 20);
    EXPECT_LE(us, 250000u + 192 + on_air * 32 + 20);
}

}  // namespace
