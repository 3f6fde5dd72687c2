#include "attack/forge.hpp"

#include <cmath>

#include "net/fcs.hpp"
#include "net/frame.hpp"

namespace sim::attack {

namespace {

void set_fcs(std::vector<uint8_t>& m) {
    const uint16_t c = net::fcs16(m.data(), m.size() - 2);
    m[m.size() - 2] = uint8_t(c);
    m[m.size() - 1] = uint8_t(c >> 8);
}

// A body field given in the table, else `dflt`.
template <class T>
T field(const ScenarioAttacker& a, const char* key, T dflt) {
    auto it = a.body.find(key);
    return it == a.body.end() ? dflt : T(std::llround(it->second));
}

uint8_t slot_body(const ScenarioAttacker& a, const HeardOrigin* o, uint8_t* out) {
    net::SlotMsg m{};
    if (o && o->has_slot) m = o->slot;
    else m = net::SlotMsg{1, 0, 1000, 3000, 0};
    m.slot = field<uint16_t>(a, "slot", m.slot);
    m.elapsed_us = field<uint32_t>(a, "elapsed_us", m.elapsed_us);
    m.comm_ms = field<uint16_t>(a, "comm_ms", m.comm_ms);
    m.move_ms = field<uint16_t>(a, "move_ms", m.move_ms);
    m.flags = field<uint8_t>(a, "flags", m.flags);
    return net::encode_slot(m, out, net::kSlotBodySize);
}

uint8_t state_body(const ScenarioAttacker& a, uint16_t origin, const HeardOrigin* o, uint8_t* out) {
    net::StateMsg m{};
    if (o && o->has_state) m = o->state;
    else m = net::StateMsg{origin, 0, net::VehicleType::UR, 0, 0, net::kUndecided, 1};
    m.id = field<uint16_t>(a, "id", m.id);
    m.group = field<uint8_t>(a, "group", m.group);
    m.type = net::VehicleType(field<uint8_t>(a, "vehicle", uint8_t(m.type)));
    m.x = field<int8_t>(a, "x", m.x);
    m.t_e = field<uint16_t>(a, "t_e", m.t_e);
    m.decision = field<int8_t>(a, "decision", m.decision);
    m.slot = field<uint16_t>(a, "slot", m.slot);
    return net::encode_state(m, out, net::kStateBodySize);
}

}  // namespace

bool parse_heard(const std::vector<uint8_t>& m, net::NetHeader& h, const uint8_t*& body, uint8_t& body_len) {
    if (m.size() < net::kHeaderSize + net::kFcsSize || m.size() > net::kMaxPhyPacket) return false;
    net::DataFrame f{};
    if (net::decode_frame(m.data(), uint8_t(m.size()), true, f) != net::FrameError::Ok) return false;
    return net::decode_message(f.payload, f.payload_len, h, body, body_len) == net::MsgError::Ok;
}

const char* heard_type(const std::vector<uint8_t>& m) {
    net::NetHeader h{};
    const uint8_t* body = nullptr;
    uint8_t len = 0;
    if (!parse_heard(m, h, body, len)) return "";
    switch (h.type) {
        case net::kMsgSlot: return "slot";
        case net::kMsgState: return "state";
        case net::kMsgProbe: return "probe";
        default: return "";
    }
}

int mac_source(const std::vector<uint8_t>& m) {
    if (m.size() < net::kHeaderSize) return -1;
    const uint16_t fc = uint16_t(m[0] | (m[1] << 8));
    if ((fc & net::fcf::kTypeMask) != net::fcf::kTypeData || ((fc >> net::fcf::kSrcModeShift) & 3) != 2 ||
        ((fc >> net::fcf::kDstModeShift) & 3) != 2 || !(fc & net::fcf::kPanIdCompression))
        return -1;
    return m[7] | (m[8] << 8);
}

void remember(std::map<uint16_t, HeardOrigin>& heard, const std::vector<uint8_t>& mpdu) {
    net::NetHeader h{};
    const uint8_t* body = nullptr;
    uint8_t len = 0;
    if (!parse_heard(mpdu, h, body, len)) return;
    HeardOrigin& o = heard[h.origin];
    o.header = h;
    if (h.type == net::kMsgSlot) o.has_slot = net::decode_slot(body, len, o.slot) == net::MsgError::Ok;
    if (h.type == net::kMsgState) o.has_state = net::decode_state(body, len, o.state) == net::MsgError::Ok;
}

std::vector<uint8_t> forge_frame(const ScenarioAttacker& a, uint16_t origin, uint16_t pan_id, uint8_t dsn,
                                 const std::map<uint16_t, HeardOrigin>& heard) {
    auto it = heard.find(origin);
    const HeardOrigin* o = it == heard.end() ? nullptr : &it->second;
    net::NetHeader h{};
    h.type = a.message == "state" ? net::kMsgState : net::kMsgSlot;
    h.origin = origin;
    h.seq = uint8_t(a.seq >= 0 ? a.seq : (o ? o->header.seq + a.seq_ahead : a.seq_ahead));
    h.epoch = uint8_t(a.epoch >= 0 ? a.epoch : (o ? o->header.epoch : 0));
    h.hops_left = uint8_t(a.hops >= 0 ? a.hops : (o ? o->header.hops_left : 2));
    h.leaving = false;
    uint8_t payload[net::kMaxPayload];
    uint8_t n = net::encode_header(h, payload, sizeof payload);
    n += h.type == net::kMsgSlot ? slot_body(a, o, payload + n) : state_body(a, origin, o, payload + n);
    net::DataFrame f{dsn, pan_id, net::kBroadcast, uint16_t(a.src >= 0 ? a.src : origin), payload, n};
    std::vector<uint8_t> out(net::kMaxPhyPacket);
    out.resize(net::encode_frame(f, out.data(), uint8_t(out.size()), true));
    return out;
}

std::vector<uint8_t> modified_copy(const ScenarioAttacker& a, const std::vector<uint8_t>& mpdu) {
    if (a.offset < 0 || size_t(a.offset) + 2 >= mpdu.size() || mpdu.size() < 3) return {};
    std::vector<uint8_t> m = mpdu;
    uint8_t& b = m[size_t(a.offset)];
    b = a.value >= 0 ? uint8_t(a.value) : uint8_t(b ^ uint8_t(a.xor_mask));
    set_fcs(m);
    return m;
}

}  // namespace sim::attack
