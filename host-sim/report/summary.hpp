#pragma once
// What a scenario run found, and the files that say it: summary.json and summary.txt (per
// robot: escape slot, elapsed time with collisions priced at k, collisions, state messages
// sent and heard, CPU awake and radio-on fractions, stack never reached) and trace.csv in the
// model runner's trace format (docs/trace-format.md).
#include <cstdint>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "json/json_text.hpp"
#include "report/space_time.hpp"
#include "scenario/scenario.hpp"

namespace sim {

// One boot of a node, from its banner line ("alley robot fw ... reset=CAUSE ..."): when it
// appeared (simulated s) and the cause the firmware read from MCUCSR (core/reset_cause.hpp).
struct BootRecord {
    double at_s = 0;
    std::string cause;
};

// A node's security state and counters: its boot line ("security: on level 5 key 1" or
// "security: OFF (...)") and its last "sec on|off mic_fail=.. replay=.." line (the firmware
// prints one at the end of a window in which a counter changed: the last is the total).
struct SecurityCounts {
    bool reported = false, on = false;
    unsigned mic_fail = 0, replay = 0, unsecured = 0, bad_key = 0, bad_sec = 0, bad_origin = 0, exhausted = 0, late = 0;
};
// Reads either line into `s` (other lines: false, `s` untouched).
bool parse_security_line(const std::string& text, SecurityCounts& s);
Json security_json(const SecurityCounts& s);   // summary.json's "security" of a node

struct RobotOutcome {
    uint16_t id = 0;
    char group = 'E';
    int order = 0, game_index = 0;
    std::string level;
    std::string runner;        // "simavr" or "native"
    bool escaped = false;
    int escape_slot = 0;       // the slot it escaped in
    int elapsed = 0;           // t_e at escape (slots, collisions priced at k)
    int collisions = 0;
    int slots_logged = 0;
    unsigned sent = 0, heard = 0;
    double cpu_awake = 0, radio_on = 0;
    int stack_unused = -1;     // bytes of painted RAM the stack never reached (reported at escape)
    double max_offset_mm = 0;  // farthest its body stood from its cell's centre at a slot boundary (in the alley)
    std::vector<BootRecord> resets;   // every boot, in order: the first is the power-on
    int slots_lost = 0;        // game slots skipped or repeated in its slot records before its escape
    int last_record_slot = 0;  // the slot of its last slot record (for slots_lost)
    // Its slot clock as its log tells it (summary.json's "attacker" section only): slots it synced
    // on a slot message ("sync slot N"), lost the clock ("sync lost"), took the clock over.
    int clock_syncs = 0, clock_lost = 0, clock_takeovers = 0;
    SecurityCounts security;
};

struct AlleyRunResult {
    std::vector<RobotOutcome> robots;
    bool all_escaped = false;
    int slots = 0;
    double simulated_s = 0, wall_s = 0;
    double cpu_s = 0;              // the process's CPU time for the run (less sensitive to other jobs than wall_s)
    int position_mismatches = 0;   // world cell vs the robot's own x at slot boundaries
    std::vector<BootRecord> beacon_resets;   // the assistance node's boots, the first the power-on
    SecurityCounts beacon_security;
    std::string trace_csv;
    std::vector<Fault> faults;     // the faults that began during the run (summary.json "faults")
    std::vector<Json> attackers;   // summary.json "attacker": one object per [[attacker]] (none: no key)
    Json leds = Json::object();    // the MicaZ LED counts of the nodes whose LEDs changed, by id
};

// The trace in the model runner's format (slot, then the robots in scenario order, each by its
// id): `rows` as the robots logged them (sorted here); `level` the robots' information level,
// `run` the model's run index.
std::string trace_csv(const Scenario& sc, std::vector<TraceRow>& rows, core::InfoLevel level, uint32_t run);

// summary.json (written with json_text); radio[i]: robot i's radio counters.
Json summary_json(const Scenario& sc, uint32_t run, const AlleyRunResult& r, const std::vector<Json>& radio);

// The per-robot table (what ./alley sim prints, and summary.txt).
std::string format_table(const Scenario& sc, const AlleyRunResult& r);

}  // namespace sim
