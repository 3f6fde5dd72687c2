// The receiver's replay guard (firmware/core/replay_guard.hpp) on the host EEPROM: fresh
// counters only, the floors across reboots (a reboot = a new object over the same EEPROM)
// with the margin, only changed entries written, live records kept as the ring goes round,
// torn records, eviction, wear.
#include <gtest/gtest.h>

#include <algorithm>

#include "board.hpp"
#include "core/replay_guard.hpp"
#include "hal/host/device.hpp"

using hal::host::Device;
using Guard = core::ReplayGuard<board::Host::Eeprom, 12>;
constexpr uint32_t kSlack = core::kReplaySlack;

namespace {

struct ReplayGuardTest : ::testing::Test {
    Device dev;
    Device::Scope scope{dev};
    void SetUp() override { std::fill(dev.eeprom.begin(), dev.eeprom.end(), 0xFF); }
    uint32_t writes_in_region() const {
        uint32_t n = 0;
        for (uint16_t a = core::kReplayAddress; a < core::kReplayEnd; ++a) n += dev.eeprom_writes[a];
        return n;
    }
};

}  // namespace

TEST_F(ReplayGuardTest, RingFillsItsRegion) {
    EXPECT_EQ(core::kReplaySlots, 128);
    EXPECT_EQ(core::kReplayAddress + core::kReplaySlots * core::kReplayRecordSize, core::kReplayEnd);
}

TEST_F(ReplayGuardTest, OnlyFreshCountersPass) {
    Guard g;
    g.boot();
    EXPECT_TRUE(g.accept(1, 0));
    EXPECT_FALSE(g.accept(1, 0));   // the same frame again
    EXPECT_TRUE(g.accept(1, 5));    // gaps are fine (lost frames)
    EXPECT_FALSE(g.accept(1, 3));   // older than one accepted
    EXPECT_FALSE(g.accept(1, 5));
    EXPECT_TRUE(g.accept(1, 6));
    EXPECT_TRUE(g.accept(2, 3));    // senders are independent
    EXPECT_FALSE(g.accept(1, 0xFFFFFFFFu));   // never a valid counter
    EXPECT_FALSE(g.accept(core::kReplayNoSender, 9));
    EXPECT_FALSE(g.accept(core::kReplayFree, 9));   // id 0: no node has it
    EXPECT_EQ(g.floor(1), 7u);
    EXPECT_EQ(g.floor(2), 4u);
    EXPECT_EQ(g.floor(3), 0u);
    EXPECT_EQ(g.senders(), 2);
}

TEST_F(ReplayGuardTest, FloorsSurviveARebootAheadByOneWindow) {
    const auto before = dev.eeprom;
    {
        Guard g;
        g.boot();
        for (uint32_t w = 0; w < 2; ++w) {   // two comm windows: sender 1 sends 10 a window, sender 2 one
            for (uint32_t c = 0; c < 10; ++c) ASSERT_TRUE(g.accept(1, w * 10 + c));
            ASSERT_TRUE(g.accept(2, 1000 + w));
            g.persist();
        }
        EXPECT_EQ(g.floor(1), 20u);
        for (uint32_t c = 20; c < 28; ++c) ASSERT_TRUE(g.accept(1, c));   // after the last persist: not stored
    }
    Guard g;   // reboot
    g.boot();
    EXPECT_EQ(g.floor(1), 20 + 10 + kSlack);   // the floor + the window before's 10 counters + slack
    EXPECT_EQ(g.floor(2), 1002 + 1 + kSlack);
    EXPECT_FALSE(g.accept(1, 5));    // an old frame
    EXPECT_FALSE(g.accept(1, 25));   // accepted after the last persist: refused again
    EXPECT_FALSE(g.accept(1, 27));
    EXPECT_FALSE(g.accept(1, 31));   // genuine but never seen: the price (4 frames here)
    EXPECT_TRUE(g.accept(1, 32));
    EXPECT_FALSE(g.accept(2, 1001));
    EXPECT_TRUE(g.accept(2, 1005));
    for (size_t a = 0; a < dev.eeprom.size(); ++a) {
        if (a < core::kReplayAddress || a >= core::kReplayEnd) {
            ASSERT_EQ(dev.eeprom[a], before[a]) << a;
        }
    }
}

TEST_F(ReplayGuardTest, ALongUnheardSenderIsStoredAtMostAFullWindowAhead) {
    {
        Guard g;
        g.boot();
        g.accept(7, 100);
        g.persist();
        g.accept(7, 5000);   // out of range for a long time, its counter went on
        g.persist();
    }
    Guard g;
    g.boot();
    EXPECT_EQ(g.floor(7), 5001 + core::kReplayMaxWindow + kSlack);
}

TEST_F(ReplayGuardTest, OnlyChangedEntriesAreWritten) {
    Guard g;
    g.boot();
    for (uint16_t s = 1; s <= 5; ++s) g.accept(s, 10);
    g.persist();
    EXPECT_EQ(g.records(), 5u);
    const uint32_t w = writes_in_region();
    g.persist();   // nothing changed
    EXPECT_EQ(writes_in_region(), w);
    EXPECT_EQ(g.records(), 5u);
    g.accept(3, 11);
    g.accept(3, 9);   // refused: changes nothing
    g.persist();
    EXPECT_EQ(g.records(), 6u);
    EXPECT_LE(writes_in_region() - w, core::kReplayRecordSize);
}

TEST_F(ReplayGuardTest, AQuietSendersRecordOutlivesManyLapsOfTheRing) {
    {
        Guard g;
        g.boot();
        g.accept(9, 41);   // heard once, long ago
        g.persist();
        for (uint32_t w = 0; w < 2000; ++w) {   // 2000 comm windows, 3 busy senders, 8 frames each
            for (uint32_t f = 0; f < 8; ++f) {
                for (uint16_t s = 1; s <= 3; ++s) ASSERT_TRUE(g.accept(s, 100 + w * 8 + f));
            }
            g.persist();
        }
        EXPECT_EQ(g.records(), 6001u);   // 47 laps of the ring
    }
    Guard g;
    g.boot();
    EXPECT_EQ(g.floor(9), 42 + 1 + kSlack);   // its one frame: 1 counter in its window
    for (uint16_t s = 1; s <= 3; ++s) EXPECT_EQ(g.floor(s), 100 + 2000 * 8 + 8 + kSlack) << s;
    EXPECT_EQ(g.senders(), 4);
}

TEST_F(ReplayGuardTest, WearAndCostPerWindow) {
    Guard g;
    g.boot();
    const uint32_t windows = 128 * 100;   // 3 senders: 300 laps
    for (uint32_t w = 0; w < windows; ++w) {
        for (uint32_t f = 0; f < 6; ++f) {
            for (uint16_t s = 1; s <= 3; ++s) g.accept(s, w * 6 + f);
        }
        g.persist();
    }
    uint32_t most = 0;
    for (uint16_t a = core::kReplayAddress; a < core::kReplayEnd; ++a) most = std::max(most, dev.eeprom_writes[a]);
    const double bytes_per_window = double(writes_in_region()) / windows;
    // 3 records a window, one slot each: every slot once per 128/3 windows.
    EXPECT_LE(most, windows * 3 / core::kReplaySlots + 2);
    EXPECT_LE(bytes_per_window, 3.0 * core::kReplayRecordSize);
    std::printf("replay guard: %u windows x 3 senders, %.2f bytes a window (%.0f ms at 8.5 ms a byte), "
                "most-written cell %u\n",
                windows, bytes_per_window, bytes_per_window * 8.5, most);
}

TEST_F(ReplayGuardTest, ATornRecordLeavesTheOlderFloor) {
    uint8_t newest_slot = 0;
    {
        Guard g;
        g.boot();
        g.accept(1, 10);
        g.persist();   // slot 0: floor 11 + 1 + slack
        g.accept(1, 20);
        g.persist();   // slot 1: floor 21 + 10 + slack
        newest_slot = 1;
    }
    // A reset while slot 1 was being written: its CRC fails.
    dev.eeprom[core::kReplayAddress + newest_slot * core::kReplayRecordSize + 6] ^= 0x01;
    Guard g;
    g.boot();
    EXPECT_EQ(g.floor(1), 11 + 1 + kSlack);
}

TEST_F(ReplayGuardTest, MoreSendersThanEntriesEvictTheLeastRecent) {
    core::ReplayGuard<board::Host::Eeprom, 4> g;
    g.boot();
    for (uint16_t s = 1; s <= 4; ++s) g.accept(s, 100);
    g.persist();
    g.accept(1, 101);   // 2 is now the least recently accepted
    EXPECT_TRUE(g.accept(5, 7));
    EXPECT_EQ(g.evictions(), 1u);
    EXPECT_EQ(g.floor(2), 0u);
    EXPECT_EQ(g.floor(1), 102u);
    EXPECT_EQ(g.floor(5), 8u);
    EXPECT_EQ(g.senders(), 4);
    g.persist();
    // Five senders' records in the ring, four entries: the boot keeps the highest floors.
    core::ReplayGuard<board::Host::Eeprom, 4> h;
    h.boot();
    EXPECT_EQ(h.senders(), 4);
    EXPECT_EQ(h.floor(5), 0u);   // the lowest floor (8) lost to the four at 101 and up
    EXPECT_EQ(h.floor(1), 102 + 1 + kSlack);
    EXPECT_EQ(h.floor(2), 101 + 1 + kSlack);   // the evicted sender's stale record
}

namespace {

// Pumps every 9 ms (the robot's poll pace) until done; returns the pumps.
template <class G>
int drain(Device& d, G& g) {
    int pumps = 0;
    while (g.pump()) {
        ++pumps;
        d.advance_to(d.now() + Device::kTicksPerSecond * 9 / 1000);
    }
    return pumps;
}

}  // namespace

TEST_F(ReplayGuardTest, PumpWritesWhatPersistWritesWithoutWaiting) {
    Device other;   // the same windows persisted the blocking way
    std::fill(other.eeprom.begin(), other.eeprom.end(), 0xFF);
    for (int blocking = 0; blocking < 2; ++blocking) {
        Device& d = blocking ? other : dev;
        Device::Scope s(d);
        Guard g;
        g.boot();
        int pumps = 0;
        for (uint32_t w = 0; w < 50; ++w) {
            for (uint16_t snd = 1; snd <= 3; ++snd) g.accept(snd, w * 4 + snd);
            if (blocking) {
                g.persist();
            } else {
                g.begin_persist();
                pumps += drain(d, g);   // a write_byte while busy would throw here
            }
        }
        if (!blocking) {
            EXPECT_GT(pumps, 150);   // a byte a pump, 9 ms apart: never a wait
        }
    }
    EXPECT_TRUE(std::equal(dev.eeprom.begin() + core::kReplayAddress, dev.eeprom.begin() + core::kReplayEnd,
                           other.eeprom.begin() + core::kReplayAddress));
    Guard g;
    g.boot();
    EXPECT_EQ(g.floor(3), 49 * 4 + 3 + 1 + 4 + kSlack);
}

TEST_F(ReplayGuardTest, AcceptsDuringAPumpAndPersistFinishesAHalfWrittenRecord) {
    Guard g;
    g.boot();
    g.accept(1, 10);
    g.accept(2, 20);
    g.begin_persist();
    ASSERT_TRUE(g.pump());   // the first byte of sender 1's record
    EXPECT_TRUE(g.persisting());
    EXPECT_TRUE(g.accept(1, 11));   // accepted meanwhile: written by the next persist
    EXPECT_FALSE(g.accept(2, 20));
    dev.advance_to(dev.now() + Device::kEepromByteTicks);
    g.persist();   // finishes sender 1's record, then writes both entries that changed
    EXPECT_FALSE(g.persisting());
    EXPECT_FALSE(g.pump());
    Guard h;
    h.boot();
    EXPECT_EQ(h.floor(1), 12 + 1 + kSlack);
    EXPECT_EQ(h.floor(2), 21 + 1 + kSlack);
}
