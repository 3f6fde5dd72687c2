#pragma once
// IEEE 802.15.4 data frames as the alley uses them (std 802.15.4-2006, 7.2):
// intra-PAN (PAN ID compression), short destination and source addresses,
// no ACK request; broadcast is destination 0xFFFF. Header 9 bytes:
//   FCF (2, LE) | seq (1) | dest PAN (2) | dest addr (2) | src addr (2)
// then the payload, then the 2-byte FCS (the radio's AUTOCRC, or fcs16()).
// Secured (a node with a key): frame version 1, the security bit, the 6-byte
// auxiliary security header after the MAC header (net/security.hpp), the
// payload (encrypted for levels 4-7), the MIC, the FCS. A node without a key
// sends and accepts only unsecured frames; a node with one, only secured ones.
// Decoding is strict: any length, frame type, flag or addressing mode outside
// that profile is rejected with a reason, and nothing past `len` is read.
// Plain logic, no HAL.
#include <stdint.h>

#include "net/security.hpp"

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
// What encode_secured_frame() writes: the same, security enabled, version 1 (2006).
constexpr uint16_t kAlleySecured = kAlleyData | kSecurity | (1u << kVersionShift);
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
    Security,        // security enabled where none is expected, or a malformed auxiliary header
    Reserved,        // reserved FCF bits set or frame version 2/3
    AddressMode,     // addressing other than short/short with PAN ID compression
    BadSource,       // source is broadcast (0xFFFF) or "no short address" (0xFFFE)
    BadFcs,          // the FCS does not match (only when the caller asks to check it)
    Unsecured,       // a node with a key: the frame has no security
    BadLevel,        // secured at another level than this node's
    BadKey,          // another key index than this node's
    MicFail,         // the radio's MIC check failed (RadioLink counts it here)
    Replay,          // a frame counter not newer than the last accepted from its sender (RadioLink)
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

// What a secured node expects: its level and key index.
struct SecurityPolicy {
    uint8_t level;
    uint8_t key_index;
};

// Writes header, auxiliary header and the payload in the clear to `out`; the radio encrypts
// it and appends the MIC (mic_size(a.level)) and FCS. Returns the bytes written, 0 if the
// frame with MIC and FCS would exceed aMaxPHYPacketSize or `cap`.
uint8_t encode_secured_frame(const DataFrame& f, const AuxHeader& a, uint8_t* out, uint8_t cap);

// Decodes a secured frame of `len` bytes (header, auxiliary header, payload, MIC and, with
// `has_fcs`, the FCS). The payload excludes the MIC. An unsecured data frame is Unsecured; a
// level or key index other than the policy's is BadLevel / BadKey. The MIC is not checked
// here: the radio did that.
FrameError decode_secured_frame(const uint8_t* mpdu, uint8_t len, bool has_fcs, const SecurityPolicy& p,
                                DataFrame& out, AuxHeader& aux);

}  // namespace net
