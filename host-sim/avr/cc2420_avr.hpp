#pragma once
// Wires a Cc2420Model to one simulated ATmega128 with the MicaZ pin map
// (the MicaZ schematic; docs/radio.md): CSn PB0, SPI, VREG_EN PA5,
// RESETn PA6 in; FIFO PB7, FIFOP PE6 (INT6), SFD PD4, CCA PD6 out. The model
// answers each SPI byte inside the master's byte hook, and its timed events
// run as a cycle timer on the node's own timeline.
#include <cstdint>
#include <memory>

#include "radio/cc2420_model.hpp"

struct avr_t;
struct avr_irq_t;

namespace sim {

class AvrNode;

class AvrCc2420 {
public:
    explicit AvrCc2420(AvrNode& node);
    ~AvrCc2420();
    AvrCc2420(const AvrCc2420&) = delete;
    AvrCc2420& operator=(const AvrCc2420&) = delete;

    Cc2420Model& model() { return *model_; }
    uint64_t now_ns() const;

private:
    static void spi_hook(avr_irq_t*, uint32_t value, void* param);
    static void csn_hook(avr_irq_t*, uint32_t value, void* param);
    static void vreg_hook(avr_irq_t*, uint32_t value, void* param);
    static void resetn_hook(avr_irq_t*, uint32_t value, void* param);
    static uint64_t timer_hook(avr_t*, uint64_t when, void* param);
    void wake_at(uint64_t at_ns);
    void set_pin(Cc2420Model::Pin p, bool level);

    AvrNode& node_;
    avr_t* avr_;
    std::unique_ptr<Cc2420Model> model_;
    avr_irq_t* spi_in_ = nullptr;
    avr_irq_t* out_pins_[4] = {};
    bool in_service_ = false;
    uint64_t service_next_ns_ = 0;
    bool service_rearm_ = false;
};

}  // namespace sim
