// 802.15.4 framing: encode/decode round trips, the FCS, and strict rejection
// of every malformed length and of random bytes without reading past the end.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "net/fcs.hpp"
#include "net/frame.hpp"

namespace {

using net::DataFrame;
using net::FrameError;

std::vector<uint8_t> make(uint8_t payload_len, bool fcs) {
    std::vector<uint8_t> body(payload_len);
    for (uint8_t i = 0; i < payload_len; ++i) body[i] = uint8_t(i * 7 + 1);
    DataFrame f{0x42, 0xA11E, net::kBroadcast, 0x0007, body.data(), payload_len};
    std::vector<uint8_t> out(200);
    const uint8_t n = net::encode_frame(f, out.data(), uint8_t(out.size() > 255 ? 255 : out.size()), fcs);
    out.resize(n);
    return out;
}

TEST(Fcs, KermitCheckValue) {
    const char* s = "123456789";
    EXPECT_EQ(net::fcs16(reinterpret_cast<const uint8_t*>(s), 9), 0x2189);
}

TEST(Fcs, MatchesAKnownAckFrame) {
    // An ACK-sized frame: fcs_ok accepts the FCS fcs16 appends (LSB first) and rejects every single flipped bit.
    uint8_t f[5] = {0x02, 0x00, 0x56, 0, 0};
    const uint16_t c = net::fcs16(f, 3);
    f[3] = uint8_t(c);
    f[4] = uint8_t(c >> 8);
    EXPECT_TRUE(net::fcs_ok(f, 5));
    for (int bit = 0; bit < 40; ++bit) {
        uint8_t g[5];
        std::memcpy(g, f, 5);
        g[bit / 8] ^= uint8_t(1u << (bit % 8));
        EXPECT_FALSE(net::fcs_ok(g, 5)) << bit;
    }
}

TEST(Frame, EncodesTheAlleyHeader) {
    auto b = make(3, false);
    ASSERT_EQ(b.size(), 12u);
    EXPECT_EQ(b[0], 0x41);   // data, PAN ID compression
    EXPECT_EQ(b[1], 0x88);   // short dst, short src, version 0
    EXPECT_EQ(b[2], 0x42);
    EXPECT_EQ(b[3], 0x1E);
    EXPECT_EQ(b[4], 0xA1);
    EXPECT_EQ(b[5], 0xFF);
    EXPECT_EQ(b[6], 0xFF);
    EXPECT_EQ(b[7], 0x07);
    EXPECT_EQ(b[8], 0x00);
}

TEST(Frame, RoundTripsEveryPayloadLength) {
    for (int n = 0; n <= net::kMaxPayload; ++n) {
        for (bool fcs : {false, true}) {
            auto b = make(uint8_t(n), fcs);
            ASSERT_EQ(b.size(), size_t(net::kHeaderSize + n + (fcs ? 2 : 0)));
            DataFrame d{};
            ASSERT_EQ(net::decode_frame(b.data(), uint8_t(b.size()), fcs, d), FrameError::Ok) << n;
            EXPECT_EQ(d.seq, 0x42);
            EXPECT_EQ(d.pan_id, 0xA11E);
            EXPECT_EQ(d.dst, net::kBroadcast);
            EXPECT_EQ(d.src, 7);
            ASSERT_EQ(d.payload_len, n);
            for (int i = 0; i < n; ++i) EXPECT_EQ(d.payload[i], uint8_t(i * 7 + 1));
        }
    }
}

TEST(Frame, EncodeRefusesWhatDoesNotFit) {
    uint8_t body[net::kMaxPayload + 1] = {};
    uint8_t out[200];
    DataFrame f{1, 2, 3, 4, body, uint8_t(net::kMaxPayload + 1)};
    EXPECT_EQ(net::encode_frame(f, out, sizeof out, true), 0);
    f.payload_len = 10;
    EXPECT_EQ(net::encode_frame(f, out, 20, true), 0);   // needs 21
    EXPECT_EQ(net::encode_frame(f, out, 21, true), 21);
}

// The payload bound is kMaxPayload (116) with and without the FCS in `len`: a frame whose
// FCS the caller has already taken off (the CC2420's RX FIFO) may not be two bytes longer.
TEST(Frame, PayloadBoundIs116WithOrWithoutFcs) {
    ASSERT_EQ(net::kMaxPayload, 116);
    for (bool fcs : {false, true}) {
        for (int payload : {116, 117, 118}) {
            std::vector<uint8_t> b = make(net::kMaxPayload, false);   // header and 116 payload bytes
            b.resize(size_t(net::kHeaderSize + payload), 0x5A);
            if (fcs) {
                const uint16_t c = net::fcs16(b.data(), uint8_t(b.size()));
                b.push_back(uint8_t(c));
                b.push_back(uint8_t(c >> 8));
            }
            if (b.size() > 255) continue;
            DataFrame d{};
            const FrameError e = net::decode_frame(b.data(), uint8_t(b.size()), fcs, d);
            if (payload <= net::kMaxPayload) {
                ASSERT_EQ(e, FrameError::Ok) << payload << (fcs ? " with FCS" : " without FCS");
                EXPECT_EQ(d.payload_len, payload);
            } else {
                EXPECT_EQ(e, FrameError::TooLong) << payload << (fcs ? " with FCS" : " without FCS");
            }
        }
    }
}

// Every length 0..127 (and beyond), taken from a frame exactly that long whose
// bytes lie in a guarded buffer: truncations of a valid frame either decode to
// exactly what fits or are rejected as too short; nothing is read past `len`
// (the bytes after it are poison that would change the result if read).
TEST(Frame, EveryLengthIsHandledWithinBounds) {
    auto full = make(net::kMaxPayload, false);   // 125 bytes
    for (int len = 0; len <= 255; ++len) {
        std::vector<uint8_t> buf(300, 0xEE);
        std::memcpy(buf.data(), full.data(), std::min<size_t>(full.size(), size_t(len)));
        DataFrame d{};
        const FrameError e = net::decode_frame(buf.data(), uint8_t(len), false, d);
        if (len > net::kMaxPhyPacket - net::kFcsSize) {   // the FCS not counted: 125 bytes at most
            EXPECT_EQ(e, FrameError::TooLong) << len;
        } else if (len < net::kHeaderSize) {
            EXPECT_EQ(e, FrameError::TooShort) << len;
        } else if (size_t(len) <= full.size()) {
            ASSERT_EQ(e, FrameError::Ok) << len;
            EXPECT_EQ(d.payload_len, len - net::kHeaderSize);
            EXPECT_LE(d.payload + d.payload_len, buf.data() + len);
        }
        // With the FCS counted, no truncation of a frame has a valid FCS but the full one.
        const FrameError ef = net::decode_frame(buf.data(), uint8_t(len), true, d);
        EXPECT_NE(ef, FrameError::Ok) << len;
    }
}

TEST(Frame, RejectsEachUnsupportedField) {
    auto good = make(4, false);
    auto with_fcf = [&](uint16_t fc) {
        auto b = good;
        b[0] = uint8_t(fc);
        b[1] = uint8_t(fc >> 8);
        DataFrame d{};
        return net::decode_frame(b.data(), uint8_t(b.size()), false, d);
    };
    const uint16_t base = net::fcf::kAlleyData;
    EXPECT_EQ(with_fcf(base), FrameError::Ok);
    EXPECT_EQ(with_fcf(base | (1u << 12)), FrameError::Ok);                    // 2006 version
    EXPECT_EQ(with_fcf((base & ~7u) | 0), FrameError::NotData);                // beacon
    EXPECT_EQ(with_fcf((base & ~7u) | 2), FrameError::NotData);                // ACK
    EXPECT_EQ(with_fcf((base & ~7u) | 3), FrameError::NotData);                // MAC command
    EXPECT_EQ(with_fcf((base & ~7u) | 5), FrameError::NotData);                // reserved type
    EXPECT_EQ(with_fcf(base | net::fcf::kSecurity), FrameError::Security);
    EXPECT_EQ(with_fcf(base | (1u << 8)), FrameError::Reserved);
    EXPECT_EQ(with_fcf(base | (2u << 12)), FrameError::Reserved);
    EXPECT_EQ(with_fcf(base & ~net::fcf::kPanIdCompression), FrameError::AddressMode);
    EXPECT_EQ(with_fcf((base & ~(3u << 10)) | (3u << 10)), FrameError::AddressMode);  // long dst
    EXPECT_EQ(with_fcf(base & ~(3u << 10)), FrameError::AddressMode);                 // no dst
    EXPECT_EQ(with_fcf((base & ~(3u << 14)) | (1u << 14)), FrameError::AddressMode);  // reserved src mode

    auto b = good;
    b[7] = 0xFF;
    b[8] = 0xFF;
    DataFrame d{};
    EXPECT_EQ(net::decode_frame(b.data(), uint8_t(b.size()), false, d), FrameError::BadSource);

    auto f = make(4, true);
    f[10] ^= 1;
    EXPECT_EQ(net::decode_frame(f.data(), uint8_t(f.size()), true, d), FrameError::BadFcs);
}

// Random bytes of random lengths: the decoder must never accept a frame whose
// fields break the profile, and never point outside the buffer.
TEST(Frame, RandomBytesNeverBreakTheProfile) {
    std::mt19937 rng(12345);
    net::FrameStats stats;
    int ok = 0;
    for (int i = 0; i < 200000; ++i) {
        const uint8_t len = uint8_t(rng() % 140);
        std::vector<uint8_t> b(len);
        for (auto& x : b) x = uint8_t(rng());
        if (i % 4 == 0 && len >= 2) {   // steer a quarter towards plausible headers
            b[0] = 0x41;
            b[1] = 0x88;
        }
        DataFrame d{};
        const FrameError e = net::decode_frame(b.data(), len, (i & 1) != 0, d);
        stats.add(e);
        if (e == FrameError::Ok) {
            ++ok;
            EXPECT_EQ(b[0] & 7, 1);
            EXPECT_EQ(b[0] & 0x48, 0x40);
            EXPECT_LE(d.payload + d.payload_len, b.data() + len);
            EXPECT_GE(d.payload, b.data());
            EXPECT_LT(d.src, 0xFFFE);
        }
    }
    EXPECT_GT(ok, 1000);   // the steered quarter without FCS mostly decodes
    EXPECT_EQ(stats[FrameError::Ok], ok);
    EXPECT_GT(stats[FrameError::BadFcs], 0);
    EXPECT_GT(stats[FrameError::NotData], 0);
    EXPECT_GT(stats[FrameError::TooLong], 0);
}

TEST(FrameStats, Saturates) {
    net::FrameStats s;
    for (int i = 0; i < 70000; ++i) s.add(FrameError::TooShort);
    EXPECT_EQ(s[FrameError::TooShort], 0xFFFF);
}

}  // namespace
