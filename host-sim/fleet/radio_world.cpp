#include "fleet/radio_world.hpp"

#include <fmt/format.h>

#include <cmath>

#include "native/native_node.hpp"
#include "fleet/simulation.hpp"

namespace sim {

RadioWorld::RadioWorld(Simulation& simulation, const RadioSetup& setup)
    : medium_(std::make_unique<Medium>(setup.medium)) {
    if (setup.positions.size() != simulation.size())
        throw SimError(fmt::format("radio: {} positions for {} nodes", setup.positions.size(), simulation.size()));
    for (size_t i = 0; i < simulation.size(); ++i) {
        if (auto* native = dynamic_cast<NativeNode*>(&simulation.base(i))) {
            native_radios_.push_back(std::make_unique<NativeCc2420>(*native));
            models_.push_back(&native_radios_.back()->model());
        } else {
            avr_radios_.push_back(std::make_unique<AvrCc2420>(simulation.node(i)));
            models_.push_back(&avr_radios_.back()->model());
        }
        medium_->attach(models_.back(), setup.positions[i]);
    }
    for (const auto& [from, to, p] : setup.link_loss) {
        if (from < 0 || to < 0 || size_t(from) >= size() || size_t(to) >= size() || !(p >= 0 && p <= 1))
            throw SimError(fmt::format("radio: bad link loss {}->{} p={}", from, to, p));
        medium_->set_link_loss(from, to, p);
    }
    if (!setup.pcap_path.empty()) {
        std::string err;
        if (!medium_->open_pcap(setup.pcap_path, err, setup.pcap_tap))
            throw OutputError(fmt::format("radio: cannot write capture '{}': {}", setup.pcap_path, err));
    }
}

RadioWorld::~RadioWorld() { medium_->flush(); }

nlohmann::ordered_json RadioWorld::counters_json(size_t i) const {
    const Cc2420Counters& c = models_[i]->counters();
    const MediumCounters& m = medium_->counters(int(i));
    return {{"tx_frames", c.tx_frames},
            {"tx_underflow", c.tx_underflow},
            {"rx_ok", c.rx_ok},
            {"rx_crc_bad", c.rx_crc_bad},
            {"rx_address_rejected", c.rx_address_rejected},
            {"rx_overflow", c.rx_overflow},
            {"locked", m.locked},
            {"collisions", m.collisions},
            {"bit_errors", m.bit_errors},
            {"link_losses", m.link_losses},
            {"below_sensitivity", m.below_sensitivity}};
}

std::vector<Position> RadioWorld::line(size_t n, double spacing) {
    std::vector<Position> p;
    for (size_t i = 0; i < n; ++i) p.push_back(Position{double(i) * spacing, 0});
    return p;
}

std::vector<Position> RadioWorld::grid(size_t n, double spacing) {
    const size_t cols = size_t(std::ceil(std::sqrt(double(n))));
    std::vector<Position> p;
    p.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const size_t row = i / cols, col = i % cols;
        p.push_back(Position{double(col) * spacing, double(row) * spacing});
    }
    return p;
}

}  // namespace sim
