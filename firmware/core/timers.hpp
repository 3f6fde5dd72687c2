#pragma once
// Software timers multiplexed on the HAL's single one-shot alarm. Deadlines are
// 32-bit clock ticks that wrap; comparisons use the signed difference, so a
// deadline must lie within 2^31 ticks (5 h at 115200 ticks/s) of now.
#include <stdint.h>

namespace core {

template <uint8_t N>
class SoftTimers {
    static_assert(N >= 1 && N <= 8, "the armed set is one byte");

public:
    static constexpr uint8_t kNone = 0xFF;

    void arm_at(uint8_t id, uint32_t deadline) {
        deadline_[id] = deadline;
        armed_ |= uint8_t(1u << id);
    }
    void cancel(uint8_t id) { armed_ &= uint8_t(~(1u << id)); }
    bool armed(uint8_t id) const { return armed_ & (1u << id); }
    bool armed_any() const { return armed_ != 0; }
    uint32_t deadline(uint8_t id) const { return deadline_[id]; }

    // The earliest armed deadline, if any.
    // (The loops walk the armed set with a moving bit: the AVR shifts by a variable
    // count one bit per instruction, and these run on every wake-up.)
    bool earliest(uint32_t now, uint32_t& out) const {
        bool found = false;
        int32_t best = 0;
        uint8_t left = armed_;
        for (uint8_t i = 0; left; ++i, left = uint8_t(left >> 1)) {
            if (!(left & 1)) continue;
            const int32_t d = int32_t(deadline_[i] - now);
            if (!found || d < best) {
                best = d;
                out = deadline_[i];
                found = true;
            }
        }
        return found;
    }

    // The armed timer whose deadline comes first (the most overdue; lowest id on ties), and
    // how late it is now (negative: not yet due). kNone when none is armed. The event loop's
    // one pass per handler: the timer to run, or else the deadline to sleep to.
    uint8_t first_due(uint32_t now, int32_t& late) const {
        uint8_t pick = kNone;
        late = 0;
        const uint32_t* d = deadline_;
        for (uint8_t i = 0, left = armed_; left; ++i, ++d, left = uint8_t(left >> 1)) {
            if (!(left & 1)) continue;
            const int32_t l = int32_t(now - *d);
            if (pick == kNone || l > late) {
                pick = i;
                late = l;
            }
        }
        return pick;
    }

    // Some armed timer has expired.
    bool any_expired(uint32_t now) const {
        uint8_t left = armed_;
        for (uint8_t i = 0; left; ++i, left = uint8_t(left >> 1))
            if ((left & 1) && int32_t(now - deadline_[i]) >= 0) return true;
        return false;
    }

    // Disarms and returns the most overdue expired timer (lowest id on ties), or kNone.
    uint8_t pop_expired(uint32_t now) {
        uint8_t pick = kNone, pick_bit = 0;
        int32_t most = 0;
        uint8_t left = armed_, bit = 1;
        for (uint8_t i = 0; left; ++i, left = uint8_t(left >> 1), bit = uint8_t(bit << 1)) {
            if (!(left & 1)) continue;
            const int32_t late = int32_t(now - deadline_[i]);
            if (late >= 0 && (pick == kNone || late > most)) {
                pick = i;
                pick_bit = bit;
                most = late;
            }
        }
        armed_ = uint8_t(armed_ & ~pick_bit);
        return pick;
    }

private:
    uint32_t deadline_[N] = {};
    uint8_t armed_ = 0;
};

}  // namespace core
