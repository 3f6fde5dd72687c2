// Secured 802.15.4-2006 alley frames (net/frame.hpp, net/security.hpp): the auxiliary
// header and nonce bytes, encode/decode round trips at every level, and the rejects a
// secured node counts (unsecured, wrong level, wrong key index, malformed header).
#include <gtest/gtest.h>

#include <vector>

#include "net/frame.hpp"
#include "net/security.hpp"

namespace {

using net::AuxHeader;
using net::DataFrame;
using net::FrameError;

std::vector<uint8_t> secured(uint8_t level, uint8_t key_index, uint32_t counter, uint8_t payload_len) {
    std::vector<uint8_t> body(payload_len);
    for (uint8_t i = 0; i < payload_len; ++i) body[i] = uint8_t(0x30 + i);
    DataFrame f{0x11, 0xA11E, net::kBroadcast, 0x0203, body.data(), payload_len};
    std::vector<uint8_t> out(127);
    const uint8_t n = net::encode_secured_frame(f, AuxHeader{level, counter, key_index}, out.data(), 127);
    out.resize(n);
    // What the radio appends: the MIC (its value is the radio's business here).
    for (uint8_t i = 0; i < net::mic_size(level); ++i) out.push_back(uint8_t(0xE0 + i));
    return out;
}

TEST(NetSecurity, MicSizesPerLevel) {
    const uint8_t want[8] = {0, 4, 8, 16, 0, 4, 8, 16};
    for (uint8_t l = 0; l < 8; ++l) EXPECT_EQ(net::mic_size(l), want[l]) << int(l);
    EXPECT_FALSE(net::level_supported(0));
    EXPECT_FALSE(net::level_supported(4));   // ENC without a MIC: nothing authenticated
    EXPECT_TRUE(net::level_supported(1));
    EXPECT_TRUE(net::level_supported(5));
    EXPECT_TRUE(net::level_encrypts(5));
    EXPECT_FALSE(net::level_encrypts(1));
}

TEST(NetSecurity, NonceIsEuiCounterLevelMsbFirst) {
    uint8_t n[net::kNonceSize];
    net::make_nonce(0x0102, 0x05060708u, 5, n);
    const uint8_t want[net::kNonceSize] = {0xA1, 0, 0, 0, 0, 0, 0x01, 0x02, 0x05, 0x06, 0x07, 0x08, 0x05};
    for (uint8_t i = 0; i < net::kNonceSize; ++i) EXPECT_EQ(n[i], want[i]) << int(i);
}

TEST(NetSecurity, EncodesTheSecuredHeader) {
    const auto b = secured(5, 1, 0x01020304u, 3);
    ASSERT_EQ(b.size(), 9u + 6u + 3u + 4u);
    EXPECT_EQ(b[0], 0x49);   // data, security enabled, PAN ID compression
    EXPECT_EQ(b[1], 0x98);   // short dst, short src, version 1
    EXPECT_EQ(b[7], 0x03);
    EXPECT_EQ(b[8], 0x02);
    EXPECT_EQ(b[9], 0x0D);   // key id mode 1, level 5
    EXPECT_EQ(b[10], 0x04);  // counter LE
    EXPECT_EQ(b[13], 0x01);
    EXPECT_EQ(b[14], 0x01);  // key index
    EXPECT_EQ(b[15], 0x30);  // the message, in the clear until the radio encrypts it
}

TEST(NetSecurity, RoundTripsEveryLevel) {
    for (uint8_t level : {1, 2, 3, 5, 6, 7}) {
        const auto b = secured(level, 7, 42, 18);
        DataFrame d;
        AuxHeader a;
        ASSERT_EQ(net::decode_secured_frame(b.data(), uint8_t(b.size()), false, {level, 7}, d, a), FrameError::Ok)
            << int(level);
        EXPECT_EQ(a.counter, 42u);
        EXPECT_EQ(a.level, level);
        EXPECT_EQ(d.src, 0x0203);
        ASSERT_EQ(d.payload_len, 18);
        EXPECT_EQ(d.payload[0], 0x30);
        EXPECT_EQ(d.payload[17], 0x30 + 17);
    }
}

TEST(NetSecurity, SecuredNodeRejectsUnsecuredAndOthers) {
    uint8_t body[4] = {1, 2, 3, 4};
    DataFrame f{1, 0xA11E, net::kBroadcast, 5, body, 4};
    uint8_t plain[32];
    const uint8_t n = net::encode_frame(f, plain, sizeof plain, false);
    DataFrame d;
    AuxHeader a;
    EXPECT_EQ(net::decode_secured_frame(plain, n, false, {5, 1}, d, a), FrameError::Unsecured);
    auto b = secured(5, 1, 9, 4);
    EXPECT_EQ(net::decode_secured_frame(b.data(), uint8_t(b.size()), false, {1, 1}, d, a), FrameError::BadLevel);
    EXPECT_EQ(net::decode_secured_frame(b.data(), uint8_t(b.size()), false, {5, 2}, d, a), FrameError::BadKey);
    auto m = b;
    m[9] = 0x05;   // key id mode 0 (implicit key)
    EXPECT_EQ(net::decode_secured_frame(m.data(), uint8_t(m.size()), false, {5, 1}, d, a), FrameError::Security);
    m = b;
    m[9] = 0x2D;   // a reserved bit
    EXPECT_EQ(net::decode_secured_frame(m.data(), uint8_t(m.size()), false, {5, 1}, d, a), FrameError::Security);
    m = b;
    m[1] &= 0xCF;   // version 0 (2003 security)
    EXPECT_EQ(net::decode_secured_frame(m.data(), uint8_t(m.size()), false, {5, 1}, d, a), FrameError::Security);
    // Shorter than header + aux + MIC: never read past the end.
    for (uint8_t len = 0; len < 9 + 6 + 4; ++len)
        EXPECT_NE(net::decode_secured_frame(b.data(), len, false, {5, 1}, d, a), FrameError::Ok) << int(len);
    // An unsecured node still rejects a secured frame as before.
    EXPECT_EQ(net::decode_frame(b.data(), uint8_t(b.size()), false, d), FrameError::Security);
}

TEST(NetSecurity, EncodeRefusesWhatDoesNotFit) {
    std::vector<uint8_t> body(127 - 15 - 4 - 2 + 1);
    DataFrame f{1, 0xA11E, net::kBroadcast, 5, body.data(), uint8_t(body.size())};
    uint8_t out[127];
    EXPECT_EQ(net::encode_secured_frame(f, {5, 1, 1}, out, 127), 0);
    f.payload_len = uint8_t(body.size() - 1);   // 127 with MIC and FCS
    EXPECT_EQ(net::encode_secured_frame(f, {5, 1, 1}, out, 127), 15 + f.payload_len);
    EXPECT_EQ(net::encode_secured_frame(f, {5, 1, 1}, out, 20), 0);
}

}  // namespace
