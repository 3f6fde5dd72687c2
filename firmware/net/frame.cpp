#include "net/frame.hpp"

#include "net/byte_order.hpp"
#include "net/fcs.hpp"

namespace net {

uint16_t FrameStats::rejected() const {
    uint32_t n = 0;
    for (uint8_t i = 1; i < uint8_t(FrameError::kCount); ++i) n += count[i];
    return n > 0xFFFF ? 0xFFFF : uint16_t(n);
}

FrameError decode_frame(const uint8_t* mpdu, uint8_t len, bool has_fcs, DataFrame& out) {
    const uint8_t trailer = has_fcs ? kFcsSize : 0;
    // Without the FCS in `len` the frame was two bytes longer on air: at most kMaxPayload either way.
    if (len > kMaxPhyPacket - kFcsSize + trailer) return FrameError::TooLong;
    if (len < 2 + trailer) return FrameError::TooShort;   // not even a frame control field
    const uint16_t fc = le::get16(mpdu);
    // Frame-type checks first: they need only the FCF and say the most.
    if ((fc & fcf::kTypeMask) != fcf::kTypeData) return FrameError::NotData;
    if (fc & fcf::kSecurity) return FrameError::Security;
    const uint8_t version = uint8_t((fc >> fcf::kVersionShift) & 3);
    if ((fc & fcf::kReservedMask) || version > 1) return FrameError::Reserved;
    const uint16_t dst_mode = (fc >> fcf::kDstModeShift) & 3, src_mode = (fc >> fcf::kSrcModeShift) & 3;
    if (dst_mode != fcf::kModeShort || src_mode != fcf::kModeShort || !(fc & fcf::kPanIdCompression))
        return FrameError::AddressMode;
    if (len < kHeaderSize + trailer) return FrameError::TooShort;
    if (has_fcs && !fcs_ok(mpdu, len)) return FrameError::BadFcs;
    out.seq = mpdu[2];
    out.pan_id = le::get16(mpdu + 3);
    out.dst = le::get16(mpdu + 5);
    out.src = le::get16(mpdu + 7);
    if (out.src >= 0xFFFE) return FrameError::BadSource;
    out.payload = mpdu + kHeaderSize;
    out.payload_len = uint8_t(len - kHeaderSize - trailer);
    return FrameError::Ok;
}

uint8_t encode_frame(const DataFrame& f, uint8_t* out, uint8_t cap, bool append_fcs) {
    if (f.payload_len > kMaxPayload || (f.payload_len && !f.payload)) return 0;
    const uint16_t total = uint16_t(kHeaderSize + f.payload_len + (append_fcs ? kFcsSize : 0));
    if (total > cap) return 0;
    le::put16(out, fcf::kAlleyData);
    out[2] = f.seq;
    le::put16(out + 3, f.pan_id);
    le::put16(out + 5, f.dst);
    le::put16(out + 7, f.src);
    for (uint8_t i = 0; i < f.payload_len; ++i) out[kHeaderSize + i] = f.payload[i];
    if (append_fcs) {
        const uint16_t c = fcs16(out, uint8_t(kHeaderSize + f.payload_len));
        le::put16(out + kHeaderSize + f.payload_len, c);
    }
    return uint8_t(total);
}

}  // namespace net
