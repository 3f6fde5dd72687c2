#pragma once
// The per-node configuration block kept in EEPROM: written by `alley flash`
// (tools/eeprom-image, which uses this same code) and read at every boot.
//
// Layout, 16 bytes at EEPROM address 0x0020 (address 0 is avoided: it is the
// cell most often corrupted by a brown-out during a write), little endian:
//   0  magic 0xA1          1  version (1)
//   2  node id (u16)       4  group (0 E, 1 W)     5  role (0 robot, 1 beacon)
//   6  radio channel 11-26 7  information level (0 RANDOM .. 4 STATE)
//   8  PAN id (u16)       10  TX power, CC2420 PA_LEVEL 0-31 (31 = 0 dBm)
//  11  reserved, 0 (3 B)  14  CRC-16/CCITT-FALSE of bytes 0-13 (u16)
// A block that fails any check is never used: the node runs on safe defaults
// (unconfigured id, no motion) and says why at boot.
#include <stdint.h>

#include "game/group.hpp"
#include "hal/flash_string.hpp"

namespace core {

enum class Role : uint8_t { Robot = 0, Beacon = 1 };
enum class InfoLevel : uint8_t { Random = 0, RandomCommit = 1, NoComm = 2, Types = 3, State = 4 };

struct NodeConfig {
    uint16_t node_id;
    game::Group group;
    Role role;
    uint8_t channel;
    InfoLevel level;
    uint16_t pan_id;
    uint8_t tx_power;
};

enum class ConfigStatus : uint8_t { Ok = 0, Blank, BadMagic, BadVersion, BadCrc, BadField };

constexpr uint16_t kConfigAddress = 0x0020;
constexpr uint8_t kConfigSize = 16;
constexpr uint8_t kConfigMagic = 0xA1;
constexpr uint8_t kConfigVersion = 1;
constexpr uint16_t kUnconfiguredId = 0xFFFD;   // 0xFFFE/0xFFFF are 802.15.4 "no address"/broadcast
constexpr uint16_t kDefaultPanId = 0xA11E;
constexpr uint8_t kDefaultChannel = 26;

NodeConfig default_config(Role role);
void encode_config(const NodeConfig& cfg, uint8_t (&out)[kConfigSize]);
// On any failure `out` is set to default_config(default_role).
ConfigStatus decode_config(const uint8_t (&in)[kConfigSize], Role default_role, NodeConfig& out);
// Field checks alone (ids, ranges), as the flash tool validates its input.
bool config_fields_valid(const NodeConfig& cfg);

// Names kept in flash on the AVR (.p is a plain pointer on the host).
hal::FlashStr status_name(ConfigStatus s);   // "ok", "blank", "bad-magic", ...
hal::FlashStr level_name(InfoLevel l);       // "RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"
inline hal::FlashStr role_name(Role r) { return r == Role::Robot ? HAL_FLASH_STR("robot") : HAL_FLASH_STR("beacon"); }

}  // namespace core
