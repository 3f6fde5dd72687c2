#pragma once
// The EEPROM blocks as named fields: what `alley-eeprom dump` prints (text or JSON) and
// what `alley-eeprom diff` and the fleet check compare, one name per field of the firmware's
// structs (core::NodeConfig, core::ExperimentConfig).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "eeprom_image.hpp"

namespace eeprom {

struct Field {
    std::string name;    // "node.id", "experiment.run_seed", ...
    std::string value;   // as printed: "3", "E", "0xa11e", "NOCOMM"
};

std::vector<Field> node_fields(const core::NodeConfig& c);
std::vector<Field> experiment_fields(const core::ExperimentConfig& e);
std::string describe_experiment(const core::ExperimentConfig& e);   // "L=20 D=2 k=10 ..."
// The key block's presence, never its key: "present (index 1, level 5)", "none" (erased) or
// "bad-crc" and the like (a block that does not decode).
std::string describe_key(const Decoded& d);

// Both blocks of a read-back: status, raw bytes and (when the block is valid) its fields.
nlohmann::json to_json(const Decoded& d);

struct Difference {
    std::string name, got, want;
};
// Field by field, for blocks that decode; a block that does not decode on either side is one
// difference named "<block>.status". Empty when both images hold the same blocks.
std::vector<Difference> differences(const Decoded& got, const Decoded& want);

}  // namespace eeprom
