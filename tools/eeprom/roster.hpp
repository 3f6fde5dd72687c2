#pragma once
// The roster: which physical robot (a programmer port, a label on its chassis) is which node
// of a scenario. A CSV file with a header line; `#` comment lines and blank lines are skipped;
// fields may be double-quoted ("R3, blue"). Columns:
//   id     (required) the node's id in the scenario: a robot's id or the assistance node's
//   port   the programmer port that reaches it (default: the command line's --port)
//   label  a physical label, unique in the roster
//   group, level, role   optional: when given they must agree with the scenario
// Checked against the scenario before anything is written: every error at once, each naming
// the file, line and column.
#include <cstdint>
#include <string>
#include <vector>

#include "provision/node_eeprom.hpp"
#include "scenario/scenario.hpp"

namespace eeprom {

struct RosterEntry {
    uint16_t id = 0;
    std::string port, label;
    int line = 0;   // in the roster file
};

// In scenario node order (robots, then the assistance node); throws InputError.
std::vector<RosterEntry> parse_roster(const std::string& text, const std::string& source, const sim::Scenario& sc,
                                      const std::vector<sim::NodeEeprom>& nodes);
std::vector<RosterEntry> read_roster(const std::string& path, const sim::Scenario& sc,
                                     const std::vector<sim::NodeEeprom>& nodes);

}  // namespace eeprom
