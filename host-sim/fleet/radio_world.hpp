#pragma once
// The radio side of a simulation: one CC2420 model per node (MicaZ wiring,
// cc2420_avr.hpp), all on one medium (medium.hpp) with the nodes' positions,
// optional per-link loss and the pcap capture. Delivery across nodes is exact
// when the simulation's quantum is at most kMaxQuantumUs: a frame is announced
// at its TX strobe, 12 symbols before it is on air.
#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "avr/cc2420_avr.hpp"
#include "native/cc2420_native.hpp"
#include "radio/medium.hpp"

namespace sim {

class Simulation;

struct RadioSetup {
    MediumParams medium;
    std::vector<Position> positions;                     // per node, in simulation order
    std::string pcap_path;                               // empty: no capture
    bool pcap_tap = false;                               // LINKTYPE 283 (channel, RSS, LQI), else 195
    std::vector<std::tuple<int, int, double>> link_loss;  // (from index, to index, probability)
};

class RadioWorld {
public:
    static constexpr uint32_t kMaxQuantumUs = 192;   // the RX/TX turnaround: announcements stay ahead

    RadioWorld(Simulation& sim, const RadioSetup& setup);   // throws SimError on a bad set-up
    ~RadioWorld();

    Medium& medium() { return *medium_; }
    Cc2420Model& radio(size_t i) { return *models_[i]; }
    size_t size() const { return models_.size(); }
    // The node's radio counters as a JSON object (model and medium), keys in summary.json's order.
    nlohmann::ordered_json counters_json(size_t i) const;
    void flush() { medium_->flush(); }

    static std::vector<Position> line(size_t n, double spacing);
    static std::vector<Position> grid(size_t n, double spacing);

private:
    std::unique_ptr<Medium> medium_;
    std::vector<std::unique_ptr<AvrCc2420>> avr_radios_;
    std::vector<std::unique_ptr<NativeCc2420>> native_radios_;
    std::vector<Cc2420Model*> models_;   // per node, whichever binding holds it
};

}  // namespace sim
