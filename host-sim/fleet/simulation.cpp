#include "fleet/simulation.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/node_config.hpp"
#include "native/native_node.hpp"

namespace fs = std::filesystem;

namespace sim {

namespace {

using ImageCache = std::map<std::string, std::shared_ptr<const Firmware>>;

std::unique_ptr<Node> make_node(const NodeSetup& s, int index, ImageCache& images) {
    if (s.runner == "native") return std::make_unique<NativeNode>(s.native_role, s.boot_delay_cycles, s.reset_flags);
    if (s.runner != "simavr")
        throw SimError(fmt::format("node {}: unknown runner '{}' (simavr or native)", s.node_id, s.runner));
    std::shared_ptr<const Firmware> fw = s.firmware;
    if (!fw) {
        auto& cached = images[s.elf];
        if (!cached) cached = Firmware::load(s.elf);
        fw = cached;
    }
    if (s.frequency_hz && s.frequency_hz != fw->frequency) fw = Firmware::with_frequency(fw, s.frequency_hz);
    if (fw->frequency < kMinCpuHz || fw->frequency > kMaxCpuHz)
        throw SimError(fmt::format("'{}' runs at {} Hz: a node's CPU clock must be {}-{} Hz",
                                   fw->path.empty() ? s.elf : fw->path, fw->frequency, kMinCpuHz, kMaxCpuHz));
    auto node = std::make_unique<AvrNode>(index, fw, s.boot_delay_cycles, s.reset_flags);
    // The timeline counts the MicaZ crystal's cycles; another clock runs that much faster or slower.
    if (fw->frequency != Timeline::kTimelineHz)
        node->set_clock_ppm((double(fw->frequency) / Timeline::kTimelineHz - 1.0) * 1e6);
    return node;
}

// Every node built and loaded (EEPROM, console input), in setup order.
std::vector<std::unique_ptr<Node>> make_nodes(const std::vector<NodeSetup>& setups) {
    ImageCache images;
    std::vector<std::unique_ptr<Node>> nodes;
    for (size_t i = 0; i < setups.size(); ++i) {
        const NodeSetup& s = setups[i];
        std::unique_ptr<Node> node = make_node(s, int(i), images);
        if (!s.eeprom_image.empty()) {
            node->write_eeprom(0, s.eeprom_image);
        } else {
            if (!s.eeprom_block.empty()) node->write_eeprom(core::kConfigAddress, s.eeprom_block);
            for (const auto& [addr, bytes] : s.eeprom_extra) node->write_eeprom(addr, bytes);
        }
        for (const auto& [t, bytes] : s.uart_input) node->inject_uart(uint64_t(t * Timeline::kTimelineHz), bytes);
        nodes.push_back(std::move(node));
    }
    return nodes;
}

std::vector<uint16_t> ids_of(const std::vector<NodeSetup>& setups) {
    std::vector<uint16_t> ids;
    ids.reserve(setups.size());
    for (const NodeSetup& s : setups) ids.push_back(s.node_id);
    return ids;
}

}  // namespace

Simulation::Simulation(const std::vector<NodeSetup>& setups, uint32_t quantum_us)
    : Timeline(make_nodes(setups), ids_of(setups), quantum_us) {}

std::vector<uint8_t> config_block(const core::NodeConfig& cfg) {
    uint8_t block[core::kConfigSize];
    core::encode_config(cfg, block);
    return std::vector<uint8_t>(block, block + core::kConfigSize);
}

namespace {

// "1, 2, 3, 254": the ids a message about a missing one lists.
std::string id_list(const std::vector<NodeSetup>& setups) {
    std::string ids;
    for (const NodeSetup& s : setups) ids += (ids.empty() ? "" : ", ") + std::to_string(s.node_id);
    return ids;
}

NodeSetup& setup_of(std::vector<NodeSetup>& setups, uint16_t id, const char* option, const std::string& file) {
    for (NodeSetup& s : setups)
        if (s.node_id == id) return s;
    throw SimError(fmt::format("{} {}={}: no node has id {}; this run's nodes are {}", option, id, file, id,
                               id_list(setups)));
}

}  // namespace

void apply_overrides(std::vector<NodeSetup>& setups, const NodeOverrides& o) {
    for (const auto& [id, file] : o.image) {
        NodeSetup& s = setup_of(setups, id, "--image", file);
        if (s.runner == "native")
            throw SimError(fmt::format("--image {}={}: node {} is a native node (the firmware built for the host); "
                                       "an image needs a simavr node (runner = \"simavr\")", id, file, id));
        s.elf = file;
        s.firmware = nullptr;
    }
    for (const auto& [id, mcu] : o.mcu) setup_of(setups, id, "--mcu", mcu);   // the value: cli::parse_node_overrides
    for (const auto& [id, hz] : o.frequency) {   // the range: cli::parse_node_overrides, and make_node for any clock
        NodeSetup& s = setup_of(setups, id, "--frequency", std::to_string(hz));
        if (s.runner == "native")
            throw SimError(fmt::format("--frequency {}={}: node {} is a native node; a clock needs a simavr node", id, hz, id));
        s.frequency_hz = hz;
    }
    std::map<std::string, std::vector<uint8_t>> read;
    for (const auto& [id, file] : o.eeprom) {
        NodeSetup& s = setup_of(setups, id, "--eeprom", file);
        auto it = read.find(file);
        if (it == read.end()) it = read.emplace(file, load_eeprom_image(file)).first;
        s.eeprom_image = it->second;
        s.eeprom_block.clear();
        s.eeprom_extra.clear();
    }
}

void dump_eeproms(Timeline& t, const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    for (size_t i = 0; i < t.size(); ++i) {
        const fs::path path = fs::path(dir) / fmt::format("node-{}.eeprom.hex", t.id(i));
        std::ofstream f(path);
        // The whole EEPROM: the fleet key block too, so the file is the owner's only (before any byte is in it).
        fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace, ec);
        if (ec) throw SimError(fmt::format("cannot make {} readable by its owner only: {}", path.string(), ec.message()));
        f << eeprom_intel_hex(t.base(i).read_eeprom(0, uint16_t(kEepromBytes)));
        if (!f.flush()) throw SimError(fmt::format("cannot write {}", path.string()));
    }
}

AvrNode& Simulation::node(size_t i) {
    auto* n = dynamic_cast<AvrNode*>(&base(i));
    if (!n) throw SimError(fmt::format("node {} is a native node, not a simavr one", id(i)));
    return *n;
}

}  // namespace sim
