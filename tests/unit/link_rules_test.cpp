// app::RadioLink's acceptance rules (docs/security.md, "Acceptance rules"), without keys:
// a robot takes unflagged slot messages only from the first assistance origin it heard,
// stand-in ones only from a robot whose state it heard, and binds a state's game id to the
// first origin heard with it. Dropped messages are counted (the "sec" line's bad_origin).
#include <gtest/gtest.h>

#include "app/radio_link.hpp"
#include "radio_bench.hpp"

namespace {

using radio_test::Bench;
using Link = app::RadioLink<board::Host>;

std::vector<uint8_t> frame(uint16_t origin, uint8_t seq, uint8_t type, const uint8_t* body, uint8_t n) {
    uint8_t msg[40];
    net::encode_header(net::NetHeader{type, origin, seq, 32, 1, false}, msg, sizeof msg);
    for (uint8_t i = 0; i < n; ++i) msg[net::kNetHeaderSize + i] = body[i];
    net::DataFrame d{seq, core::kDefaultPanId, net::kBroadcast, origin, msg, uint8_t(net::kNetHeaderSize + n)};
    std::vector<uint8_t> out(64);
    out.resize(net::encode_frame(d, out.data(), 64, false));
    return out;
}

struct Rig {
    Bench b;
    radio_test::Model& peer = b.add_peer(sim::Position{10, 0});
    Link link;
    uint8_t seq = 0;
    Rig() {
        core::NodeConfig c = core::default_config(core::Role::Robot);
        c.node_id = 5;
        link.set_robot(true);
        link.boot(c);
        link.listen();
        b.advance_us(500);
        b.dev.take();
    }
    app::SlotHeard slot(uint16_t origin, bool standin) {
        uint8_t body[net::kSlotBodySize];
        net::encode_slot(net::SlotMsg{4, 250000, 1000, 3000, uint8_t(standin ? net::kSlotStandIn : 0)}, body, sizeof body);
        b.peer_send(peer, frame(origin, seq++, net::kMsgSlot, body, sizeof body));
        b.advance_us(2500);
        return link.on_radio_event(board::Host::Clock::now());
    }
    bool state(uint16_t origin, uint16_t id) {
        uint8_t body[net::kStateBodySize];
        net::encode_state(net::StateMsg{id, 0, net::VehicleType::SR, -1, 0, net::kUndecided, 4}, body, sizeof body);
        b.peer_send(peer, frame(origin, seq++, net::kMsgState, body, sizeof body));
        b.advance_us(2500);
        link.on_radio_event(board::Host::Clock::now());
        net::StateMsg m;
        return link.pop_state(m);
    }
};

TEST(LinkRules, SlotMessagesOnlyFromTheAssistanceNode) {
    Rig r;
    EXPECT_TRUE(r.slot(254, false).heard);    // the first: the assistance node
    EXPECT_FALSE(r.slot(77, false).heard);    // another origin claiming to be it
    EXPECT_TRUE(r.slot(254, false).heard);
    EXPECT_TRUE(r.slot(9, true).heard);       // a stand-in while no robot of the game is known
    EXPECT_TRUE(r.state(9, 1));               // robot 9 is game robot 1
    EXPECT_TRUE(r.slot(9, true).heard);
    EXPECT_FALSE(r.slot(10, true).heard);     // now a flagged message only from a robot heard
    EXPECT_FALSE(r.slot(254, true).heard);
}

TEST(LinkRules, AStateIdIsBoundToItsFirstOrigin) {
    Rig r;
    EXPECT_TRUE(r.state(11, 2));
    EXPECT_FALSE(r.state(12, 2));                        // id 2 from another origin
    EXPECT_TRUE(r.state(11, 2));                         // still from the first
    EXPECT_FALSE(r.state(13, core::kMaxGameRobots));     // no game id at all
    EXPECT_TRUE(r.state(12, 3));
}

}  // namespace
