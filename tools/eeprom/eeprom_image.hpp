#pragma once
// The robot's EEPROM configuration image, built and read with the firmware's
// own code (core::encode_config / core::decode_config), so the tool and the
// node can never disagree on the layout.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/experiment_config.hpp"
#include "core/key_store.hpp"
#include "core/node_config.hpp"
#include "image/intel_hex.hpp"

namespace eeprom {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

constexpr uint32_t kEepromSize = 4096;  // ATmega128

// What the user typed, as text (as it comes from a CLI or a roster file).
struct ConfigInput {
    std::string id, group = "E", role = "robot", channel = "26", pan = "0xA11E", level = "NOCOMM", tx_power = "31";
};

// Validates every field and says which one is wrong and why (throws InputError).
core::NodeConfig parse_config(const ConfigInput& in);

// The block at core::kConfigAddress, as an Intel HEX image (only those 16 bytes)
// or as a raw binary from address 0 (0xFF before the block, as erased EEPROM).
ihex::Image to_image(const core::NodeConfig& cfg);
std::string to_intel_hex(const core::NodeConfig& cfg);
std::vector<uint8_t> to_raw(const core::NodeConfig& cfg);

// An EEPROM image of blocks: (address, bytes) each, as provision/ lays them out.
ihex::Image blocks_image(const std::vector<std::pair<uint16_t, std::vector<uint8_t>>>& blocks);

// The blocks read back from an EEPROM image (missing bytes read as erased 0xFF) through the
// firmware's own readers, core::decode_config, core::decode_experiment and core::decode_key_store.
struct Decoded {
    core::ConfigStatus status;
    core::NodeConfig config;  // safe defaults unless status is Ok
    uint8_t raw[core::kConfigSize];
    core::ExperimentStatus experiment_status;
    core::ExperimentConfig experiment;  // the contract's defaults unless experiment_status is Ok
    uint8_t experiment_raw[core::kExperimentSize];
    // The key block (0x0300): whether it holds a key, and its index and level. Never the key.
    core::KeyStatus key_status;
    uint8_t key_index, key_level;   // 0 unless key_status is Ok
    uint64_t key_check;             // FNV-1a of the key, to tell two keys apart (never printed); 0 unless Ok
};
Decoded decode_image(const ihex::Image& image);
Decoded decode_raw(const std::vector<uint8_t>& bytes);
// Either format, by content: a file starting with ':' is Intel HEX, anything else raw bytes
// from address 0. Reads at most a little more than a 4 KiB image can take (a device such as
// /dev/zero is refused, not read forever); every problem is an InputError naming the file.
ihex::Image read_image_file(const std::string& path);
Decoded decode_file(const std::string& path);

std::string describe(const core::NodeConfig& cfg);  // "id=3 group=E role=robot ch=26 pan=0xa11e level=NOCOMM tx_power=31"

}  // namespace eeprom
