#pragma once
// The node's outgoing 802.15.4 frame counter (the auxiliary security header's, one per frame
// it sends): strictly increasing across reboots and power cycles, so no two frames it ever
// sends under one key share a CCM* nonce, and its peers' replay guards (core/replay_guard.hpp)
// never see it go back.
//
// Persisted without wear: boot() reserves a block of kFrameCounterBlock counters by writing
// the block's end ("limit": counters below it may have been used) before any of them is used,
// and next() reserves the following block only when the current one runs out. A boot resumes
// at the newest stored limit, so a reset loses at most one block's unused counters (of 2^32).
// Records go round a ring, each into the slot after the newest, so every cell takes its turn.
//
// Layout: kFrameCounterSlots records of 8 bytes at EEPROM 0x0320..0x03FF, little endian:
//   0  magic 0xFC   1  version (1)   2  limit (u32)   6  CRC-16/CCITT-FALSE of bytes 0-5
// The newest record is the valid one with the highest limit; a record torn by a reset while
// it was being written fails its CRC and the one before it still holds (the counters of the
// block it was reserving were not used yet). An erased ring starts at counter 0.
//
// Cost and wear: a reservation is one 8-byte record written by update (only the bytes that
// differ: 3.15 on average in FrameCounterTest.WearSpreadsOverTheRing, about 27 ms blocking on
// the ATmega128), once per 256 frames and once per boot. A cell is written once per
// kFrameCounterSlots reservations, i.e. once per 7168 frames. Measured rates (alley-sim, the
// frames in radio.pcap): testbed-3 3 frames a node per 4 s slot (2700 an hour: 0.38 writes
// per cell an hour, 30 years of continuous running to the ATmega128's 100 000 write cycles);
// testbed-3-flooding up to 9 (8100 an hour: 1.1 writes per cell an hour, 10 years). The
// counter space itself lasts 2^32 frames (180 years at 2700 an hour).
//
// next() returns kFrameCounterExhausted (0xFFFFFFFF, never a valid counter) before boot() and
// once the counter space is used up: the node must then stop sending secured frames.
#include <stdint.h>

#include "core/crc16.hpp"
#include "net/byte_order.hpp"

namespace core {

constexpr uint16_t kFrameCounterAddress = 0x0320;
constexpr uint16_t kFrameCounterEnd = 0x0400;   // one past the ring
constexpr uint8_t kFrameCounterRecordSize = 8;
constexpr uint8_t kFrameCounterSlots = uint8_t((kFrameCounterEnd - kFrameCounterAddress) / kFrameCounterRecordSize);
constexpr uint8_t kFrameCounterMagic = 0xFC;
constexpr uint8_t kFrameCounterVersion = 1;
constexpr uint32_t kFrameCounterBlock = 256;
constexpr uint32_t kFrameCounterExhausted = 0xFFFFFFFFu;

inline void encode_counter_record(uint32_t limit, uint8_t (&out)[kFrameCounterRecordSize]) {
    out[0] = kFrameCounterMagic;
    out[1] = kFrameCounterVersion;
    net::le::put32(out + 2, limit);
    net::le::put16(out + 6, crc16_ccitt(out, 6));
}

// False for an erased, torn or foreign record.
inline bool decode_counter_record(const uint8_t (&in)[kFrameCounterRecordSize], uint32_t& limit) {
    if (in[0] != kFrameCounterMagic || in[1] != kFrameCounterVersion) return false;
    if (net::le::get16(in + 6) != crc16_ccitt(in, 6)) return false;
    limit = net::le::get32(in + 2);
    return true;
}

template <class Eeprom>
class FrameCounter {
public:
    // Scans the ring, resumes at the newest limit and reserves the first block. Returns the
    // first counter of this boot. Once per boot, before next().
    uint32_t boot() {
        uint32_t newest = 0;
        uint8_t newest_slot = kFrameCounterSlots - 1;   // an erased ring: the first record goes to slot 0
        bool found = false;
        uint8_t raw[kFrameCounterRecordSize];
        for (uint8_t i = 0; i < kFrameCounterSlots; ++i) {
            Eeprom::read(slot_address(i), raw, kFrameCounterRecordSize);
            uint32_t limit = 0;
            if (!decode_counter_record(raw, limit) || (found && limit <= newest)) continue;
            found = true;
            newest = limit;
            newest_slot = i;
        }
        next_ = newest;
        limit_ = newest;
        slot_ = uint8_t((newest_slot + 1) % kFrameCounterSlots);
        booted_ = true;
        if (next_ != kFrameCounterExhausted) reserve();
        return next_;
    }

    // The counter for the next frame (each value once), or kFrameCounterExhausted.
    uint32_t next() {
        if (!booted_ || next_ == kFrameCounterExhausted) return kFrameCounterExhausted;
        if (next_ >= limit_) reserve();
        return next_ == kFrameCounterExhausted ? kFrameCounterExhausted : next_++;
    }

    // Reserves the next block early when less than half of this one is left, so that a
    // quiet moment (the end of a comm window) takes the write rather than a transmission.
    void top_up() {
        if (booted_ && next_ != kFrameCounterExhausted && limit_ - next_ < kFrameCounterBlock / 2) reserve();
    }

    uint32_t peek() const { return next_; }     // what next() returns next (no reservation)
    uint32_t limit() const { return limit_; }   // the stored reservation's end
    uint32_t reservations() const { return reservations_; }   // records written since boot()

private:
    static uint16_t slot_address(uint8_t i) { return uint16_t(kFrameCounterAddress + uint16_t(i) * kFrameCounterRecordSize); }

    void reserve() {
        const uint32_t want = next_ > kFrameCounterExhausted - kFrameCounterBlock ? kFrameCounterExhausted
                                                                                  : next_ + kFrameCounterBlock;
        uint8_t raw[kFrameCounterRecordSize];
        encode_counter_record(want, raw);
        Eeprom::write(slot_address(slot_), raw, kFrameCounterRecordSize);
        slot_ = uint8_t((slot_ + 1) % kFrameCounterSlots);
        limit_ = want;
        ++reservations_;
    }

    uint32_t next_ = kFrameCounterExhausted, limit_ = 0, reservations_ = 0;
    uint8_t slot_ = 0;
    bool booted_ = false;
};

}  // namespace core
