#pragma once
// A scenario's [[attacker]] tables: a radio that is not one of the fleet's, placed in the
// medium like a node, on the fleet's channel, that forges alley messages, replays frames it
// heard, modifies frames in flight (jams the original, sends a changed copy) or jams the
// channel (constantly over a window, or reactively: each frame it hears, from its header on).
// The keys are in docs/scenarios.md ("Attackers"); host-sim/attack/ carries them out.
#include <cstdint>
#include <map>
#include <string>

namespace sim {

enum class AttackKind { Forge, Replay, Modify, Jam };
const char* attack_kind_name(AttackKind k);   // "forge", "replay", "modify", "jam"

struct ScenarioAttacker {
    AttackKind kind = AttackKind::Forge;
    double x_m = 0, y_m = 0;        // in the medium, metres (default: beside the assistance node)
    bool has_position = false;
    double power_dbm = 0;           // its transmit power: the CC2420 gives up to 0 dBm, an amplifier up to 30
    int channel = -1;               // -1: the scenario's
    double at = 0, duration = -1;   // active from `at` (s) for `for` s (< 0: to the end of the run)
    long count = -1;                // at most this many actions (forged, replayed, modified frames; jammed frames); -1 no limit
    // What it acts on (replay, modify, reactive jam): frames from MAC source `from` (-1: any),
    // of message type `type` ("slot", "state", "probe" or "any"; a secured frame's type is
    // encrypted, so it matches only "any").
    int from = -1;
    std::string type = "any";
    // forge: the message; origin/seq/epoch/hops of its flood header (-1: as last heard from
    // `origin`, seq then plus seq_ahead); src: the MAC source (-1: the origin); every: period (0: once).
    std::string message = "slot";
    int origin = -1, src = -1, seq = -1, seq_ahead = 1, epoch = -1, hops = -1;
    double every = 0;
    std::map<std::string, double> body;   // body fields given (slot: slot, elapsed_us, comm_ms, move_ms, flags;
                                          // state: id, group, vehicle, x, t_e, decision, slot)
    double delay = -1;                    // replay: seconds after the heard frame's end (default 0.001); modify: the
                                          // copy's (default: the 192 us turnaround)
    int offset = -1, xor_mask = -1, value = -1;   // modify: the MPDU byte changed (xor, or set to value)
    bool jam = true;                      // modify: jam the original (false: only send the copy after it)
    bool bad_fcs = false;                 // its frames' FCS broken: the same air time, nothing a radio accepts
    std::string mode = "constant";        // jam: "constant" or "reactive"
    std::string origin_at;                // "FILE:LINE: attacker[i]" (messages)

    double end_s() const { return duration < 0 ? 1e300 : at + duration; }
};

}  // namespace sim
