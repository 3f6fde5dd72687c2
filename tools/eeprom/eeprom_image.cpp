#include "eeprom_image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>

namespace eeprom {

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// Whole-string unsigned number, decimal or 0x-hex; nullopt when it is not one.
std::optional<unsigned long> number(const std::string& s) {
    if (s.empty()) return std::nullopt;
    size_t pos = 0;
    try {
        const int base = (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) ? 16 : 10;
        if (s[0] == '-' || s[0] == '+' || std::isspace(static_cast<unsigned char>(s[0]))) return std::nullopt;
        const unsigned long v = std::stoul(s, &pos, base);
        if (pos != s.size()) return std::nullopt;
        return v;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

unsigned long ranged(const std::string& what, const std::string& s, unsigned long lo, unsigned long hi,
                     const std::string& hint) {
    const auto v = number(s);
    if (!v || *v < lo || *v > hi)
        throw InputError(fmt::format("{} '{}' is invalid: {}", what, s, hint));
    return *v;
}

}  // namespace

core::NodeConfig parse_config(const ConfigInput& in) {
    core::NodeConfig c = core::default_config(core::Role::Robot);
    if (in.id.empty()) throw InputError("node id is missing");
    c.node_id = uint16_t(ranged("node id", in.id, 1, 0xFFFC, "must be 1..65532 (0 and 0xFFFD-0xFFFF are reserved)"));
    const std::string g = upper(in.group);
    if (g == "E" || g == "EAST") c.group = game::Group::kEast;
    else if (g == "W" || g == "WEST") c.group = game::Group::kWest;
    else throw InputError(fmt::format("group '{}' is invalid: must be E or W", in.group));
    const std::string r = upper(in.role);
    if (r == "ROBOT") c.role = core::Role::Robot;
    else if (r == "BEACON") c.role = core::Role::Beacon;
    else throw InputError(fmt::format("role '{}' is invalid: must be robot or beacon", in.role));
    c.channel = uint8_t(ranged("radio channel", in.channel, 11, 26, "must be an IEEE 802.15.4 2.4 GHz channel, 11..26"));
    c.pan_id = uint16_t(ranged("PAN id", in.pan, 0, 0xFFFE, "must be 0..0xFFFE (0xFFFF is the broadcast PAN)"));
    const std::string l = upper(in.level);
    const core::InfoLevel levels[] = {core::InfoLevel::Random, core::InfoLevel::RandomCommit, core::InfoLevel::NoComm,
                                      core::InfoLevel::Types, core::InfoLevel::State};
    bool found = false;
    for (auto lv : levels)
        if (l == core::level_name(lv).p || l == std::to_string(unsigned(lv))) {
            c.level = lv;
            found = true;
        }
    if (!found)
        throw InputError(fmt::format("information level '{}' is invalid: must be RANDOM, RANDOM-C, NOCOMM, TYPES or STATE (or 0..4)",
                                     in.level));
    c.tx_power = uint8_t(ranged("TX power", in.tx_power, 0, 31, "must be a CC2420 PA_LEVEL, 0..31 (31 = 0 dBm)"));
    if (!core::config_fields_valid(c))  // the firmware's own check has the last word
        throw InputError("configuration rejected by core::config_fields_valid");
    return c;
}

ihex::Image to_image(const core::NodeConfig& cfg) {
    uint8_t block[core::kConfigSize];
    core::encode_config(cfg, block);
    ihex::Image image;
    for (unsigned i = 0; i < core::kConfigSize; ++i) image[core::kConfigAddress + i] = block[i];
    return image;
}

std::string to_intel_hex(const core::NodeConfig& cfg) { return ihex::format(to_image(cfg)); }

std::vector<uint8_t> to_raw(const core::NodeConfig& cfg) {
    std::vector<uint8_t> raw(core::kConfigAddress + core::kConfigSize, 0xFF);
    for (const auto& [addr, b] : to_image(cfg)) raw[addr] = b;
    return raw;
}

Decoded decode_image(const ihex::Image& image) {
    Decoded d;
    for (auto it = image.begin(); it != image.end(); ++it)
        if (it->first >= kEepromSize)
            throw InputError(fmt::format("image has data at 0x{:x}, beyond the 4 KiB EEPROM", it->first));
    for (unsigned i = 0; i < core::kConfigSize; ++i) {
        auto it = image.find(core::kConfigAddress + i);
        d.raw[i] = it == image.end() ? 0xFF : it->second;
    }
    d.status = core::decode_config(d.raw, core::Role::Robot, d.config);
    for (unsigned i = 0; i < core::kExperimentSize; ++i) {
        auto it = image.find(core::kExperimentAddress + i);
        d.experiment_raw[i] = it == image.end() ? 0xFF : it->second;
    }
    d.experiment_status = core::decode_experiment(d.experiment_raw, d.experiment);
    uint8_t key_raw[core::kKeyStoreSize];
    for (unsigned i = 0; i < core::kKeyStoreSize; ++i) {
        auto it = image.find(core::kKeyStoreAddress + i);
        key_raw[i] = it == image.end() ? 0xFF : it->second;
    }
    core::KeyStore ks{};
    d.key_status = core::decode_key_store(key_raw, ks);
    d.key_index = ks.key_index;
    d.key_level = ks.level;
    d.key_check = 0;
    if (d.key_status == core::KeyStatus::Ok) {
        uint64_t h = 0xcbf29ce484222325ULL;
        for (uint8_t b : ks.key) h = (h ^ b) * 0x100000001b3ULL;
        d.key_check = h;
    }
    std::fill(std::begin(ks.key), std::end(ks.key), uint8_t(0));   // only presence leaves this function
    std::fill(std::begin(key_raw), std::end(key_raw), uint8_t(0));
    return d;
}

ihex::Image blocks_image(const std::vector<std::pair<uint16_t, std::vector<uint8_t>>>& blocks) {
    ihex::Image image;
    for (const auto& [addr, bytes] : blocks)
        for (size_t i = 0; i < bytes.size(); ++i) image[uint32_t(addr + i)] = bytes[i];
    return image;
}

Decoded decode_raw(const std::vector<uint8_t>& bytes) {
    if (bytes.size() > kEepromSize)
        throw InputError(fmt::format("raw image is {} bytes, the EEPROM holds {}", bytes.size(), kEepromSize));
    ihex::Image image;
    for (size_t i = 0; i < bytes.size(); ++i) image[uint32_t(i)] = bytes[i];
    return decode_image(image);
}

ihex::Image read_image_file(const std::string& path) {
    // A 4 KiB image in Intel HEX with one byte per record is under 64 KiB; allow comments and CRLF.
    constexpr size_t kMaxFileBytes = size_t{256} * 1024;
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(fmt::format("cannot open '{}'", path));
    std::vector<char> bytes(kMaxFileBytes + 1);
    f.read(bytes.data(), std::streamsize(bytes.size()));
    bytes.resize(size_t(f.gcount()));
    if (bytes.size() > kMaxFileBytes)
        throw InputError(fmt::format("'{}' is larger than {} KiB: not an EEPROM image of the ATmega128 (4 KiB)",
                                     path, kMaxFileBytes / 1024));
    if (!bytes.empty() && bytes[0] == ':') {
        try {
            ihex::Image image = ihex::parse(std::string(bytes.begin(), bytes.end()));
            for (const auto& kv : image)
                if (kv.first >= kEepromSize)
                    throw InputError(fmt::format("'{}' has data at 0x{:x}, beyond the 4 KiB EEPROM", path, kv.first));
            return image;
        } catch (const ihex::Error& e) {
            throw InputError(fmt::format("{}: {}", path, e.what()));
        }
    }
    if (bytes.size() > kEepromSize)
        throw InputError(fmt::format("'{}' is {} bytes of raw data, the EEPROM holds {}", path, bytes.size(), kEepromSize));
    ihex::Image image;
    for (size_t i = 0; i < bytes.size(); ++i) image[uint32_t(i)] = uint8_t(bytes[i]);
    return image;
}

Decoded decode_file(const std::string& path) { return decode_image(read_image_file(path)); }

std::string describe(const core::NodeConfig& c) {
    return fmt::format("id={} group={} role={} ch={} pan=0x{:04x} level={} tx_power={}", c.node_id,
                       game::group_letter(c.group), core::role_name(c.role).p, c.channel, c.pan_id,
                       core::level_name(c.level).p, c.tx_power);
}

}  // namespace eeprom
