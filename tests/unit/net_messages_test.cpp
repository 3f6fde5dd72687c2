// The versioned network messages: round trips and strict rejection.
#include <gtest/gtest.h>

#include "net/messages.hpp"

namespace {

TEST(Messages, SlotRoundTrip) {
    net::SlotMsg m{513, 123456, 1000, 3000, 0};
    uint8_t b[net::kSlotBodySize];
    ASSERT_EQ(net::encode_slot(m, b, sizeof b), net::kSlotBodySize);
    net::SlotMsg d{};
    ASSERT_EQ(net::decode_slot(b, sizeof b, d), net::MsgError::Ok);
    EXPECT_EQ(d.slot, 513);
    EXPECT_EQ(d.elapsed_us, 123456u);
    EXPECT_EQ(d.comm_ms, 1000);
    EXPECT_EQ(d.move_ms, 3000);
    EXPECT_EQ(d.flags, 0);   // an assistance node's
    m.flags = net::kSlotStandIn;
    net::encode_slot(m, b, sizeof b);
    ASSERT_EQ(net::decode_slot(b, sizeof b, d), net::MsgError::Ok);
    EXPECT_EQ(d.flags, net::kSlotStandIn);
    b[10] = 0x02;   // a flag this node does not know: not misread
    EXPECT_EQ(net::decode_slot(b, sizeof b, d), net::MsgError::BadField);
}

TEST(Messages, SlotRejectsImpossibleTiming) {
    uint8_t b[net::kSlotBodySize];
    net::SlotMsg d{};
    net::encode_slot(net::SlotMsg{1, 4000000, 1000, 3000, 0}, b, sizeof b);   // past the slot's end
    EXPECT_EQ(net::decode_slot(b, sizeof b, d), net::MsgError::BadField);
    net::encode_slot(net::SlotMsg{1, 0, 0, 3000, 0}, b, sizeof b);
    EXPECT_EQ(net::decode_slot(b, sizeof b, d), net::MsgError::BadField);
    EXPECT_EQ(net::decode_slot(b, sizeof b - 1, d), net::MsgError::BadLength);
    EXPECT_EQ(net::encode_slot(net::SlotMsg{}, b, sizeof b - 1), 0);
}

TEST(Messages, StateRoundTripAndFieldChecks) {
    net::StateMsg m{7, 1, net::VehicleType::SR, -3, 412, -1, 99};
    uint8_t b[net::kStateBodySize];
    ASSERT_EQ(net::encode_state(m, b, sizeof b), net::kStateBodySize);
    net::StateMsg d{};
    ASSERT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::Ok);
    EXPECT_EQ(d.id, 7);
    EXPECT_EQ(d.group, 1);
    EXPECT_EQ(d.type, net::VehicleType::SR);
    EXPECT_EQ(d.x, -3);
    EXPECT_EQ(d.t_e, 412);
    EXPECT_EQ(d.decision, -1);
    EXPECT_EQ(d.slot, 99);
    b[7] = 2;   // decision +2
    EXPECT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::BadField);
    for (const int8_t v : {net::kUndecided, net::kMoveFailed}) {   // the two values that are not actions
        b[7] = uint8_t(v);
        ASSERT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::Ok);
        EXPECT_EQ(d.decision, v);
    }
    b[7] = 0x7D;
    EXPECT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::BadField);
    b[7] = 0;
    b[3] = 2;   // no such type
    EXPECT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::BadField);
    b[3] = 0;
    b[2] = 2;   // no such group
    EXPECT_EQ(net::decode_state(b, sizeof b, d), net::MsgError::BadField);
}

TEST(Messages, HeaderChecksVersionTypeAndLength) {
    uint8_t p[32] = {};
    net::NetHeader h{net::kMsgSlot, 254, 9, 5, 0xC3, false};
    ASSERT_EQ(net::encode_header(h, p, sizeof p), net::kNetHeaderSize);
    EXPECT_EQ(net::kNetHeaderSize, 7);
    EXPECT_EQ(p[0], 2);                      // version 2: the epoch is in the header
    EXPECT_EQ(p[net::kHopsOffset], 5);
    EXPECT_EQ(p[net::kEpochOffset], 0xC3);
    net::encode_slot(net::SlotMsg{1, 0, 1000, 3000, 0}, p + net::kNetHeaderSize, net::kSlotBodySize);
    const uint8_t len = net::kNetHeaderSize + net::kSlotBodySize;
    net::NetHeader d{};
    const uint8_t* body = nullptr;
    uint8_t body_len = 0;
    ASSERT_EQ(net::decode_message(p, len, d, body, body_len), net::MsgError::Ok);
    EXPECT_EQ(d.origin, 254);
    EXPECT_EQ(d.seq, 9);
    EXPECT_EQ(d.hops_left, 5);
    EXPECT_EQ(d.epoch, 0xC3);
    EXPECT_EQ(body, p + net::kNetHeaderSize);
    EXPECT_EQ(body_len, net::kSlotBodySize);
    EXPECT_EQ(net::decode_message(p, len - 1, d, body, body_len), net::MsgError::BadLength);
    EXPECT_EQ(net::decode_message(p, len + 1, d, body, body_len), net::MsgError::BadLength);
    for (uint8_t n = 0; n < net::kNetHeaderSize; ++n)
        EXPECT_EQ(net::decode_message(p, n, d, body, body_len), net::MsgError::TooShort);
    p[0] = 3;   // a newer format
    EXPECT_EQ(net::decode_message(p, len, d, body, body_len), net::MsgError::BadVersion);
    p[0] = 1;   // the older format, without the epoch
    EXPECT_EQ(net::decode_message(p, len, d, body, body_len), net::MsgError::BadVersion);
    p[0] = net::kNetVersion;
    p[1] = net::kMsgSlot | net::kLeaving;   // the origin's last message: same type, flagged
    ASSERT_EQ(net::decode_message(p, len, d, body, body_len), net::MsgError::Ok);
    EXPECT_EQ(d.type, net::kMsgSlot);
    EXPECT_TRUE(d.leaving);
    d.leaving = true;
    uint8_t q[net::kNetHeaderSize];
    ASSERT_EQ(net::encode_header(d, q, sizeof q), net::kNetHeaderSize);
    EXPECT_EQ(q[1], net::kMsgSlot | net::kLeaving);
    p[1] = 0x55;
    EXPECT_EQ(net::decode_message(p, len, d, body, body_len), net::MsgError::BadType);
}

}  // namespace
