#include "radio/cc2420_model.hpp"

#include <algorithm>

#include "radio/cc2420_timing.hpp"
#include "radio/medium.hpp"

// Power and reset, the status and CCA, the output pins, and the event queue the chip's
// timing runs on. The SPI side is in cc2420_spi.cpp, the frames in cc2420_frames.cpp.

namespace sim {

using namespace cc2420;
using namespace cc2420_timing;

Cc2420Model::Cc2420Model(Env env) : env_(std::move(env)) {}

void Cc2420Model::reset_chip() {
    std::fill(std::begin(regs_), std::end(regs_), 0);
    regs_[MAIN] = kResetMain;
    regs_[MDMCTRL0] = kResetMdmctrl0;
    regs_[MDMCTRL1] = kResetMdmctrl1;
    regs_[RSSI] = kResetRssi;
    regs_[SYNCWORD] = kResetSyncword;
    regs_[TXCTRL] = kResetTxctrl;
    regs_[RXCTRL0] = kResetRxctrl0;
    regs_[RXCTRL1] = kResetRxctrl1;
    regs_[FSCTRL] = kResetFsctrl;
    regs_[SECCTRL0] = kResetSecctrl0;
    regs_[SECCTRL1] = kResetSecctrl1;
    regs_[IOCFG0] = kResetIocfg0;
    regs_[IOCFG1] = kResetIocfg1;
    regs_[MANFIDL] = kResetManfidl;
    regs_[MANFIDH] = kResetManfidh;
    regs_[FSMTC] = kResetFsmtc;
    regs_[AGCCTRL] = kResetAgcctrl;
    // RAM content is undefined after power-up; zero is as good as any.
    std::fill(std::begin(ram_), std::end(ram_), 0);
    fsm_ = Fsm::PowerDown;
    osc_on_ = false;
    tx_underflow_ = false;
    tx_count_ = 0;
    spi_ = Spi::Address;
    rxfifo_.clear();
    rx_frames_.clear();
    rx_head_read_ = 0;
    rx_overflow_ = false;
    locked_frame_ = 0;
    tx_frame_ = 0;
    ack_pending_ = manual_ack_ = last_rx_ackable_ = false;
    cca_energy_busy_ = false;
    rx_head_popped_.clear();
    rx_write_left_ = rx_write_size_ = 0;
    rx_ram_pos_ = 0;
    sec_reset();
    clear_events();
    arm_wake();
    check_channel();
}

void Cc2420Model::clear_events() {
    events_.clear();
    if (medium_) medium_->forget(node_);
}

void Cc2420Model::check_channel() {
    const uint8_t ch = channel();
    if (ch == channel_told_) return;
    channel_told_ = ch;
    if (medium_) medium_->retuned(node_, now());
}

void Cc2420Model::set_vreg_en(bool on) {
    if (on == vreg_) return;
    vreg_ = on;
    if (!supply_) return;   // no supply: only the pin's level is kept
    if (!on) {
        fsm_ = Fsm::Off;
        clear_events();
        rxfifo_.clear();
        rx_frames_.clear();
        locked_frame_ = 0;
    } else if (resetn_) {
        reset_chip();
    }
    update_pins();
}

void Cc2420Model::power_off() {
    // What is on air ends now (unreceivable); the chip loses its state as with VREG_EN low.
    if (medium_ && tx_frame_ && fsm_ == Fsm::Tx && now() < tx_end_) medium_->truncate(tx_frame_, now());
    tx_frame_ = 0;
    supply_ = false;
    fsm_ = Fsm::Off;
    clear_events();
    rxfifo_.clear();
    rx_frames_.clear();
    locked_frame_ = 0;
    update_pins();
}

void Cc2420Model::power_on() {
    if (supply_) return;
    supply_ = true;
    // The MCU's pins kept their levels: with VREG_EN and RESETn high the chip starts as at power-up.
    if (vreg_ && resetn_) reset_chip();
    update_pins();
}

void Cc2420Model::set_resetn(bool high) {
    if (high == resetn_) return;
    resetn_ = high;
    if (!supply_) return;
    if (vreg_) {
        if (high) reset_chip();
        else fsm_ = Fsm::Off;   // held in reset
    }
    update_pins();
}

void Cc2420Model::set_csn(bool high) {
    csn_high_ = high;
    if (high) spi_ = Spi::Address;   // every access ends with CSn
}

bool Cc2420Model::osc_stable(uint64_t t) const { return osc_on_ && t >= osc_on_at_ + kOscStartNs; }

bool Cc2420Model::rssi_valid(uint64_t t) const { return fsm_ == Fsm::Rx && t >= rx_on_at_ + kRssiValidUs * kUs; }


uint8_t Cc2420Model::channel() const {
    const int freq = regs_[FSCTRL] & FSCTRL_FREQ_MASK;
    const int ch = (freq - 357) / 5 + 11;
    return (freq - 357) % 5 == 0 && ch >= 11 && ch <= 26 ? uint8_t(ch) : 0;   // 0: between channels
}

double Cc2420Model::tx_power_dbm() const { return pa_level_dbm(uint8_t(regs_[TXCTRL] & TXCTRL_PA_LEVEL_MASK)); }

uint8_t Cc2420Model::status() {
    uint8_t s = 0;
    if (osc_stable()) s |= XOSC16M_STABLE;
    if (tx_underflow_) s |= TX_UNDERFLOW;
    if (fsm_ == Fsm::TxCalibrate || fsm_ == Fsm::Tx) s |= TX_ACTIVE;
    if (fsm_ == Fsm::Rx || fsm_ == Fsm::Tx || fsm_ == Fsm::RxCalibrate || fsm_ == Fsm::TxCalibrate) s |= LOCK;
    if (rssi_valid()) s |= RSSI_VALID;
    if (sec_busy()) s |= ENC_BUSY;
    return s;
}

bool Cc2420Model::cca_clear(uint64_t t) {
    if (!rssi_valid(t) || !medium_) return false;
    const double thr = double(int8_t(regs_[RSSI] >> 8)) + kRssiOffset;
    const double e = energy_dbm(t);
    const int mode = (regs_[MDMCTRL0] >> MDMCTRL0_CCA_MODE_SHIFT) & 3;
    // CCA_HYST (dB): the energy reads busy from the threshold up and clear again only below
    // the threshold minus the hysteresis.
    const double hyst = double((regs_[MDMCTRL0] >> MDMCTRL0_CCA_HYST_SHIFT) & 7);
    cca_energy_busy_ = cca_energy_busy_ ? e >= thr - hyst : e >= thr;
    const bool below = !cca_energy_busy_;
    const bool receiving = locked_frame_ != 0;
    switch (mode) {
    case 1: return below;
    case 2: return !receiving;
    case 3: return below && !receiving;
    default: return true;   // reserved
    }
}

double Cc2420Model::energy_dbm(uint64_t t) {
    const uint8_t ch = channel();
    if (energy_.version != medium_->version(ch) || energy_.channel != ch || t < energy_.from || t >= energy_.until) {
        energy_.dbm = medium_->energy_dbm(node_, t, &energy_.until);
        energy_.version = medium_->version(ch);
        energy_.channel = ch;
        energy_.from = t;
    }
    return energy_.dbm;
}

void Cc2420Model::post_air_event(uint64_t at_ns, int kind, uint64_t frame) { schedule(at_ns, kind, frame); }

void Cc2420Model::schedule(uint64_t at, int kind, uint64_t frame) {
    const auto later = std::upper_bound(events_.begin(), events_.end(), at,
                                        [](uint64_t t, const std::pair<uint64_t, Event>& e) { return t < e.first; });
    events_.insert(later, {at, Event{kind, frame}});
    arm_wake();
}

void Cc2420Model::cancel(int kind) {
    events_.erase(std::remove_if(events_.begin(), events_.end(),
                                 [kind](const std::pair<uint64_t, Event>& e) { return e.second.kind == kind; }),
                  events_.end());
    arm_wake();
}

void Cc2420Model::arm_wake() {
    const uint64_t next = events_.empty() ? UINT64_MAX : events_.front().first;
    if (next == wake_requested_) return;
    wake_requested_ = next;
    if (next != UINT64_MAX && env_.wake_at) env_.wake_at(next);
}

void Cc2420Model::service() {
    const uint64_t t = now();
    wake_requested_ = UINT64_MAX;
    while (!events_.empty() && events_.front().first <= t) {
        const Event e = events_.front().second;
        const uint64_t at = events_.front().first;
        events_.erase(events_.begin());
        handle(e, at);
    }
    arm_wake();
}

void Cc2420Model::handle(const Event& e, uint64_t t) {
    switch (e.kind) {
    case kEvRxOn:
        if (fsm_ == Fsm::RxCalibrate) fsm_ = Fsm::Rx;
        break;
    case kEvRssiValid:   // CCA becomes valid: update_pins below
    case kEvOscStable:   // XOSC16M_STABLE rises (a CCA/SFD multiplexer output): update_pins below
        break;
    case kEvTxSfd:
        fsm_ = Fsm::Tx;
        break;
    case kEvSecDone:
        sec_done();
        break;
    case kEvTxEnd:
        tx_frame_ = 0;
        // After TX the chip calibrates and returns to RX (12 symbols).
        start_rx(t);
        return;
    case Medium::kAirStart:
        break;   // energy changed: CCA below
    case Medium::kAirSync:
        if (!locked_frame_ && powered() && listening(t) && medium_ && medium_->try_lock(e.frame, node_, t)) {
            locked_frame_ = e.frame;
            ++counters_.rx_locked;
        }
        break;
    case Medium::kAirEnd:
        if (locked_frame_ == e.frame) rx_frame_end(e.frame, t);
        break;
    default: break;
    }
    update_pins();
}

// IOCFG1.CCAMUX / SFDMUX: what the CCA and SFD pins carry. 0 is the pin's own signal, 24
// XOSC16M_STABLE (what Contiki and TinyOS poll after SXOSCON); the other test outputs (ADC
// and modem internals) are not modelled and read low.
bool Cc2420Model::mux_signal(uint8_t select, bool normal, uint64_t t) const {
    switch (select) {
    case kMuxNormal: return normal;
    case kMuxXosc16mStable: return osc_stable(t);
    default: return false;
    }
}

void Cc2420Model::update_pins() {
    bool level[size_t(Pin::kCount)] = {};
    bool cca_busy = false;
    const uint16_t io = regs_[IOCFG0];
    if (powered()) {
        const uint64_t t = now();   // (no time passes in here)
        const size_t thr = io & IOCFG0_FIFOP_THR_MASK;
        // A complete frame not yet started on, or the threshold reached, raises FIFOP.
        const size_t untouched = rx_frames_.size() - (rx_head_read_ > 0 && !rx_frames_.empty() ? 1 : 0);
        // SRXDEC running: both inactive, nothing may be read before it is decrypted (datasheet 21.4).
        const bool decrypting = sec_op_ == SecOp::RxDec;
        const bool fifo = !rxfifo_.empty() && !rx_overflow_ && !decrypting;
        const bool fifop = !decrypting &&
                           (rx_overflow_ || untouched > 0 || (thr > 0 && rxfifo_.size() >= thr && !rx_frames_.empty()));
        const bool sfd = locked_frame_ != 0 || fsm_ == Fsm::Tx;
        const bool cca = fsm_ == Fsm::Rx && cca_clear(t);
        cca_busy = fsm_ == Fsm::Rx && rssi_valid(t) && !cca;
        const uint16_t io1 = regs_[IOCFG1];
        level[size_t(Pin::Fifo)] = fifo != bool(io & IOCFG0_FIFO_POLARITY);
        level[size_t(Pin::Fifop)] = fifop != bool(io & IOCFG0_FIFOP_POLARITY);
        level[size_t(Pin::Sfd)] =
            mux_signal(uint8_t((io1 >> IOCFG1_SFDMUX_SHIFT) & 0x1F), sfd, t) != bool(io & IOCFG0_SFD_POLARITY);
        level[size_t(Pin::Cca)] = mux_signal(uint8_t(io1 & IOCFG1_CCAMUX_MASK), cca, t) != bool(io & IOCFG0_CCA_POLARITY);
    }
    if (medium_ && medium_->logging()) log_state(cca_busy);
    for (size_t i = 0; i < size_t(Pin::kCount); ++i) {
        if (level[i] == pins_[i]) continue;
        pins_[i] = level[i];
        if (env_.set_pin) env_.set_pin(Pin(i), level[i]);
    }
}

}  // namespace sim

namespace sim {

// The RF and CCA state for the radio event log, when it changed.
void Cc2420Model::log_state(bool cca_busy) {
    const bool on = rf_on();
    if (on != logged_rf_on_) {
        logged_rf_on_ = on;
        medium_->log(RadioEvent{now(), node_, on ? RadioEvent::RadioOn : RadioEvent::RadioOff});
    }
    if (cca_busy != logged_cca_busy_) {
        logged_cca_busy_ = cca_busy;
        medium_->log(RadioEvent{now(), node_, cca_busy ? RadioEvent::CcaBusy : RadioEvent::CcaClear});
    }
}

}  // namespace sim
