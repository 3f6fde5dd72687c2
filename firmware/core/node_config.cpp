#include "core/node_config.hpp"

#include "core/crc16.hpp"

namespace core {

NodeConfig default_config(Role role) {
    NodeConfig c;
    c.node_id = kUnconfiguredId;
    c.group = game::Group::kEast;
    c.role = role;
    c.channel = kDefaultChannel;
    c.level = InfoLevel::NoComm;
    c.pan_id = kDefaultPanId;
    c.tx_power = 31;
    return c;
}

bool config_fields_valid(const NodeConfig& c) {
    return c.node_id != 0 && c.node_id < 0xFFFE && uint8_t(c.group) <= 1 && uint8_t(c.role) <= 1 &&
           c.channel >= 11 && c.channel <= 26 && uint8_t(c.level) <= uint8_t(InfoLevel::State) &&
           c.pan_id != 0xFFFF && c.tx_power <= 31;
}

void encode_config(const NodeConfig& c, uint8_t (&out)[kConfigSize]) {
    out[0] = kConfigMagic;
    out[1] = kConfigVersion;
    out[2] = uint8_t(c.node_id);
    out[3] = uint8_t(c.node_id >> 8);
    out[4] = uint8_t(c.group);
    out[5] = uint8_t(c.role);
    out[6] = c.channel;
    out[7] = uint8_t(c.level);
    out[8] = uint8_t(c.pan_id);
    out[9] = uint8_t(c.pan_id >> 8);
    out[10] = c.tx_power;
    out[11] = out[12] = out[13] = 0;
    const uint16_t crc = crc16_ccitt(out, 14);
    out[14] = uint8_t(crc);
    out[15] = uint8_t(crc >> 8);
}

ConfigStatus decode_config(const uint8_t (&in)[kConfigSize], Role default_role, NodeConfig& out) {
    out = default_config(default_role);
    bool blank = true;
    for (uint8_t b : in) blank = blank && b == 0xFF;
    if (blank) return ConfigStatus::Blank;
    if (in[0] != kConfigMagic) return ConfigStatus::BadMagic;
    if (in[1] != kConfigVersion) return ConfigStatus::BadVersion;
    const uint16_t crc = crc16_ccitt(in, 14);
    if (in[14] != uint8_t(crc) || in[15] != uint8_t(crc >> 8)) return ConfigStatus::BadCrc;
    NodeConfig c;
    c.node_id = uint16_t(in[2] | (in[3] << 8));
    c.group = game::Group(in[4]);
    c.role = Role(in[5]);
    c.channel = in[6];
    c.level = InfoLevel(in[7]);
    c.pan_id = uint16_t(in[8] | (in[9] << 8));
    c.tx_power = in[10];
    if (!config_fields_valid(c)) return ConfigStatus::BadField;
    out = c;
    return ConfigStatus::Ok;
}

hal::FlashStr status_name(ConfigStatus s) {
    switch (s) {
        case ConfigStatus::Ok: return HAL_FLASH_STR("ok");
        case ConfigStatus::Blank: return HAL_FLASH_STR("blank");
        case ConfigStatus::BadMagic: return HAL_FLASH_STR("bad-magic");
        case ConfigStatus::BadVersion: return HAL_FLASH_STR("bad-version");
        case ConfigStatus::BadCrc: return HAL_FLASH_STR("bad-crc");
        case ConfigStatus::BadField: return HAL_FLASH_STR("bad-field");
    }
    return HAL_FLASH_STR("?");
}

hal::FlashStr level_name(InfoLevel l) {
    switch (l) {
        case InfoLevel::Random: return HAL_FLASH_STR("RANDOM");
        case InfoLevel::RandomCommit: return HAL_FLASH_STR("RANDOM-C");
        case InfoLevel::NoComm: return HAL_FLASH_STR("NOCOMM");
        case InfoLevel::Types: return HAL_FLASH_STR("TYPES");
        case InfoLevel::State: return HAL_FLASH_STR("STATE");
    }
    return HAL_FLASH_STR("?");
}

}  // namespace core
