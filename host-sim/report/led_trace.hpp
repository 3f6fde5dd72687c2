#pragma once
// The MicaZ LEDs' records of a run (docs/trace-format.md, "LED records"): DIR/node-ID.leds.csv
// with every change of a node's red, green and yellow LED, and the per-LED counts summary.json
// gives each node (on-transitions, seconds lit).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "json/json_text.hpp"

namespace sim {

struct LedRecord {
    uint64_t cycle;   // global cycle
    uint8_t led;      // 0 red (PA0), 1 green (PA1), 2 yellow (PA2)
    bool lit;
};

struct LedTotals {
    unsigned on[3] = {};
    uint64_t lit_cycles[3] = {};
    uint64_t dropped = 0;   // changes counted but past the records kept
};

// node-ID.leds.csv's text: a "# alley leds v1" comment line, the header, one row per change.
std::string leds_csv(uint16_t node_id, uint32_t hz, const std::vector<LedRecord>& records);

// Writes it to `path` (DIR/node-ID.leds.csv); false when it cannot.
bool write_leds_csv(const std::filesystem::path& path, uint16_t node_id, uint32_t hz,
                    const std::vector<LedRecord>& records);

// {"red": {"on": N, "lit_s": S}, "green": ..., "yellow": ...} (+ "records_dropped" when some were).
Json leds_json(const LedTotals& t, uint32_t hz);

}  // namespace sim
