#include "report/led_trace.hpp"

#include <fmt/format.h>

#include <fstream>

namespace sim {

namespace {
const char* const kLed[3] = {"red", "green", "yellow"};
}  // namespace

std::string leds_csv(uint16_t node_id, uint32_t hz, const std::vector<LedRecord>& records) {
    std::string csv = fmt::format("# alley leds v1: node={} hz={}\nt_s,cycle,led,lit\n", node_id, hz);
    for (const LedRecord& r : records)
        csv += fmt::format("{:.6f},{},{},{}\n", double(r.cycle) / hz, r.cycle, kLed[r.led % 3], r.lit ? 1 : 0);
    return csv;
}

bool write_leds_csv(const std::filesystem::path& path, uint16_t node_id, uint32_t hz,
                    const std::vector<LedRecord>& records) {
    std::ofstream f(path);
    f << leds_csv(node_id, hz, records);
    return bool(f.flush());
}

Json leds_json(const LedTotals& t, uint32_t hz) {
    Json leds = Json::object();
    for (int i = 0; i < 3; ++i) leds[kLed[i]] = {{"on", t.on[i]}, {"lit_s", rounded(double(t.lit_cycles[i]) / hz, 6)}};
    if (t.dropped) leds["records_dropped"] = t.dropped;
    return leds;
}

}  // namespace sim
