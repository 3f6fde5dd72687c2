// The IEEE 802.15.4 TAP record (host-sim/radio/capture_tap.hpp): header, TLVs padded to 32 bits,
// then the MPDU as sent. tshark reading a whole capture: tests/integration/wireshark_test.py.
#include "radio/capture_tap.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace {

uint16_t le16(const std::vector<uint8_t>& b, size_t at) { return uint16_t(b[at] | b[at + 1] << 8); }

TEST(CaptureTap, HeaderTlvsThenTheFrame) {
    const std::vector<uint8_t> mpdu = {0x41, 0x88, 0x07, 0x1E, 0xA1, 0xFF, 0xFF, 0x01, 0x00, 0x12, 0x34};
    const std::vector<uint8_t> r = sim::tap_record(mpdu, sim::TapInfo{26, -61.5f, 108});
    ASSERT_EQ(r.size(), 36 + mpdu.size());
    EXPECT_EQ(r[0], 0);              // version
    EXPECT_EQ(r[1], 0);              // reserved
    EXPECT_EQ(le16(r, 2), 36);       // the header's length, TLVs included
    // FCS type 1 (16-bit), value padded to 4 bytes.
    EXPECT_EQ(le16(r, 4), 0);
    EXPECT_EQ(le16(r, 6), 1);
    EXPECT_EQ(r[8], 1);
    EXPECT_EQ(r[9] | r[10] | r[11], 0);
    // RSS: a little-endian IEEE 754 single.
    EXPECT_EQ(le16(r, 12), 1);
    EXPECT_EQ(le16(r, 14), 4);
    float rss;
    std::memcpy(&rss, &r[16], sizeof rss);
    EXPECT_EQ(rss, -61.5f);
    // Channel assignment: channel u16, page 0, one byte of padding.
    EXPECT_EQ(le16(r, 20), 3);
    EXPECT_EQ(le16(r, 22), 3);
    EXPECT_EQ(le16(r, 24), 26);
    EXPECT_EQ(r[26], 0);
    EXPECT_EQ(r[27], 0);
    // LQI.
    EXPECT_EQ(le16(r, 28), 10);
    EXPECT_EQ(le16(r, 30), 1);
    EXPECT_EQ(r[32], 108);
    EXPECT_EQ(r[33] | r[34] | r[35], 0);
    EXPECT_TRUE(std::equal(mpdu.begin(), mpdu.end(), r.begin() + 36));
}

}  // namespace
