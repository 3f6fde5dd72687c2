#include "attack/attacker.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drivers/cc2420_definitions.hpp"

namespace sim::attack {

namespace {

constexpr uint64_t kByteNs = cc2420::kByteUs * 1000ull;
constexpr uint64_t kSyncNs = cc2420::kSyncHeaderBytes * kByteNs;   // preamble and SFD
constexpr uint64_t kTurnaroundNs = 192000;   // 12 symbols: the CC2420's RX/TX turnaround
constexpr uint64_t kBurstNs = 4000000;       // a constant jam's bursts (at most a frame's air time)
constexpr uint64_t kLookaheadNs = 400000;    // more than a quantum: what starts before now + this is sent now

uint64_t ns(double s) { return s >= 1e300 ? UINT64_MAX : uint64_t(std::llround(s * 1e9)); }

}  // namespace

Attacker::Attacker(const ScenarioAttacker& spec, Medium& medium, Position pos, uint8_t channel, uint16_t pan_id,
                   uint16_t origin)
    : a_(spec), medium_(medium), channel_(spec.channel >= 0 ? uint8_t(spec.channel) : channel), pan_id_(pan_id),
      origin_(spec.origin >= 0 ? uint16_t(spec.origin) : origin), start_ns_(ns(spec.at)), end_ns_(ns(spec.end_s())),
      next_forge_ns_(start_ns_), next_jam_ns_(start_ns_) {
    node_ = medium_.attach_antenna(pos, channel_);
    seen_ = medium_.frames_on_air_total();
}

void Attacker::on_quantum(uint64_t now) {
    hear(now);
    if (a_.kind == AttackKind::Forge) forge_due(now);
    if (a_.kind == AttackKind::Jam && a_.mode == "constant") constant_jam(now);
    send_due(now);
}

// The frames announced since the last quantum that reach it.
void Attacker::hear(uint64_t) {
    const uint64_t last = medium_.frames_on_air_total();
    for (; seen_ < last; ++seen_) {
        Medium::FrameView f{};
        if (!medium_.frame_view(seen_ + 1, f)) continue;
        if (f.src == node_ || medium_.is_antenna(f.src) || f.channel != channel_ || f.truncated || f.bytes->empty())
            continue;
        if (medium_.rx_power_dbm(f.src, node_, f.tx_dbm) < medium_.params().sensitivity_dbm) continue;
        on_frame(f);
    }
}

bool Attacker::matches(const std::vector<uint8_t>& m) const {
    if (a_.from >= 0 && mac_source(m) != a_.from) return false;
    return a_.type == "any" || a_.type == heard_type(m);
}

void Attacker::on_frame(const Medium::FrameView& f) {
    ++c_.heard;
    remember(heard_, *f.bytes);
    if (a_.kind == AttackKind::Forge || (a_.kind == AttackKind::Jam && a_.mode == "constant")) return;
    if (!active(f.start_ns) || !budget() || !matches(*f.bytes)) return;
    ++c_.matched;
    // A reactive attacker decides once it has read what it filters on: the MAC source (bytes
    // 7-8) and the message type (byte 10, after the flood header's version).
    const size_t read = a_.type != "any" ? 11 : a_.from >= 0 ? 9 : 0;
    switch (a_.kind) {
        case AttackKind::Replay:
            queue_.emplace(f.end_ns + ns(a_.delay), Send{*f.bytes, 0, 1});
            ++actions_;
            break;
        case AttackKind::Modify: {
            std::vector<uint8_t> copy = modified_copy(a_, *f.bytes);
            if (copy.empty()) return;
            if (a_.jam) jam_frame(f, std::max<size_t>(read, size_t(a_.offset) + 1));
            queue_.emplace(f.end_ns + (a_.delay >= 0 ? ns(a_.delay) : kTurnaroundNs), Send{std::move(copy), 0, 2});
            ++actions_;
            break;
        }
        default:   // reactive jam
            jam_frame(f, read);
            ++actions_;
            break;
    }
}

// Energy over the rest of frame `f` once `read_bytes` of its MPDU were on air (and the turnaround).
void Attacker::jam_frame(const Medium::FrameView& f, size_t read_bytes) {
    const uint64_t from = f.start_ns + kSyncNs + (1 + read_bytes) * kByteNs + kTurnaroundNs;
    if (from >= f.end_ns) return;   // too short to catch
    ++c_.jammed_frames;
    queue_.emplace(from, Send{{}, f.end_ns, 3});
}

void Attacker::forge_due(uint64_t now) {
    while (next_forge_ns_ < now + kLookaheadNs && active(next_forge_ns_) && budget()) {
        queue_.emplace(std::max(next_forge_ns_, now), Send{forge_frame(a_, origin_, pan_id_, dsn_++, heard_), 0, 0});
        ++actions_;
        if (a_.every <= 0) {
            next_forge_ns_ = UINT64_MAX;
            break;
        }
        next_forge_ns_ += ns(a_.every);
    }
}

void Attacker::constant_jam(uint64_t now) {
    while (next_jam_ns_ < now + kLookaheadNs && active(next_jam_ns_)) {
        const uint64_t from = std::max(next_jam_ns_, now);
        const uint64_t until = std::min(end_ns_, from + kBurstNs);
        queue_.emplace(from, Send{{}, until, 3});
        next_jam_ns_ = until;
    }
}

void Attacker::send_due(uint64_t now) {
    while (!queue_.empty() && queue_.begin()->first < now + kLookaheadNs) {
        const uint64_t at = std::max(queue_.begin()->first, now);
        Send s = std::move(queue_.begin()->second);
        queue_.erase(queue_.begin());
        if (s.bytes.empty()) {
            if (s.until <= at) continue;
            medium_.emit_energy(node_, at, s.until, a_.power_dbm, channel_);
            ++c_.jam_bursts;
            c_.jam_air_s += double(s.until - at) * 1e-9;
            continue;
        }
        if (a_.bad_fcs) s.bytes.back() ^= 0x5A;   // the control run's twin: every radio drops it at the CRC
        medium_.transmit(node_, at, std::move(s.bytes), a_.power_dbm, channel_);
        if (s.what == 0) ++c_.forged;
        else if (s.what == 1) ++c_.replayed;
        else ++c_.modified;
    }
}

Json Attacker::json() const {
    const Position p = medium_.position(node_);
    return Json{{"kind", attack_kind_name(a_.kind)},
                {"mode", a_.kind == AttackKind::Jam ? a_.mode : ""},
                {"position", {number(p.x), number(p.y)}},
                {"power_dbm", number(a_.power_dbm)},
                {"channel", channel_},
                {"heard", c_.heard},
                {"matched", c_.matched},
                {"forged", c_.forged},
                {"replayed", c_.replayed},
                {"modified", c_.modified},
                {"jammed_frames", c_.jammed_frames},
                {"jam_bursts", c_.jam_bursts},
                {"jam_air_s", rounded(c_.jam_air_s, 3)}};
}

}  // namespace sim::attack
