#pragma once
// Wires a Cc2420Model to a native node (the firmware built for the host HAL):
// the Device's SPI slave and pin writes (CSn B0, VREG_EN A5, RESETn A6) in;
// FIFO B7, FIFOP E6 (raising kEventRadio on its rising edge, as INT6), SFD D4,
// CCA D6 out. The model's events run when the Device's time passes them; the
// node's sleeps stop at the next one. Timing resolution is the host clock's
// tick (8.68 us), and the firmware's busy-waits (oscillator start) may run a
// node up to a millisecond past its quantum: close to, not exactly, the
// simavr nodes' timing.
#include <cstdint>
#include <memory>

#include "radio/cc2420_model.hpp"

namespace sim {

class NativeNode;

class NativeCc2420 {
public:
    explicit NativeCc2420(NativeNode& node);
    Cc2420Model& model() { return *model_; }

private:
    uint64_t now_ns() const;
    void set_pin(Cc2420Model::Pin p, bool level);
    void on_time();

    NativeNode& node_;
    std::unique_ptr<Cc2420Model> model_;
    uint64_t wake_ns_ = UINT64_MAX;
    mutable uint64_t ns_cycle_ = UINT64_MAX, ns_ = 0;   // now_ns() for the node's last cycle asked
};

}  // namespace sim
