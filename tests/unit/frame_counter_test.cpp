// The outgoing frame counter (firmware/core/frame_counter.hpp) on the host EEPROM: strictly
// increasing across reboots (a reboot = a new object over the same EEPROM), torn records,
// wear, exhaustion, and only its own region written.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "board.hpp"
#include "core/frame_counter.hpp"
#include "hal/host/device.hpp"

using hal::host::Device;
using Counter = core::FrameCounter<board::Host::Eeprom>;

namespace {

struct Fixture : ::testing::Test {
    Device dev;
    Device::Scope scope{dev};
    void SetUp() override { std::fill(dev.eeprom.begin(), dev.eeprom.end(), 0xFF); }
    uint16_t slot_addr(uint8_t i) const { return uint16_t(core::kFrameCounterAddress + i * core::kFrameCounterRecordSize); }
};

using FrameCounterTest = Fixture;

}  // namespace

TEST_F(FrameCounterTest, RingFillsItsRegion) {
    EXPECT_EQ(core::kFrameCounterSlots, 28);
    EXPECT_EQ(core::kFrameCounterAddress + core::kFrameCounterSlots * core::kFrameCounterRecordSize, core::kFrameCounterEnd);
}

TEST_F(FrameCounterTest, NotBootedGivesNothing) {
    Counter c;
    EXPECT_EQ(c.next(), core::kFrameCounterExhausted);
}

TEST_F(FrameCounterTest, StrictlyIncreasingAcrossManyReboots) {
    const auto before = dev.eeprom;
    uint32_t last = 0;
    bool first = true;
    uint32_t sent = 0;
    for (int boot = 0; boot < 200; ++boot) {
        Counter c;   // a reboot: a new object over the same EEPROM
        const uint32_t start = c.boot();
        if (boot == 0) {
            EXPECT_EQ(start, 0u);
        }
        const int frames = (boot * 37) % 700;   // some boots send more than a block, some none
        for (int f = 0; f < frames; ++f) {
            const uint32_t v = c.next();
            ASSERT_NE(v, core::kFrameCounterExhausted);
            if (!first) {
                ASSERT_GT(v, last) << "boot " << boot;
            }
            last = v;
            first = false;
            ++sent;
        }
    }
    EXPECT_GT(sent, 50000u);
    for (size_t a = 0; a < dev.eeprom.size(); ++a) {
        if (a < core::kFrameCounterAddress || a >= core::kFrameCounterEnd) {
            ASSERT_EQ(dev.eeprom[a], before[a]) << a;
        }
    }
}

TEST_F(FrameCounterTest, ReservesAheadAndResumesAtTheReservedEnd) {
    Counter c;
    EXPECT_EQ(c.boot(), 0u);
    EXPECT_EQ(c.limit(), core::kFrameCounterBlock);
    EXPECT_EQ(c.reservations(), 1u);
    for (uint32_t i = 0; i < 300; ++i) ASSERT_EQ(c.next(), i);
    EXPECT_EQ(c.reservations(), 2u);   // the second block at counter 256
    EXPECT_EQ(c.limit(), 2 * core::kFrameCounterBlock);
    Counter d;   // reboot
    EXPECT_EQ(d.boot(), 2 * core::kFrameCounterBlock);
    EXPECT_EQ(d.next(), 2 * core::kFrameCounterBlock);
}

TEST_F(FrameCounterTest, TopUpReservesAtAQuietMoment) {
    Counter c;
    c.boot();
    c.top_up();
    EXPECT_EQ(c.reservations(), 1u);   // more than half a block left: nothing written
    for (int i = 0; i < 200; ++i) c.next();
    c.top_up();
    EXPECT_EQ(c.reservations(), 2u);
    EXPECT_EQ(c.limit(), 200u + core::kFrameCounterBlock);
    for (int i = 0; i < 255; ++i) c.next();
    EXPECT_EQ(c.reservations(), 2u);   // the block reserved by top_up covers them
}

TEST_F(FrameCounterTest, ATornRecordFallsBackToTheOneBefore) {
    {
        Counter c;
        c.boot();
        for (int i = 0; i < 600; ++i) c.next();   // records at slots 0, 1, 2 (limits 256, 512, 768)
    }
    // A reset while the next reservation (slot 3) was being written: half its bytes there.
    uint8_t rec[core::kFrameCounterRecordSize];
    core::encode_counter_record(1024, rec);
    std::copy(rec, rec + 4, dev.eeprom.begin() + slot_addr(3));
    Counter d;
    EXPECT_EQ(d.boot(), 768u);   // counters from 768 up were never used
    EXPECT_EQ(d.limit(), 1024u);   // its own reservation went into the torn slot, whole
    for (int i = 0; i < 10; ++i) d.next();
    Counter e;
    EXPECT_EQ(e.boot(), 1024u);
}

TEST_F(FrameCounterTest, WearSpreadsOverTheRing) {
    Counter c;
    c.boot();
    const uint32_t frames = 100 * core::kFrameCounterSlots * core::kFrameCounterBlock;   // 100 laps
    for (uint32_t i = 0; i < frames; ++i) ASSERT_NE(c.next(), core::kFrameCounterExhausted);
    uint32_t most = 0, total = 0;
    for (uint16_t a = core::kFrameCounterAddress; a < core::kFrameCounterEnd; ++a) {
        most = std::max(most, dev.eeprom_writes[a]);
        total += dev.eeprom_writes[a];
    }
    // One write per cell per lap of the ring (7168 frames), at most.
    EXPECT_LE(most, 101u);
    EXPECT_GE(most, 100u);
    const double bytes_per_reservation = double(total) / c.reservations();
    EXPECT_LT(bytes_per_reservation, 5.0);   // by update: the limit's changed bytes and the CRC
    std::printf("frame counter: %u frames, %u reservations, %.2f bytes each, most-written cell %u\n", frames,
                c.reservations(), bytes_per_reservation, most);
}

TEST_F(FrameCounterTest, ExhaustionStopsTheCounter) {
    uint8_t rec[core::kFrameCounterRecordSize];
    core::encode_counter_record(0xFFFFFF00u, rec);
    std::copy(rec, rec + sizeof rec, dev.eeprom.begin() + slot_addr(5));
    Counter c;
    EXPECT_EQ(c.boot(), 0xFFFFFF00u);
    EXPECT_EQ(c.limit(), core::kFrameCounterExhausted);
    std::set<uint32_t> seen;
    for (int i = 0; i < 255; ++i) seen.insert(c.next());
    EXPECT_EQ(seen.size(), 255u);
    EXPECT_EQ(*seen.rbegin(), 0xFFFFFFFEu);
    EXPECT_EQ(c.next(), core::kFrameCounterExhausted);
    EXPECT_EQ(c.next(), core::kFrameCounterExhausted);
    const uint32_t reservations = c.reservations();
    c.top_up();   // nothing left to reserve: no write
    EXPECT_EQ(c.reservations(), reservations);
    Counter d;   // and stays so after a reboot
    EXPECT_EQ(d.boot(), core::kFrameCounterExhausted);
    EXPECT_EQ(d.next(), core::kFrameCounterExhausted);
}

// What alley flash writes with a key (host-sim/provision: the ring's first record, at a start
// taken from the time): the node's first frame counter is there, not 0, so a node flashed again
// (its EEPROM erased) is above every counter it sent before and its peers take its frames.
TEST_F(FrameCounterTest, AFlashedStartRecordIsWhereTheCounterBegins) {
    const uint32_t start = 16u * 30000000u;
    uint8_t rec[core::kFrameCounterRecordSize];
    core::encode_counter_record(start, rec);
    std::copy(rec, rec + sizeof rec, dev.eeprom.begin() + core::kFrameCounterAddress);
    Counter c;
    EXPECT_GE(c.boot(), start);
    const uint32_t first = c.next();
    EXPECT_GE(first, start);
    EXPECT_LT(first, start + 2 * core::kFrameCounterBlock);
    Counter again;   // a reboot keeps going above it
    again.boot();
    EXPECT_GT(again.next(), first);
}
