#pragma once
// One frame of an IEEE 802.15.4 TAP capture (LINKTYPE_IEEE802_15_4_TAP, 283; the
// format: https://github.com/jkcko/ieee802.15.4-tap): a header (version 0,
// reserved, its length, u16 LE) and TLVs (type u16, length u16, the value padded
// to 4 bytes), then the MPDU with its FCS. Written: FCS type (1: 16-bit), RSS
// (float, dBm), channel assignment (channel u16, page u8: 0, the 2.4 GHz O-QPSK
// PHY), LQI (u8). Wireshark shows them as wpan-tap.
#include <cstdint>
#include <vector>

namespace sim {

constexpr int kLinktypeIeee802154Tap = 283;

struct TapInfo {
    uint8_t channel;
    float rss_dbm;
    uint8_t lqi;
};

std::vector<uint8_t> tap_record(const std::vector<uint8_t>& mpdu_with_fcs, const TapInfo& info);

}  // namespace sim
