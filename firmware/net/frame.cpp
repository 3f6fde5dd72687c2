#include "net/frame.hpp"

#include "net/byte_order.hpp"
#include "net/fcs.hpp"

namespace net {

uint16_t FrameStats::rejected() const {
    uint32_t n = 0;
    for (uint8_t i = 1; i < uint8_t(FrameError::kCount); ++i) n += count[i];
    return n > 0xFFFF ? 0xFFFF : uint16_t(n);
}

namespace {

// The checks both decoders share, in the order that says the most first. `secured`: the
// security bit is expected (and version 1), else it is rejected. Fills seq/addresses.
FrameError decode_header(const uint8_t* mpdu, uint8_t len, uint8_t trailer, bool secured, DataFrame& out) {
    // Without the FCS in `len` the frame was two bytes longer on air: at most kMaxPayload either way.
    if (len > kMaxPhyPacket - kFcsSize + trailer) return FrameError::TooLong;
    if (len < 2 + trailer) return FrameError::TooShort;   // not even a frame control field
    const uint16_t fc = le::get16(mpdu);
    // Frame-type checks first: they need only the FCF and say the most.
    if ((fc & fcf::kTypeMask) != fcf::kTypeData) return FrameError::NotData;
    if (!secured && (fc & fcf::kSecurity)) return FrameError::Security;
    if (secured && !(fc & fcf::kSecurity)) return FrameError::Unsecured;
    const uint8_t version = uint8_t((fc >> fcf::kVersionShift) & 3);
    if ((fc & fcf::kReservedMask) || version > 1) return FrameError::Reserved;
    if (secured && version != 1) return FrameError::Security;   // 2003 security: another format
    const uint16_t dst_mode = (fc >> fcf::kDstModeShift) & 3, src_mode = (fc >> fcf::kSrcModeShift) & 3;
    if (dst_mode != fcf::kModeShort || src_mode != fcf::kModeShort || !(fc & fcf::kPanIdCompression))
        return FrameError::AddressMode;
    if (len < kHeaderSize + trailer) return FrameError::TooShort;
    if (trailer && !fcs_ok(mpdu, len)) return FrameError::BadFcs;
    out.seq = mpdu[2];
    out.pan_id = le::get16(mpdu + 3);
    out.dst = le::get16(mpdu + 5);
    out.src = le::get16(mpdu + 7);
    if (out.src >= 0xFFFE) return FrameError::BadSource;
    return FrameError::Ok;
}

void put_header(const DataFrame& f, uint16_t fc, uint8_t* out) {
    le::put16(out, fc);
    out[2] = f.seq;
    le::put16(out + 3, f.pan_id);
    le::put16(out + 5, f.dst);
    le::put16(out + 7, f.src);
}

}  // namespace

FrameError decode_frame(const uint8_t* mpdu, uint8_t len, bool has_fcs, DataFrame& out) {
    const uint8_t trailer = has_fcs ? kFcsSize : 0;
    const FrameError e = decode_header(mpdu, len, trailer, false, out);
    if (e != FrameError::Ok) return e;
    out.payload = mpdu + kHeaderSize;
    out.payload_len = uint8_t(len - kHeaderSize - trailer);
    return FrameError::Ok;
}

FrameError decode_secured_frame(const uint8_t* mpdu, uint8_t len, bool has_fcs, const SecurityPolicy& p,
                                DataFrame& out, AuxHeader& aux) {
    const uint8_t trailer = has_fcs ? kFcsSize : 0;
    const FrameError e = decode_header(mpdu, len, trailer, true, out);
    if (e != FrameError::Ok) return e;
    if (len < kHeaderSize + kAuxHeaderSize + trailer) return FrameError::TooShort;
    if (read_aux(mpdu + kHeaderSize, aux) != AuxError::Ok) return FrameError::Security;
    if (aux.level != p.level) return FrameError::BadLevel;
    if (aux.key_index != p.key_index) return FrameError::BadKey;
    const uint8_t mic = mic_size(aux.level);
    if (len < kHeaderSize + kAuxHeaderSize + mic + trailer) return FrameError::TooShort;
    out.payload = mpdu + kHeaderSize + kAuxHeaderSize;
    out.payload_len = uint8_t(len - kHeaderSize - kAuxHeaderSize - mic - trailer);
    return FrameError::Ok;
}

uint8_t encode_secured_frame(const DataFrame& f, const AuxHeader& a, uint8_t* out, uint8_t cap) {
    const uint8_t head = kHeaderSize + kAuxHeaderSize;
    if (f.payload_len && !f.payload) return 0;
    if (uint16_t(head) + f.payload_len + mic_size(a.level) + kFcsSize > kMaxPhyPacket) return 0;
    if (uint16_t(head) + f.payload_len > cap) return 0;
    put_header(f, fcf::kAlleySecured, out);
    write_aux(a, out + kHeaderSize);
    for (uint8_t i = 0; i < f.payload_len; ++i) out[head + i] = f.payload[i];
    return uint8_t(head + f.payload_len);
}

uint8_t encode_frame(const DataFrame& f, uint8_t* out, uint8_t cap, bool append_fcs) {
    if (f.payload_len > kMaxPayload || (f.payload_len && !f.payload)) return 0;
    const uint16_t total = uint16_t(kHeaderSize + f.payload_len + (append_fcs ? kFcsSize : 0));
    if (total > cap) return 0;
    put_header(f, fcf::kAlleyData, out);
    for (uint8_t i = 0; i < f.payload_len; ++i) out[kHeaderSize + i] = f.payload[i];
    if (append_fcs) {
        const uint16_t c = fcs16(out, uint8_t(kHeaderSize + f.payload_len));
        le::put16(out + kHeaderSize + f.payload_len, c);
    }
    return uint8_t(total);
}

}  // namespace net
