#include "radio/medium.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <iterator>
#include <cmath>

#include "radio/capture_tap.hpp"
#include "radio/cc2420_model.hpp"
#include "drivers/cc2420_definitions.hpp"
#include "net/fcs.hpp"

namespace sim {

namespace {
constexpr uint64_t kByteNs = cc2420::kByteUs * 1000ull;
constexpr uint64_t kSyncNs = cc2420::kSyncHeaderBytes * kByteNs;

inline double mw(double dbm) { return std::pow(10.0, dbm / 10.0); }
inline double dbm(double mw_) { return 10.0 * std::log10(mw_); }

uint64_t splitmix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
}  // namespace

const char* radio_event_name(RadioEvent::Kind k) {
    static const char* const kNames[] = {"tx", "energy", "rx_ok", "rx_bad", "rx_collision",
                                         "rx_lost", "cca_busy", "cca_clear", "radio_on", "radio_off"};
    return kNames[size_t(k)];
}

double pa_level_dbm(uint8_t level) {
    // Datasheet table 9: PA_LEVEL -> output power.
    static const struct { int level; double dbm; } kTable[] = {{3, -25}, {7, -15}, {11, -10}, {15, -7},
                                                               {19, -5}, {23, -3}, {27, -1}, {31, 0}};
    if (level <= 3) return -25.0;
    for (size_t i = 1; i < sizeof kTable / sizeof kTable[0]; ++i) {
        if (level <= kTable[i].level) {
            const double f = double(level - kTable[i - 1].level) / (kTable[i].level - kTable[i - 1].level);
            return kTable[i - 1].dbm + f * (kTable[i].dbm - kTable[i - 1].dbm);
        }
    }
    return 0.0;
}

struct Medium::Pcap {
    pcap_t* handle = nullptr;
    pcap_dumper_t* dumper = nullptr;
    bool tap = false;
    ~Pcap() {
        if (dumper) pcap_dump_close(dumper);
        if (handle) pcap_close(handle);
    }
};

Medium::Medium(MediumParams p)
    : p_(p), noise_mw_(mw(p.noise_dbm)), faint_mw_(mw(p.noise_dbm - kFaintBelowNoiseDb)) {}
Medium::~Medium() { flush(); }

int Medium::attach(Cc2420Model* radio, Position pos) {
    nodes_.push_back(Node{radio, pos, {}});
    pos_.push_back(pos);
    const int id = int(nodes_.size() - 1);
    nodes_.back().tuned = radio->channel();
    tuned_[nodes_.back().tuned].push_back(id);
    radio->attach(this, id);
    return id;
}

int Medium::attach_antenna(Position pos, uint8_t channel) {
    nodes_.push_back(Node{nullptr, pos, {}});
    pos_.push_back(pos);
    nodes_.back().antenna_channel = channel;
    return int(nodes_.size() - 1);
}

void Medium::set_position(int node, Position pos) {
    nodes_[size_t(node)].pos = pos;
    pos_[size_t(node)] = pos;
    heard_.clear();
    for (uint64_t& v : version_) ++v;   // every energy it hears or makes
}

uint8_t Medium::channel_of(size_t node) const {
    return nodes_[node].radio ? nodes_[node].radio->channel() : nodes_[node].antenna_channel;
}

bool Medium::open_pcap(const std::string& path, std::string& error, bool tap) {
    auto pc = std::make_unique<Pcap>();
    pc->tap = tap;
    pc->handle = tap ? pcap_open_dead(kLinktypeIeee802154Tap, 512) : pcap_open_dead(DLT_IEEE802_15_4_WITHFCS, 256);
    if (!pc->handle) {
        error = "pcap_open_dead failed";
        return false;
    }
    pc->dumper = pcap_dump_open(pc->handle, path.c_str());
    if (!pc->dumper) {
        error = pcap_geterr(pc->handle);
        return false;
    }
    pcap_ = std::move(pc);
    return true;
}

double Medium::rx_power_dbm(int from, int to, double tx_dbm) const {
    return rx_power_at(from, nodes_[size_t(to)].pos, tx_dbm);
}

double Medium::rx_mw(int from, int to, double tx_dbm) const {
    if (heard_.size() != nodes_.size() * kHeardSlots) heard_.assign(nodes_.size() * kHeardSlots, HeardFrom{});
    HeardFrom& h = heard_[size_t(to) * kHeardSlots + size_t(from) % kHeardSlots];
    if (h.from != from || h.tx_dbm != tx_dbm) h = HeardFrom{from, tx_dbm, mw(rx_power_dbm(from, to, tx_dbm))};
    return h.mw;
}

bool Medium::audible(int from, int to, double tx_dbm) const {
    // Beyond the faint distance for this TX power no pair is looked up (most pairs of a fleet
    // of alleys side by side): the distance test with a margin far above its rounding, the
    // exact one for the pairs within it.
    if (tx_dbm != faint_tx_dbm_) {
        faint_tx_dbm_ = tx_dbm;
        const double exponent = 10.0 * p_.path_loss_exponent;
        const double r = exponent > 0 ? std::pow(10.0, (tx_dbm - p_.ref_loss_db - dbm(faint_mw_)) / exponent)
                                      : std::numeric_limits<double>::infinity();
        faint_d2_ = r * r * (1.0 + 1e-9) + 1.0;   // (1 m more: a sender closer than 0.1 m counts as at 0.1 m)
    }
    const Position a = pos_[size_t(from)], b = pos_[size_t(to)];
    const double dx = a.x - b.x, dy = a.y - b.y;
    if (dx * dx + dy * dy > faint_d2_) return false;
    return rx_mw(from, to, tx_dbm) >= faint_mw_;
}

double Medium::rx_power_at(int from, Position b, double tx_dbm) const {
    const Position a = nodes_[size_t(from)].pos;
    const double d = std::max(0.1, std::hypot(a.x - b.x, a.y - b.y));
    return tx_dbm - (p_.ref_loss_db + 10.0 * p_.path_loss_exponent * std::log10(d));
}

uint64_t Medium::transmit(int node, uint64_t air_start, std::vector<uint8_t> mpdu, double tx_dbm, uint8_t channel) {
    Frame f;
    f.src = node;
    f.channel = channel;
    f.start = air_start;
    f.end = air_start + (cc2420::kSyncHeaderBytes + 1 + mpdu.size()) * kByteNs;
    f.tx_dbm = tx_dbm;
    f.bytes = std::move(mpdu);
    return announce(std::move(f));
}

uint64_t Medium::emit_energy(int node, uint64_t start, uint64_t end, double tx_dbm, uint8_t channel) {
    Frame f;
    f.src = node;
    f.channel = channel;
    f.start = start;
    f.end = std::max(start, end);
    f.tx_dbm = tx_dbm;
    f.truncated = true;   // nobody locks on it
    return announce(std::move(f));
}

uint64_t Medium::announce(Frame f) {
    constexpr uint64_t kCaptureLagNs = 1000000000;   // far more than a quantum: every earlier frame is announced
    if (f.start > kCaptureLagNs) collect(f.start - kCaptureLagNs);
    const uint64_t id = next_id_++;
    const int node = f.src;
    ++nodes_[size_t(node)].counters.frames_sent;
    f.told.assign(nodes_.size(), false);
    if (!windows_.empty()) decide_window_losses(id, f);
    if (log_)
        log_(RadioEvent{f.start, node, f.bytes.empty() ? RadioEvent::Energy : RadioEvent::Tx, id, -1,
                        double(f.bytes.size())});
    for (int i : tuned_[f.channel])
        if (i != node) post(id, f, i, 0);
    const Frame& stored = frames_.emplace(id, std::move(f)).first->second;
    by_channel_[stored.channel].add(OnAir{id, stored.start, stored.end, stored.src, true, stored.tx_dbm});
    uncaptured_.emplace(stored.start, id);
    by_end_.emplace(stored.end, id);
    ++version_[stored.channel];
    return id;
}

bool Medium::frame_view(uint64_t frame, FrameView& out) const {
    auto it = frames_.find(frame);
    if (it == frames_.end()) return false;
    const Frame& f = it->second;
    out = FrameView{f.src, f.channel, f.start, f.end, f.tx_dbm, f.truncated, &f.bytes};
    return true;
}

void Medium::post(uint64_t id, Frame& f, int node, uint64_t after) {
    f.told[size_t(node)] = true;
    if (!audible(f.src, node, f.tx_dbm)) return;   // not on its air
    Cc2420Model* r = nodes_[size_t(node)].radio;
    if (f.start >= after) r->post_air_event(f.start, kAirStart, id);
    if (f.start + kSyncNs >= after) r->post_air_event(f.start + kSyncNs, kAirSync, id);
    if (f.end >= after) r->post_air_event(f.end, kAirEnd, id);
}

void Medium::retuned(int node, uint64_t t) {
    // The events up to t found the receiver on another channel, where they do nothing.
    const uint8_t ch = nodes_[size_t(node)].radio->channel();
    retune_index(node, ch);
    for (auto it = frames_.lower_bound(nodes_[size_t(node)].first_frame); it != frames_.end(); ++it) {
        Frame& f = it->second;
        if (f.src != node && f.channel == ch && !f.told[size_t(node)]) post(it->first, f, node, t + 1);
    }
}

void Medium::retune_index(int node, uint8_t channel) {
    uint8_t& was = nodes_[size_t(node)].tuned;
    if (channel == was) return;
    std::vector<int>& from = tuned_[was];
    from.erase(std::find(from.begin(), from.end(), node));
    std::vector<int>& to = tuned_[channel];
    to.insert(std::lower_bound(to.begin(), to.end(), node), node);
    was = channel;
}

void Medium::truncate(uint64_t frame, uint64_t now) {
    auto it = frames_.find(frame);
    if (it == frames_.end()) return;
    it->second.truncated = true;
    ++version_[it->second.channel];
    if (now >= it->second.end) return;
    by_end_.erase({it->second.end, frame});
    it->second.end = std::max(now, it->second.start);
    by_channel_[it->second.channel].set_end(frame, it->second.end);
    by_end_.emplace(it->second.end, frame);
}

double Medium::energy_dbm(int node, uint64_t t, uint64_t* steady_until) const {
    const uint8_t ch = channel_of(size_t(node));
    double total = noise_mw_;
    // (The radio asks this at pin updates; with many nodes the frames of the last second are many.)
    const ChannelAir& frames = on_channel(ch);
    // The sum changes only where a frame of the channel starts or ends (the frames skipped
    // ended long before t).
    uint64_t until = UINT64_MAX;
    for (size_t k = frames.on_air_from(t); k < frames.size(); ++k) {   // summed oldest first, as over every frame
        const OnAir& f = frames.at(k);
        if (!f.live || f.src == node || t >= f.end || !audible(f.src, node, f.tx_dbm)) continue;
        if (t < f.start) {
            until = std::min(until, f.start);
            continue;
        }
        until = std::min(until, f.end);
        total += rx_mw(f.src, node, f.tx_dbm);
    }
    if (steady_until) *steady_until = until;
    return dbm(total);
}

const ChannelAir& Medium::on_channel(uint8_t channel) const {
    static const ChannelAir kNone;
    auto it = by_channel_.find(channel);
    return it == by_channel_.end() ? kNone : it->second;
}

double Medium::interference_mw(uint64_t frame, int node) const {
    const Frame& f = frames_.at(frame);
    double sum = 0;
    const ChannelAir& frames = on_channel(f.channel);
    for (size_t k = frames.on_air_from(f.start); k < frames.size(); ++k) {   // summed in id order, as over every frame
        const OnAir& g = frames.at(k);
        if (!g.live || g.id == frame || g.src == node) continue;
        if (g.end <= f.start || g.start >= f.end || !audible(g.src, node, g.tx_dbm)) continue;
        sum += rx_mw(g.src, node, g.tx_dbm);
    }
    return sum;
}

double Medium::link_loss(int from, int to) const {
    auto it = link_loss_.find({from, to});
    const double l = it == link_loss_.end() ? 0.0 : it->second;
    return 1.0 - (1.0 - l) * (1.0 - p_.extra_loss);
}

// Every receiver's fate under the loss windows open at the frame's start, in window order (a
// Gilbert-Elliott link's state moves once per frame sent on it while its window is open).
void Medium::decide_window_losses(uint64_t id, Frame& f) {
    const auto in = [](const LossWindow& w, int want, int node) {
        return want >= 0 ? node == want : node >= w.lo && node < w.hi;
    };
    for (size_t k = 0; k < windows_.size(); ++k) {
        const LossWindow& w = windows_[k];
        if (f.start < w.start_ns || f.start >= w.end_ns || !in(w, w.from, f.src)) continue;
        for (size_t i = 0; i < nodes_.size(); ++i) {
            if (int(i) == f.src || !in(w, w.to, int(i))) continue;
            const uint64_t salt = 16 + 2 * k;
            bool lost;
            if (w.gilbert) {
                bool& bad = bad_[{k, f.src, int(i)}];
                lost = draw(id, int(i), salt) < (bad ? w.loss_bad : w.loss_good);
                bad = draw(id, int(i), salt + 1) < (bad ? 1.0 - w.p_good : w.p_bad);
            } else {
                lost = draw(id, int(i), salt) < w.p;
            }
            if (!lost) continue;
            if (f.lost.empty()) f.lost.assign(nodes_.size(), false);
            f.lost[i] = true;
        }
    }
}

double Medium::draw(uint64_t frame, int node, uint64_t salt) const {
    const uint64_t h = splitmix(p_.seed ^ splitmix(frame * 0x100000001B3ull ^ splitmix(uint64_t(node) * 31 + salt)));
    return double(h >> 11) * (1.0 / 9007199254740992.0);
}

bool Medium::try_lock(uint64_t frame, int node, uint64_t t) {
    auto it = frames_.find(frame);
    if (it == frames_.end()) return false;
    const Frame& f = it->second;
    Node& n = nodes_[size_t(node)];
    if (f.channel != n.radio->channel() || f.truncated) return false;
    const double p = rx_power_dbm(f.src, node, f.tx_dbm);
    if (p < p_.sensitivity_dbm) {
        ++n.counters.below_sensitivity;
        return false;
    }
    // SINR at the SFD against whatever else is on air now.
    double others = noise_mw_;
    const ChannelAir& frames = on_channel(f.channel);
    for (size_t k = frames.on_air_from(t); k < frames.size(); ++k) {
        const OnAir& g = frames.at(k);
        if (g.live && g.id != frame && g.src != node && t >= g.start && t < g.end && audible(g.src, node, g.tx_dbm))
            others += rx_mw(g.src, node, g.tx_dbm);
    }
    if (p - dbm(others) < p_.capture_db) {
        ++n.counters.collisions;
        log(RadioEvent{t, node, RadioEvent::RxCollision, frame, f.src, p});
        return false;
    }
    if ((!f.lost.empty() && f.lost[size_t(node)]) || draw(frame, node, 1) < link_loss(f.src, node)) {
        ++n.counters.link_losses;
        log(RadioEvent{t, node, RadioEvent::RxLost, frame, f.src, p});
        return false;
    }
    ++n.counters.locked;
    return true;
}

double Medium::oqpsk_ber(double sinr) {
    // BER = 8/15 * 1/16 * sum_{k=2}^{16} (-1)^k C(16,k) exp(20 SINR (1/k - 1))
    // Above a SINR of 80 (19 dB) every exponent is below -800, where exp() is exactly 0: the
    // sum is +0 and so is the BER, the same bits as the sum gives (without 15 exp() calls that
    // underflow, the common case of a clear link).
    if (sinr > 80.0) return 0.0;
    double sum = 0;
    double c = 16;   // C(16,1)
    for (int k = 2; k <= 16; ++k) {
        c = c * (16 - k + 1) / k;
        sum += ((k % 2) ? -1.0 : 1.0) * c * std::exp(20.0 * sinr * (1.0 / k - 1.0));
    }
    return std::clamp(8.0 / 15.0 / 16.0 * sum, 0.0, 0.5);
}

double Medium::packet_error_rate(double sinr_db, size_t bytes) {
    // Above 20 dB the BER is 0 (oqpsk_ber: a SINR of 100 > 80) and 1 - pow(1, n) is 0.
    if (sinr_db > 20.0) return 0.0;
    const double ber = oqpsk_ber(std::pow(10.0, sinr_db / 10.0));
    return 1.0 - std::pow(1.0 - ber, 8.0 * double(bytes));
}

Medium::Reception Medium::finish(uint64_t frame, int node) {
    Reception r{false, false, 0, 0};
    auto it = frames_.find(frame);
    if (it == frames_.end()) return r;
    const Frame& f = it->second;
    Node& n = nodes_[size_t(node)];
    if (f.truncated) {
        ++n.counters.collisions;
        log(RadioEvent{f.end, node, RadioEvent::RxCollision, frame, f.src, rx_power_dbm(f.src, node, f.tx_dbm)});
        return r;
    }
    const double p = rx_mw(f.src, node, f.tx_dbm);
    const double i = interference_mw(frame, node);
    r.sinr_db = dbm(p) - dbm(noise_mw_ + i);
    r.rssi_dbm = dbm(p + i + noise_mw_);
    if (r.sinr_db < p_.capture_db) {
        ++n.counters.collisions;
        log(RadioEvent{f.end, node, RadioEvent::RxCollision, frame, f.src, r.rssi_dbm});
        return r;
    }
    r.ok = true;
    const double per = packet_error_rate(r.sinr_db, f.bytes.size() + 1);
    r.bit_errors = draw(frame, node, 2) < per;
    if (r.bit_errors) ++n.counters.bit_errors;
    else ++n.counters.delivered;
    log(RadioEvent{f.end, node, r.bit_errors ? RadioEvent::RxBad : RadioEvent::RxOk, frame, f.src, r.rssi_dbm});
    return r;
}

const std::vector<uint8_t>* Medium::frame_bytes(uint64_t frame) const {
    auto it = frames_.find(frame);
    return it == frames_.end() ? nullptr : &it->second.bytes;
}

bool Medium::fcs_ok(uint64_t frame) {
    auto it = frames_.find(frame);
    if (it == frames_.end()) return false;
    Frame& f = it->second;
    if (f.fcs_ok < 0) f.fcs_ok = f.bytes.size() >= 2 && net::fcs_ok(f.bytes.data(), f.bytes.size()) ? 1 : 0;
    return f.fcs_ok > 0;
}

uint64_t Medium::frame_start_ns(uint64_t frame) const {
    auto it = frames_.find(frame);
    return it == frames_.end() ? UINT64_MAX : it->second.start;
}

void Medium::collect(uint64_t t) {
    // Frames are announced up to a quantum out of time order; capture the ones
    // that started before t in (start, id) order, then forget those long over.
    while (!uncaptured_.empty() && uncaptured_.begin()->first < t) {
        const uint64_t id = uncaptured_.begin()->second;
        Frame& f = frames_.at(id);
        uncaptured_.erase(uncaptured_.begin());
        f.captured = true;
        if (pcap_ && !f.bytes.empty()) capture(id, f);
    }
    // (Every frame that ended that long ago started before t: it is captured by now.)
    constexpr uint64_t kKeepNs = 20000000;   // longer than any frame and any overlap check
    while (!by_end_.empty() && by_end_.begin()->first + kKeepNs < t) {
        const uint64_t id = by_end_.begin()->second;
        by_end_.erase(by_end_.begin());
        auto it = frames_.find(id);
        auto ch = by_channel_.find(it->second.channel);
        ch->second.forget(id);
        if (ch->second.empty()) by_channel_.erase(ch);
        frames_.erase(it);
    }
}

// The TAP capture's receiver: the mean of the radios' positions (a sniffer in the middle of the
// fleet), the same rules as a CC2420's footer: RSS the power during the frame (the frame, every
// frame overlapping it on its channel, noise), LQI the correlation value from the SINR.
Position Medium::sniffer_position() const {
    Position mid;
    int n = 0;
    for (const Node& node : nodes_) {
        if (!node.radio) continue;
        mid.x += node.pos.x;
        mid.y += node.pos.y;
        ++n;
    }
    if (n) mid = Position{mid.x / n, mid.y / n};
    return mid;
}

void Medium::capture(uint64_t id, const Frame& f) {
    std::vector<uint8_t> tap;
    const std::vector<uint8_t>* record = &f.bytes;
    if (pcap_->tap) {
        const Position at = sniffer_position();
        const auto power_mw = [&](int src, double tx_dbm) { return mw(rx_power_at(src, at, tx_dbm)); };
        double others = noise_mw_;
        const ChannelAir& frames = on_channel(f.channel);
        for (size_t k = frames.on_air_from(f.start); k < frames.size(); ++k) {
            const OnAir& g = frames.at(k);
            if (g.live && g.id != id && g.end > f.start && g.start < f.end) others += power_mw(g.src, g.tx_dbm);
        }
        const double signal = power_mw(f.src, f.tx_dbm);
        const double sinr_db = dbm(signal) - dbm(others);
        tap = tap_record(f.bytes, TapInfo{f.channel, float(dbm(signal + others)), uint8_t(correlation(sinr_db))});
        record = &tap;
    }
    pcap_pkthdr h{};
    h.ts.tv_sec = long(f.start / 1000000000ull);
    h.ts.tv_usec = long((f.start % 1000000000ull) / 1000);
    h.caplen = h.len = uint32_t(record->size());
    pcap_dump(reinterpret_cast<u_char*>(pcap_->dumper), &h, record->data());
}

double Medium::correlation(double sinr_db) { return std::clamp(50.0 + sinr_db * 3.0, 50.0, 110.0); }

void Medium::flush() {
    collect(UINT64_MAX);
    if (pcap_) pcap_dump_flush(pcap_->dumper);
}

}  // namespace sim
