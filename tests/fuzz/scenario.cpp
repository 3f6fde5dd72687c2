// Fuzz harness scenario: the scenario TOML loader (host-sim/scenario), as alley-sim --scenario
// and --set call it. Input: the file's text; each line that starts with "#set " (a TOML
// comment, so the file stays valid) also gives a --set KEY=VALUE override.
// A ScenarioError is the loader's answer to a bad file (alley-sim prints it and exits 2);
// any other exception, a crash, a hang or a sanitizer report is the failure. A file the
// loader accepts must hold only values the simulator can run: checked below.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace {

void check(bool ok) {
    if (!ok) std::abort();
}

void check_accepted(const sim::Scenario& s) {
    for (double v : {s.time_limit_s, s.cell_mm, s.body_mm, s.ir_noise_mv, s.radio.path_loss_exponent,
                     s.radio.reference_loss_db, s.radio.tx_power_dbm, s.radio.extra_loss})
        check(std::isfinite(v));
    check(s.time_limit_s >= 1 && s.cell_mm > s.body_mm && s.radio.extra_loss >= 0 && s.radio.extra_loss <= 1);
    check(s.cells >= 2 && s.channel >= 11 && s.channel <= 26 && !s.robots.empty());
    check(int(s.robots.size()) <= 2 * s.cells);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> sets;
    for (size_t at = 0; at < text.size();) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        if (text.compare(at, 5, "#set ") == 0) sets.push_back(text.substr(at + 5, end - at - 5));
        at = end + 1;
    }
    try {
        check_accepted(sim::parse_scenario(text, "fuzz.toml", sets));
    } catch (const sim::ScenarioError& e) {
        check(std::string(e.what()).rfind("fuzz.toml", 0) == 0 || std::string(e.what()).rfind("--set ", 0) == 0);
    }
    return 0;
}
