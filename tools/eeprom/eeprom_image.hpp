#pragma once
// The robot's EEPROM configuration image, built and read with the firmware's
// own code (core::encode_config / core::decode_config), so the tool and the
// node can never disagree on the layout.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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

// Reads the block back from an EEPROM image (missing bytes read as erased 0xFF)
// through core::decode_config.
struct Decoded {
    core::ConfigStatus status;
    core::NodeConfig config;  // safe defaults unless status is Ok
    uint8_t raw[core::kConfigSize];
};
Decoded decode_image(const ihex::Image& image);
Decoded decode_raw(const std::vector<uint8_t>& bytes);
// Either format, by content: a file starting with ':' is Intel HEX.
Decoded decode_file(const std::string& path);

std::string describe(const core::NodeConfig& cfg);  // "id=3 group=E role=robot ch=26 pan=0xa11e level=NOCOMM tx_power=31"

}  // namespace eeprom
