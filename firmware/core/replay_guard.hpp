#pragma once
// The receiver's replay guard: for each of up to N senders the lowest frame counter it
// still accepts (one past the highest it accepted), kept across the receiver's reboots.
// Call accept() only for frames whose MIC checked: the table then holds genuine fleet
// members only, which a forger cannot fill or push out.
//
// Persistence: persist(), at the end of each comm window, writes one record for each
// sender whose entry changed since the last persist(), into a ring of kReplaySlots records
// of 8 bytes at EEPROM 0x0400..0x07FF (little endian):
//   0  sender (u16)   2  restore floor (u32: the lowest counter accepted after a reboot)
//   6  CRC-16/CCITT-FALSE of the tag byte 0x52 then bytes 0-5
// Each record goes into the next slot that holds no other sender's live record, so the
// newest record of every sender in the table survives the ring going round, and the wear
// spreads over all slots; the record an entry replaces stays valid until its successor is
// complete (a reset mid-write leaves the older one). boot() takes, per sender, the highest
// restore floor in the ring (older and evicted senders' stale records are lower or harmless).
//
// Restoring after a reboot: the frames accepted between the last persist() and a reboot are
// not stored, so the record says more than the floor: floor + a, a = the counters the sender
// used in the window before (how far its floor moved since the previous persist, at most
// kReplayMaxWindow) + kReplaySlack. A replay of those frames is refused as long as the sender sent no more than
// a in the window the reboot cut; the price is that after a reboot each sender's first
// (a - what it sent since the persist) genuine frames are dropped: about one comm window of
// that sender's frames, whatever its rate (measured in testbed-3: a robot 3 frames a 4 s
// slot, the beacon 1; with flooding, testbed-3-flooding, 6 to 9).
//
// Cost: persist() blocks; begin_persist() + pump() write the same records a byte per pump()
// without waiting (as core/journal.hpp's writer). A record is written by update (only the bytes that differ from the slot's old
// record: 4 to 8 of 8), about 40-70 ms blocking per changed sender per persist() on the
// ATmega128 (the test WearAndCostPerWindow prints the figure). Wear: with S senders changing
// every window, a slot is rewritten every kReplaySlots / S windows (testbed-3, S = 3, 4 s
// slots: every 170 s, 21 writes per cell an hour, 4700 hours of game to the ATmega128's
// 100 000 cycles).
//
// More than N senders: a new sender takes the least recently accepted entry; the evicted
// sender's frames are then guarded only by what it sends next (its older frames replay).
#include <stdint.h>

#include "core/crc16.hpp"
#include "net/byte_order.hpp"

namespace core {

constexpr uint16_t kReplayAddress = 0x0400;
constexpr uint16_t kReplayEnd = 0x0800;   // one past the ring
constexpr uint8_t kReplayRecordSize = 8;
constexpr uint8_t kReplaySlots = uint8_t((kReplayEnd - kReplayAddress) / kReplayRecordSize);
constexpr uint32_t kReplaySlack = 2;        // added to a sender's last window's counters when stored
constexpr uint32_t kReplayMaxWindow = 32;   // at most this many of them (a sender long unheard)
constexpr uint16_t kReplayNoSender = 0xFFFF;   // 802.15.4 broadcast: never a sender
constexpr uint16_t kReplayFree = 0;            // no node has id 0 (core/node_config): a free entry

inline uint16_t replay_record_crc(const uint8_t* rec) { return crc16_ccitt(rec, 6, crc16_ccitt_update(0xFFFF, 0x52)); }

inline void encode_replay_record(uint16_t sender, uint32_t floor, uint8_t (&out)[kReplayRecordSize]) {
    net::le::put16(out, sender);
    net::le::put32(out + 2, floor);
    net::le::put16(out + 6, replay_record_crc(out));
}

// False for an erased, torn or foreign record.
inline bool decode_replay_record(const uint8_t (&in)[kReplayRecordSize], uint16_t& sender, uint32_t& floor) {
    if (net::le::get16(in + 6) != replay_record_crc(in)) return false;
    const uint16_t s = net::le::get16(in);
    if (s == kReplayNoSender || s == kReplayFree) return false;
    sender = s;
    floor = net::le::get32(in + 2);
    return true;
}

template <class Eeprom, uint8_t N>
class ReplayGuard {
    static_assert(N > 0 && N < kReplaySlots, "the ring must hold every entry's record and more");

public:
    // Loads the stored restore floors. Once per boot, before accept().
    void boot() {
        for (Entry& e : table_) e = Entry{};
        job_ = 0;
        uint8_t last = kReplaySlots - 1;
        bool any = false;
        uint8_t raw[kReplayRecordSize];
        for (uint8_t i = 0; i < kReplaySlots; ++i) {
            Eeprom::read(slot_address(i), raw, kReplayRecordSize);
            uint16_t sender = 0;
            uint32_t floor = 0;
            if (decode_replay_record(raw, sender, floor) && load(sender, floor, i)) {
                any = true;
                last = i;
            }
        }
        // Any start is correct (live slots are skipped); after the last loaded one spreads wear.
        cursor_ = any ? uint8_t((last + 1) % kReplaySlots) : 0;
        for (Entry& e : table_) e.base = e.floor;
    }

    // True when `counter` is above everything accepted from `sender`: the frame is fresh.
    bool accept(uint16_t sender, uint32_t counter) {
        if (sender == kReplayNoSender || sender == kReplayFree || counter == 0xFFFFFFFFu) return false;
        Entry* e = find(sender);
        if (e && counter < e->floor) return false;
        if (!e) {
            e = take(sender);
            e->base = counter;
        }
        e->floor = counter + 1;
        e->dirty = true;
        e->used = ++tick_;
        return true;
    }

    // Writes the changed entries (blocking: Eeprom::write). At the end of each comm window.
    void persist() {
        finish_job();
        for (uint8_t i = 0; i < N; ++i) {
            if (table_[i].sender == kReplayFree || !table_[i].dirty) continue;
            start_job(i);
            finish_job();
        }
    }

    // The same without blocking: begin_persist() at the end of the window, then pump() from the
    // poll loop until it returns false. pump() writes at most one byte, and only when the EEPROM
    // is free (Eeprom::busy(), so it shares the EEPROM with other such writers), skipping the
    // bytes the slot already holds. persist() finishes a record pump() left half-written.
    void begin_persist() {
        for (Entry& e : table_) e.queued = e.sender != kReplayFree && e.dirty;
    }
    bool pump() {
        if (!job_) {
            uint8_t i = 0;
            while (i < N && !table_[i].queued) ++i;
            if (i == N) return false;
            start_job(i);
        }
        if (Eeprom::busy()) return true;
        while (job_byte_ < kReplayRecordSize) {
            const uint16_t a = uint16_t(slot_address(job_slot_) + job_byte_);
            uint8_t now = 0;
            Eeprom::read(a, &now, 1);
            const uint8_t b = job_buf_[job_byte_++];
            if (now != b) {
                Eeprom::write_byte(a, b);
                break;
            }
        }
        if (job_byte_ == kReplayRecordSize) end_job();
        return true;
    }
    bool persisting() const { return job_ != 0; }

    // The lowest counter accepted from `sender` (0 for one not in the table).
    uint32_t floor(uint16_t sender) const {
        for (const Entry& e : table_) {
            if (e.sender == sender && sender != kReplayFree) return e.floor;
        }
        return 0;
    }
    uint8_t senders() const {
        uint8_t n = 0;
        for (const Entry& e : table_) n = uint8_t(n + (e.sender != kReplayFree));
        return n;
    }
    uint32_t evictions() const { return evictions_; }
    uint32_t records() const { return records_; }   // written since construction

private:
    // All zero is a free entry (so the table starts in .bss, not copied from flash).
    struct Entry {
        uint16_t sender;   // kReplayFree: none
        uint32_t floor;
        uint32_t base;     // the floor at the last persist() (or the first counter accepted)
        uint32_t used;     // tick_ of its last accept (least recently used goes first)
        uint8_t slot1;     // its live record's slot + 1, 0 none
        bool dirty;        // accepted since its record was last started
        bool queued;       // begin_persist() wants its record written
    };

    // The record of entry i into the next free slot; its live record moves there at end_job().
    void start_job(uint8_t i) {
        Entry& e = table_[i];
        job_slot_ = free_slot();
        encode_replay_record(e.sender, restore_floor(e), job_buf_);
        job_sender_ = e.sender;
        job_ = uint8_t(i + 1);
        job_byte_ = 0;
        e.base = e.floor;
        e.dirty = e.queued = false;
        cursor_ = uint8_t((job_slot_ + 1) % kReplaySlots);
    }
    void finish_job() {
        if (!job_) return;
        Eeprom::write(uint16_t(slot_address(job_slot_) + job_byte_), job_buf_ + job_byte_,
                      uint16_t(kReplayRecordSize - job_byte_));
        end_job();
    }
    void end_job() {
        Entry& e = table_[job_ - 1];
        if (e.sender == job_sender_) e.slot1 = uint8_t(job_slot_ + 1);   // not evicted meanwhile
        job_ = 0;
        ++records_;
    }

    static uint16_t slot_address(uint8_t i) { return uint16_t(kReplayAddress + uint16_t(i) * kReplayRecordSize); }

    // What a reboot resumes at: the floor + the counters of the window before + kReplaySlack.
    static uint32_t restore_floor(const Entry& e) {
        const uint32_t used = e.floor - e.base;
        const uint32_t a = (used < kReplayMaxWindow ? used : kReplayMaxWindow) + kReplaySlack;
        return e.floor > 0xFFFFFFFFu - a ? 0xFFFFFFFFu : e.floor + a;
    }

    Entry* find(uint16_t sender) {
        for (Entry& e : table_) {
            if (e.sender == sender) return &e;
        }
        return nullptr;
    }

    // A free entry, else the least recently used one (evicted), for a new sender.
    Entry* take(uint16_t sender) {
        Entry* pick = &table_[0];
        for (Entry& e : table_) {
            if (e.sender == kReplayFree) {
                pick = &e;
                break;
            }
            if (e.used < pick->used) pick = &e;
        }
        if (pick->sender != kReplayFree) ++evictions_;
        *pick = Entry{};
        pick->sender = sender;
        return pick;
    }

    // A stored record at boot: the highest floor per sender; a full table keeps the higher.
    bool load(uint16_t sender, uint32_t floor, uint8_t slot) {
        Entry* e = find(sender);
        if (!e) e = find(kReplayFree);
        if (!e) {
            e = &table_[0];
            for (Entry& x : table_) e = x.floor < e->floor ? &x : e;
            if (floor <= e->floor) return false;
            e->sender = kReplayFree;
        }
        if (e->sender == sender && floor <= e->floor) return false;
        e->sender = sender;
        e->floor = floor;
        e->slot1 = uint8_t(slot + 1);
        return true;
    }

    // The next slot from cursor_ that holds no entry's live record (there are more slots than entries).
    uint8_t free_slot() const {
        uint8_t s = cursor_;
        for (uint8_t tries = 0; tries < kReplaySlots; ++tries, s = uint8_t((s + 1) % kReplaySlots)) {
            bool live = false;
            for (const Entry& e : table_) live = live || (e.sender != kReplayFree && e.slot1 == s + 1);
            if (!live) return s;
        }
        return cursor_;
    }

    Entry table_[N] = {};
    uint32_t tick_ = 0, evictions_ = 0, records_ = 0;
    uint8_t cursor_ = 0;
    uint8_t job_ = 0, job_slot_ = 0, job_byte_ = 0;   // the record being written: entry + 1 (0 none), slot, next byte
    uint16_t job_sender_ = 0;
    uint8_t job_buf_[kReplayRecordSize] = {};
};

}  // namespace core
