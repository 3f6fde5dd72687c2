#include "net/messages.hpp"

#include "net/byte_order.hpp"

namespace net {

MsgError decode_message(const uint8_t* p, uint8_t len, NetHeader& h, const uint8_t*& body, uint8_t& body_len) {
    if (len < kNetHeaderSize) return MsgError::TooShort;
    if (p[0] != kNetVersion) return MsgError::BadVersion;
    h.type = uint8_t(p[kTypeOffset] & ~kLeaving);
    h.leaving = p[kTypeOffset] & kLeaving;
    h.origin = le::get16(p + 2);
    h.seq = p[4];
    h.hops_left = p[kHopsOffset];
    h.epoch = p[kEpochOffset];
    body = p + kNetHeaderSize;
    body_len = uint8_t(len - kNetHeaderSize);
    switch (h.type) {
    case kMsgSlot: return body_len == kSlotBodySize ? MsgError::Ok : MsgError::BadLength;
    case kMsgState: return body_len == kStateBodySize ? MsgError::Ok : MsgError::BadLength;
    case kMsgProbe: return body_len <= kProbeMaxBody ? MsgError::Ok : MsgError::BadLength;
    default: return MsgError::BadType;
    }
}

uint8_t encode_header(const NetHeader& h, uint8_t* out, uint8_t cap) {
    if (cap < kNetHeaderSize) return 0;
    out[0] = kNetVersion;
    out[kTypeOffset] = uint8_t(h.type | (h.leaving ? kLeaving : 0));
    le::put16(out + 2, h.origin);
    out[4] = h.seq;
    out[kHopsOffset] = h.hops_left;
    out[kEpochOffset] = h.epoch;
    return kNetHeaderSize;
}

uint8_t encode_slot(const SlotMsg& m, uint8_t* out, uint8_t cap) {
    if (cap < kSlotBodySize) return 0;
    le::put16(out, m.slot);
    le::put32(out + 2, m.elapsed_us);
    le::put16(out + 6, m.comm_ms);
    le::put16(out + 8, m.move_ms);
    out[10] = m.flags;
    return kSlotBodySize;
}

MsgError decode_slot(const uint8_t* body, uint8_t len, SlotMsg& m) {
    if (len != kSlotBodySize) return MsgError::BadLength;
    m.slot = le::get16(body);
    m.elapsed_us = le::get32(body + 2);
    m.comm_ms = le::get16(body + 6);
    m.move_ms = le::get16(body + 8);
    m.flags = body[10];
    if (m.flags & uint8_t(~kSlotStandIn)) return MsgError::BadField;   // a meaning this node does not know
    // A window of zero length, or a position past the slot's end, is no clock to follow.
    if (m.comm_ms == 0 || m.move_ms == 0) return MsgError::BadField;
    if (m.elapsed_us >= (uint32_t(m.comm_ms) + m.move_ms) * 1000u) return MsgError::BadField;
    return MsgError::Ok;
}

uint8_t encode_state(const StateMsg& m, uint8_t* out, uint8_t cap) {
    if (cap < kStateBodySize) return 0;
    le::put16(out, m.id);
    out[2] = m.group;
    out[3] = uint8_t(m.type);
    out[4] = uint8_t(m.x);
    le::put16(out + 5, m.t_e);
    out[7] = uint8_t(m.decision);
    le::put16(out + 8, m.slot);
    return kStateBodySize;
}

MsgError decode_state(const uint8_t* body, uint8_t len, StateMsg& m) {
    if (len != kStateBodySize) return MsgError::BadLength;
    m.id = le::get16(body);
    m.group = body[2];
    const uint8_t type = body[3];
    m.x = int8_t(body[4]);
    m.t_e = le::get16(body + 5);
    m.decision = int8_t(body[7]);
    m.slot = le::get16(body + 8);
    if (m.group > 1 || type > 1 || ((m.decision < -1 || m.decision > 1) && m.decision != kUndecided && m.decision != kMoveFailed)) return MsgError::BadField;
    m.type = VehicleType(type);
    return MsgError::Ok;
}

}  // namespace net
