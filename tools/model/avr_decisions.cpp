#include "avr_decisions.hpp"

#include <simavr/avr_ioport.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_irq.h>

#include <sstream>
#include <stdexcept>

#include "avr/avr_node.hpp"
#include "game/situations.hpp"

namespace model {

namespace {
struct Marker {
    avr_t* avr = nullptr;
    uint64_t rise = 0;
    bool high = false;
    std::vector<uint64_t> cycles;
};

void on_pb0(avr_irq_t*, uint32_t value, void* param) {
    auto* m = static_cast<Marker*>(param);
    // simavr also reports unchanged levels (e.g. at reset): count only high -> low after low -> high
    if (value && !m->high) {
        m->rise = m->avr->cycle;
        m->high = true;
    } else if (!value && m->high) {
        m->cycles.push_back(m->avr->cycle - m->rise);
        m->high = false;
    }
}
}  // namespace

std::vector<DecisionOutcome> run_avr_decisions(const std::string& elf_path, int* stack_bytes) {
    auto fw = sim::Firmware::load(elf_path);
    sim::AvrNode node(0, fw, 0);
    Marker marker;
    marker.avr = node.avr();
    avr_irq_register_notify(avr_io_getirq(node.avr(), AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN0), on_pb0, &marker);
    std::string text;
    node.on_uart_byte = [&](uint8_t b, uint64_t) { text.push_back(char(b)); };
    const uint64_t limit = 4000ull * 1000 * 1000;  // ~9 simulated minutes: far beyond any sane run
    for (uint64_t t = 10'000'000ull; node.state() == sim::AvrNode::State::Running; t += 10'000'000ull) {
        node.run_until(t);
        if (text.size() >= 4 && text.compare(text.size() - 4, 4, "END\n") == 0) break;
        if (t > limit) throw std::runtime_error(elf_path + ": no END after " + std::to_string(limit) + " cycles");
    }
    if (node.state() == sim::AvrNode::State::Crashed) throw std::runtime_error(elf_path + ": " + node.stop_reason());
    std::vector<DecisionOutcome> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line) && line != "END") {
        if (line.rfind("S ", 0) == 0) {
            if (stack_bytes) *stack_bytes = std::stoi(line.substr(2));
            continue;
        }
        std::istringstream ls(line);
        unsigned i = 0;
        DecisionOutcome d;
        std::string hex;
        if (!(ls >> i >> d.action >> d.flags >> hex) || i != out.size())
            throw std::runtime_error(std::string(elf_path).append(": unexpected output line '").append(line).append("'"));
        d.next_draw = uint32_t(std::stoul(hex, nullptr, 16));
        out.push_back(d);
    }
    if (line != "END" || out.size() != game::kSituationCount || marker.cycles.size() != out.size())
        throw std::runtime_error(elf_path + ": incomplete output (" + std::to_string(out.size()) + " results, " +
                                 std::to_string(marker.cycles.size()) + " timed calls)");
    for (size_t i = 0; i < out.size(); ++i) out[i].cycles = marker.cycles[i];
    return out;
}

std::vector<DecisionOutcome> run_host_decisions() {
    std::vector<DecisionOutcome> out;
    for (uint16_t i = 0; i < game::kSituationCount; ++i) {
        game::Situation s = game::make_situation(i);
        game::Pcg32 rng(s.stream_seed, 7);
        DecisionOutcome d;
        d.action = game::decide(s.params, s.obs, s.memory, rng);
        d.flags = s.memory.flags;
        d.next_draw = rng.next();
        out.push_back(d);
    }
    return out;
}

}  // namespace model
