#pragma once
// The frames of one channel in id order, as the medium's sums (energy, interference, SINR at
// the SFD, the TAP capture's RSS) walk them: per frame what a sum needs (sender, air time, TX
// power) side by side, so that a walk over the last milliseconds of a busy channel reads a few
// cache lines instead of chasing a tree. A forgotten frame leaves a gap, skipped as if it were
// not there, until every older one is forgotten too (frames are forgotten about in end order,
// which is nearly id order).
#include <algorithm>
#include <cstdint>
#include <deque>

namespace sim {

struct OnAir {
    uint64_t id;
    uint64_t start, end;
    int src;
    bool live;   // false: forgotten (a gap)
    double tx_dbm;
};

class ChannelAir {
public:
    // `a.id` is above every id added before.
    void add(const OnAir& a) {
        frames_.push_back(a);
        frames_.back().live = true;
        ++live_;
    }
    void set_end(uint64_t id, uint64_t end) {
        if (OnAir* a = find(id)) a->end = end;
    }
    void forget(uint64_t id) {
        OnAir* a = find(id);
        if (!a || !a->live) return;
        a->live = false;
        --live_;
        while (!frames_.empty() && !frames_.front().live) frames_.pop_front();
    }
    bool empty() const { return live_ == 0; }

    // The first frame (an index for at()) that can be on air at t or later: frames are announced
    // at most a quantum and a native node's busy-wait (~1 ms) out of time order and last at most
    // 4.3 ms, so once one (newest first) ended 10 ms before t, no older one reaches t. A walk
    // from here to size() skips the gaps (live false).
    size_t on_air_from(uint64_t t) const {
        constexpr uint64_t kOlderAllOverNs = 10000000;
        size_t i = frames_.size();
        for (size_t k = i; k-- > 0;) {
            const OnAir& a = frames_[k];
            if (!a.live) continue;
            if (a.end + kOlderAllOverNs < t) break;
            i = k;
        }
        return i;
    }
    size_t size() const { return frames_.size(); }
    const OnAir& at(size_t i) const { return frames_[i]; }

private:
    OnAir* find(uint64_t id) {
        auto it = std::lower_bound(frames_.begin(), frames_.end(), id,
                                   [](const OnAir& a, uint64_t want) { return a.id < want; });
        return it != frames_.end() && it->id == id ? &*it : nullptr;
    }

    std::deque<OnAir> frames_;
    size_t live_ = 0;
};

}  // namespace sim
