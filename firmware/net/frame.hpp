#pragma once
// IEEE 802.15.4 data frames as the alley uses them (std 802.15.4-2006, 7.2):
// intra-PAN (PAN ID compression), short destination and source addresses,
// no security, no ACK request; broadcast is destination 0xFFFF. Header 9 bytes:
//   FCF (2, LE) | seq (1) | dest PAN (2) | dest addr (2) | src addr (2)
// then the payload, then the 2-byte FCS (the radio's AUTOCRC, or fcs16()).
// Decoding is strict: any length, frame type, flag or addressing mode outside
// that profile is rejected with a reason, and nothing past `len` is read.
// Plain logic, no HAL.
#include <stdint.h>

namespace net {

constexpr uint8_t kMaxPhyPacket = 127;   // aMaxPHYPacketSize: the MPDU, FCS included
constexpr uint8_t kFcsSize = 2;
constexpr uint8_t kHeaderSize = 9;
constexpr uint8_t kMaxPayload = kMaxPhyPacket - kHeaderSize - kFcsSize;  // 116
constexpr uint16_t kBroadcast = 0xFFFF;

// Frame control field (7.2.1.1), bit positions.
namespace fcf {
constexpr uint16_t kTypeMask = 0x0007;
constexpr uint16_t kTypeData = 0x0001;
constexpr uint16_t kSecurity = 1u << 3;
constexpr uint16_t kFramePending = 1u << 4;
constexpr uint16_t kAckRequest = 1u << 5;
constexpr uint16_t kPanIdCompression = 1u << 6;
constexpr uint16_t kReservedMask = 0x0380;   // bits 7-9
constexpr uint8_t kDstModeShift = 10;
constexpr uint8_t kVersionShift = 12;
constexpr uint8_t kSrcModeShift = 14;
constexpr uint16_t kModeShort = 2;
// What encode() writes: data, PAN ID compression, short/short, version 0 (2003).
constexpr uint16_t kAlleyData = kTypeData | kPanIdCompression | (kModeShort << kDstModeShift) | (kModeShort << kSrcModeShift);
}  // namespace fcf

struct DataFrame {
    uint8_t seq;
    uint16_t pan_id;
    uint16_t dst;
    uint16_t src;
    const uint8_t* payload;   // points into the buffer given to decode()/encode()
    uint8_t payload_len;
};

enum class FrameError : uint8_t {
    Ok = 0,
    TooShort,        // fewer bytes than the header (and FCS, when counted)
    TooLong,         // more than aMaxPHYPacketSize with the FCS: a payload over kMaxPayload
    NotData,         // beacon, ACK, MAC command or a reserved frame type
    Security,        // security enabled: not supported
    Reserved,        // reserved FCF bits set or frame version 2/3
    AddressMode,     // addressing other than short/short with PAN ID compression
    BadSource,       // source is broadcast (0xFFFF) or "no short address" (0xFFFE)
    BadFcs,          // the FCS does not match (only when the caller asks to check it)
    kCount
};

// Counts rejects by reason (and accepted frames in slot Ok).
struct FrameStats {
    uint16_t count[uint8_t(FrameError::kCount)] = {};
    void add(FrameError e) {
        uint16_t& c = count[uint8_t(e)];
        if (c != 0xFFFF) ++c;   // saturates: a counter that wraps would lie
    }
    uint16_t operator[](FrameError e) const { return count[uint8_t(e)]; }
    uint16_t rejected() const;
};

// Decodes the MAC header and payload of `len` bytes at `mpdu`. With
// `has_fcs`, the last two bytes are the FCS: they are checked and excluded
// from the payload. Without it (frames from the CC2420, whose RX FIFO holds
// RSSI/CRC_OK in place of the FCS), `len` covers header and payload only.
FrameError decode_frame(const uint8_t* mpdu, uint8_t len, bool has_fcs, DataFrame& out);

// Writes header and payload (and the FCS with `append_fcs`) to `out` of
// capacity `cap`. Returns the bytes written, 0 if it does not fit or the
// payload is longer than kMaxPayload.
uint8_t encode_frame(const DataFrame& f, uint8_t* out, uint8_t cap, bool append_fcs);

}  // namespace net
