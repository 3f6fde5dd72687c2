#pragma once
// The MicaZ LEDs of a run's simavr nodes (avr/micaz_leds.hpp) as the run's files give them
// (report/led_trace.hpp, docs/trace-format.md "LED records"): node-ID.leds.csv for every node
// whose LEDs changed, and their counts for summary.json.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fleet/simulation.hpp"
#include "json/json_text.hpp"
#include "timeline/node.hpp"

namespace sim {

// A simavr node's LED counts ({"red": {...}, ...}); null for a native one (it has no LEDs).
Json node_leds_json(Node& n);

// {"ID": {...}, ...}: the counts of every simavr node i with include(i) whose LEDs changed
// ({} if none did).
Json changed_leds_json(Simulation& simulation, const std::vector<NodeSetup>& setups,
                       const std::function<bool(size_t)>& include);

// Writes dir_of(i)/node-ID.leds.csv for every simavr node i whose LEDs changed; throws
// OutputError when one cannot be written.
void write_led_records(Simulation& simulation, const std::vector<NodeSetup>& setups,
                       const std::function<std::filesystem::path(size_t)>& dir_of);

}  // namespace sim
