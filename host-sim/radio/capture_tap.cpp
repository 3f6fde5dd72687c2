#include "radio/capture_tap.hpp"

#include <cstring>

namespace sim {

namespace {
enum TlvType : uint16_t { kFcsType = 0, kRss = 1, kChannelAssignment = 3, kLqi = 10 };

void put16(std::vector<uint8_t>& out, uint16_t v) {
    out.push_back(uint8_t(v));
    out.push_back(uint8_t(v >> 8));
}

void tlv(std::vector<uint8_t>& out, uint16_t type, const std::vector<uint8_t>& value) {
    put16(out, type);
    put16(out, uint16_t(value.size()));
    out.insert(out.end(), value.begin(), value.end());
    while (out.size() % 4) out.push_back(0);   // values padded to 32 bits
}
}  // namespace

std::vector<uint8_t> tap_record(const std::vector<uint8_t>& mpdu, const TapInfo& info) {
    std::vector<uint8_t> out = {0, 0, 0, 0};   // version 0, reserved, length (below)
    tlv(out, kFcsType, {1});                   // a 16-bit FCS ends the MPDU
    uint32_t rss_bits;
    static_assert(sizeof rss_bits == sizeof info.rss_dbm, "IEEE 754 single");
    std::memcpy(&rss_bits, &info.rss_dbm, sizeof rss_bits);
    tlv(out, kRss, {uint8_t(rss_bits), uint8_t(rss_bits >> 8), uint8_t(rss_bits >> 16), uint8_t(rss_bits >> 24)});
    tlv(out, kChannelAssignment, {info.channel, 0, 0});   // channel (u16 LE), page 0
    tlv(out, kLqi, {info.lqi});
    const uint16_t header = uint16_t(out.size());
    out[2] = uint8_t(header);
    out[3] = uint8_t(header >> 8);
    out.insert(out.end(), mpdu.begin(), mpdu.end());
    return out;
}

}  // namespace sim
