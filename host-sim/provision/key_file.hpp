#pragma once
// The fleet key file: the one AES-128 key every node of a fleet shares, as `alley flash
// --keys` writes it into each node's key block (core/key_store.hpp) and `alley-sim --keys`
// (or a scenario's `keys = "FILE"`) gives the simulated nodes. TOML:
//
//   [fleet]
//   key = "000102030405060708090a0b0c0d0e0f"   # 32 hex digits, required
//   key_index = 1                               # 1..255, default 1
//   level = 5                                   # 1 2 3 (MIC) or 5 6 7 (ENC-MIC), default 5
//   demo = true                                 # optional: a published key, for tests only
//
// One key per fleet: every alley frame is a broadcast, so a key per link would protect
// nothing more. A bad file is a ScenarioError "FILE:LINE: fleet.KEY: what" that never
// quotes the key's digits (toml11's own messages, which quote the line, are not passed on).
#include <string>

#include "core/key_store.hpp"

namespace sim {

struct FleetKey {
    core::KeyStore store{};   // key index, level, key
    bool demo = false;        // the file says its key is published (scenarios/keys/demo.toml)
    std::string source;       // the file it came from
};

FleetKey load_key_file(const std::string& path);
FleetKey parse_key_file(const std::string& text, const std::string& source);

// True when the file can be read by others than its owner (group or world): worth a warning.
bool key_file_readable_by_others(const std::string& path);

}  // namespace sim
