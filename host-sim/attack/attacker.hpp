#pragma once
// An attacker in the simulator (a scenario's [[attacker]], scenario/attacker_table.hpp): a
// radio of its own attached to the medium (Medium::attach_antenna) at a position, tuned to the
// fleet's channel, that hears every frame strong enough at its place (above the sensitivity;
// it is assumed to decode what it hears, collisions or not) and sends through the same medium:
// what it does reaches each node by the medium's propagation, SINR and CCA, like a node's.
//   forge   alley messages (slot, state) with any flood header, at `at`, then every `every` s;
//   replay  frames it heard (matching from/type), `delay` s after each ended;
//   modify  jam-and-replay: a heard frame is jammed from the moment its header is read (so the
//           receivers the jam drowns lose it) and a copy with one byte changed and a good FCS is
//           sent right after it (what a real attacker can do: a frame in the air cannot be
//           rewritten, only destroyed and replaced);
//   jam     constant: energy on the channel over the window (back-to-back bursts, no frame to
//           lock on); reactive: each matching frame jammed from its header on.
// A reactive attacker reads the header bytes it filters on, then needs the CC2420's 12-symbol
// RX/TX turnaround (192 us) before its energy is on the air. Acts in Simulation::on_quantum:
// every node has reached `now`, and what it sends starts at `now` or later (the quantum is at
// most 192 us, so nothing it sends starts before a receiver could learn of it).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "attack/forge.hpp"
#include "json/json_text.hpp"
#include "radio/medium.hpp"
#include "scenario/attacker_table.hpp"

namespace sim::attack {

struct AttackerCounters {
    uint64_t heard = 0;          // frames it heard (any source, any type)
    uint64_t matched = 0;        // of those, frames its filter took (replay, modify, reactive jam)
    uint64_t forged = 0, replayed = 0, modified = 0;
    uint64_t jammed_frames = 0;  // frames it jammed (reactive jam, modify)
    uint64_t jam_bursts = 0;     // energy bursts on air
    double jam_air_s = 0;        // their total air time
};

class Attacker {
public:
    // `channel`: the fleet's (used when the spec names none); `origin`: the forged messages'
    // origin when the spec names none (the assistance node's id).
    Attacker(const ScenarioAttacker& spec, Medium& medium, Position pos, uint8_t channel, uint16_t pan_id,
             uint16_t origin);

    void on_quantum(uint64_t now_ns);
    const AttackerCounters& counters() const { return c_; }
    const ScenarioAttacker& spec() const { return a_; }
    int medium_node() const { return node_; }
    Json json() const;   // summary.json's "attacker" entry

private:
    struct Send {
        std::vector<uint8_t> bytes;   // empty: energy from `at` to `until`
        uint64_t until;
        int what;                     // 0 forged, 1 replayed, 2 modified, 3 jam
    };
    bool active(uint64_t t_ns) const { return t_ns >= start_ns_ && t_ns < end_ns_; }
    bool budget() const { return a_.count < 0 || actions_ < uint64_t(a_.count); }
    void hear(uint64_t now);
    void on_frame(const Medium::FrameView& f);
    bool matches(const std::vector<uint8_t>& mpdu) const;
    void jam_frame(const Medium::FrameView& f, size_t read_bytes);
    void forge_due(uint64_t now);
    void constant_jam(uint64_t now);
    void send_due(uint64_t now);

    ScenarioAttacker a_;
    Medium& medium_;
    int node_;
    uint8_t channel_;
    uint16_t pan_id_, origin_;
    uint64_t start_ns_, end_ns_;
    uint64_t seen_ = 0;          // frames announced up to this id were looked at
    uint64_t next_forge_ns_;
    uint64_t next_jam_ns_;
    uint64_t actions_ = 0;
    uint8_t dsn_ = 0x80;
    std::map<uint16_t, HeardOrigin> heard_;
    std::multimap<uint64_t, Send> queue_;   // by air start
    AttackerCounters c_;
};

}  // namespace sim::attack
