#include "run/led_records.hpp"

#include <fmt/format.h>

#include "avr/avr_node.hpp"
#include "avr/micaz_leds.hpp"
#include "report/led_trace.hpp"
#include "timeline/sim_error.hpp"
#include "timeline/timeline.hpp"

namespace sim {

namespace {

Json leds_object(AvrNode& a) {
    const MicazLeds::Counts c = a.leds().counts(a.global_cycle());
    LedTotals t;
    for (int i = 0; i < MicazLeds::kCount; ++i) {
        t.on[i] = c.on[i];
        t.lit_cycles[i] = c.lit_cycles[i];
    }
    t.dropped = a.leds().changes_dropped();
    return leds_json(t, Timeline::kTimelineHz);
}

}  // namespace

Json node_leds_json(Node& n) {
    auto* a = dynamic_cast<AvrNode*>(&n);
    return a ? leds_object(*a) : Json();
}

Json changed_leds_json(Simulation& simulation, const std::vector<NodeSetup>& setups,
                       const std::function<bool(size_t)>& include) {
    Json leds = Json::object();
    for (size_t i = 0; i < simulation.size(); ++i) {
        auto* a = include(i) ? dynamic_cast<AvrNode*>(&simulation.base(i)) : nullptr;
        if (!a || a->leds().changes().empty()) continue;
        leds[std::to_string(setups[i].node_id)] = leds_object(*a);
    }
    return leds;
}

void write_led_records(Simulation& simulation, const std::vector<NodeSetup>& setups,
                       const std::function<std::filesystem::path(size_t)>& dir_of) {
    for (size_t i = 0; i < simulation.size(); ++i) {
        auto* a = dynamic_cast<AvrNode*>(&simulation.base(i));
        if (!a || a->leds().changes().empty()) continue;
        std::vector<LedRecord> records;
        records.reserve(a->leds().changes().size());
        for (const auto& c : a->leds().changes()) records.push_back({c.cycle, c.led, c.lit});
        const std::filesystem::path path = dir_of(i) / fmt::format("node-{}.leds.csv", setups[i].node_id);
        if (!write_leds_csv(path, setups[i].node_id, Timeline::kTimelineHz, records))
            throw OutputError("cannot write " + path.string());
    }
}

}  // namespace sim
