#include "avr/cc2420_avr.hpp"

#include "avr/avr_node.hpp"
#include "timeline/timeline.hpp"

extern "C" {
#include <avr_ioport.h>
#include <avr_spi.h>
#include <sim_avr.h>
#include <sim_io.h>
}

namespace sim {

AvrCc2420::AvrCc2420(AvrNode& node) : node_(node), avr_(node.avr()) {
    Cc2420Model::Env env;
    env.now_ns = [this] { return now_ns(); };
    env.wake_at = [this](uint64_t at) { wake_at(at); };
    env.set_pin = [this](Cc2420Model::Pin p, bool level) { set_pin(p, level); };
    model_ = std::make_unique<Cc2420Model>(std::move(env));

    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_OUTPUT), &AvrCc2420::spi_hook, this);
    spi_in_ = avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN0), &AvrCc2420::csn_hook, this);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('A'), IOPORT_IRQ_PIN5), &AvrCc2420::vreg_hook, this);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('A'), IOPORT_IRQ_PIN6), &AvrCc2420::resetn_hook, this);
    out_pins_[size_t(Cc2420Model::Pin::Fifo)] = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN7);
    out_pins_[size_t(Cc2420Model::Pin::Fifop)] = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('E'), IOPORT_IRQ_PIN6);
    out_pins_[size_t(Cc2420Model::Pin::Sfd)] = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN4);
    out_pins_[size_t(Cc2420Model::Pin::Cca)] = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN6);
    // The inputs start low (the chip is unpowered); raising 0 makes simavr's pin state explicit.
    for (auto* irq : out_pins_) avr_raise_irq(irq, 0);
}

AvrCc2420::~AvrCc2420() { avr_cycle_timer_cancel(avr_, &AvrCc2420::timer_hook, this); }

// Global cycles (the timeline's clock) in ns, rounded down: 1e9 / 7372800 Hz = 78125 / 576 ns
// per cycle, worked out in 64 bits without a 128-bit division (the model asks at every SPI byte).
uint64_t AvrCc2420::now_ns() const {
    static_assert(Timeline::kTimelineHz == 7372800, "ns per cycle = 78125 / 576");
    const uint64_t c = node_.global_cycle();
    return c / 576 * 78125 + c % 576 * 78125 / 576;
}

void AvrCc2420::spi_hook(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<AvrCc2420*>(param);
    avr_raise_irq(self->spi_in_, self->model_->spi_byte(uint8_t(value)));
}
void AvrCc2420::csn_hook(avr_irq_t*, uint32_t value, void* param) {
    static_cast<AvrCc2420*>(param)->model_->set_csn(value != 0);
}
void AvrCc2420::vreg_hook(avr_irq_t*, uint32_t value, void* param) {
    static_cast<AvrCc2420*>(param)->model_->set_vreg_en(value != 0);
}
void AvrCc2420::resetn_hook(avr_irq_t*, uint32_t value, void* param) {
    static_cast<AvrCc2420*>(param)->model_->set_resetn(value != 0);
}

void AvrCc2420::set_pin(Cc2420Model::Pin p, bool level) { avr_raise_irq(out_pins_[size_t(p)], level ? 1 : 0); }

// The node's global cycle for a time in ns, rounded up (never early).
static uint64_t cycle_at(uint64_t ns, uint32_t hz) {
    const unsigned __int128 c = (unsigned __int128)ns * hz + 999999999u;
    return uint64_t(c / 1000000000u);
}

void AvrCc2420::wake_at(uint64_t at_ns) {
    if (in_service_) {   // the timer callback re-arms itself with its return value
        service_next_ns_ = at_ns;
        service_rearm_ = true;
        return;
    }
    // In the node's own cycles (its crystal may be off: timeline/local_clock.hpp).
    const uint64_t target = node_.local_cycle(cycle_at(at_ns, Timeline::kTimelineHz));
    const uint64_t now = avr_->cycle;
    avr_cycle_timer_cancel(avr_, &AvrCc2420::timer_hook, this);
    avr_cycle_timer_register(avr_, target > now ? target - now : 1, &AvrCc2420::timer_hook, this);
}

uint64_t AvrCc2420::timer_hook(avr_t* avr, uint64_t, void* param) {
    auto* self = static_cast<AvrCc2420*>(param);
    self->in_service_ = true;
    self->service_rearm_ = false;
    self->model_->service();
    self->in_service_ = false;
    if (!self->service_rearm_) return 0;
    const uint64_t target = cycle_at(self->service_next_ns_, Timeline::kTimelineHz);
    const uint64_t local = self->node_.local_cycle(target);
    return local > avr->cycle ? local : avr->cycle + 1;
}

}  // namespace sim
