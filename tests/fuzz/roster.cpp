// Fuzz harness roster: the roster CSV of ./alley flash (tools/eeprom/roster.cpp), checked
// against the test-bed scenario as `alley-eeprom fleet --roster` checks it. An InputError is
// its answer to a bad roster; any other exception, a crash or a sanitizer report is the
// failure. An accepted roster names every node of the scenario once, in the scenario's order.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "eeprom_image.hpp"
#include "provision/node_eeprom.hpp"
#include "roster.hpp"
#include "scenario/scenario.hpp"

namespace {
const char* const kScenario = R"(name = "testbed-3"
[[robot]]
id = 1
group = "E"
level = "STATE"
[[robot]]
id = 2
group = "E"
level = "STATE"
[[robot]]
id = 3
group = "W"
level = "STATE"
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const sim::Scenario sc = sim::parse_scenario(kScenario, "testbed.toml");
    static const std::vector<sim::NodeEeprom> nodes = sim::scenario_eeproms(sc, sim::ProvisionOptions{});
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const auto roster = eeprom::parse_roster(text, "fleet.csv", sc, nodes);
        if (roster.size() != nodes.size()) std::abort();
        for (size_t i = 0; i < roster.size(); ++i)
            if (roster[i].id != nodes[i].id) std::abort();
    } catch (const eeprom::InputError&) {
    }
    return 0;
}
