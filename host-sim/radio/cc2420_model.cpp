#include "radio/cc2420_model.hpp"

#include <algorithm>
#include <cmath>

#include "radio/medium.hpp"
#include "net/fcs.hpp"

namespace sim {

using namespace cc2420;

namespace {
constexpr uint64_t kUs = 1000;
constexpr uint64_t kTurnaroundNs = kTurnaroundUs * kUs;
constexpr uint64_t kByteNs = kByteUs * kUs;
// FSMSTATE values (datasheet figure 25)
constexpr uint16_t kFsmIdle = 1, kFsmRxCalibrate = 2, kFsmRx = 6, kFsmTxCalibrate = 32, kFsmTx = 36, kFsmPowerDown = 0;
}  // namespace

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

void Cc2420Model::set_resetn(bool high) {
    if (high == resetn_) return;
    resetn_ = high;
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

bool Cc2420Model::osc_stable() const { return osc_on_ && now() >= osc_on_at_ + kOscStartNs; }

bool Cc2420Model::rssi_valid() const { return fsm_ == Fsm::Rx && now() >= rx_on_at_ + kRssiValidUs * kUs; }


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
    return s;
}

bool Cc2420Model::cca_clear() {
    if (!rssi_valid() || !medium_) return false;
    const double thr = double(int8_t(regs_[RSSI] >> 8)) + kRssiOffset;
    const double e = energy_dbm();
    const int mode = (regs_[MDMCTRL0] >> 6) & 3;
    const bool below = e < thr;
    const bool receiving = locked_frame_ != 0;
    switch (mode) {
    case 1: return below;
    case 2: return !receiving;
    case 3: return below && !receiving;
    default: return true;   // reserved
    }
}

double Cc2420Model::energy_dbm() {
    const uint64_t t = now();
    const uint8_t ch = channel();
    if (energy_.version != medium_->version() || energy_.channel != ch || t < energy_.from || t >= energy_.until) {
        energy_.dbm = medium_->energy_dbm(node_, t, &energy_.until);
        energy_.version = medium_->version();
        energy_.channel = ch;
        energy_.from = t;
    }
    return energy_.dbm;
}

uint8_t Cc2420Model::spi_byte(uint8_t b) {
    ++counters_.spi_bytes;
    if (!powered() || csn_high_) return 0x00;   // MISO is high-Z: the board reads 0
    switch (spi_) {
    case Spi::Address: {
        const uint8_t st = status();
        if (b & kRamAccess) {
            spi_ram_ = uint16_t(b & 0x7F);
            spi_ = Spi::RamAddr2;
        } else if ((b & 0x3F) < 0x10) {
            strobe(uint8_t(b & 0x0F));   // a strobe; the next byte is a new address
        } else if ((b & 0x3F) == TXFIFO) {
            spi_ = (b & kRegRead) ? Spi::Ignore : Spi::TxFifo;
        } else if ((b & 0x3F) == RXFIFO) {
            spi_ = (b & kRegRead) ? Spi::RxFifo : Spi::Ignore;
        } else {
            spi_reg_ = uint8_t(b & 0x3F);
            spi_read_ = b & kRegRead;
            spi_ = Spi::RegHi;
        }
        return st;
    }
    case Spi::RegHi: {
        if (spi_read_) {
            spi_hi_ = uint8_t(read_reg(spi_reg_) & 0xFF);   // latch the low byte with the high one
            spi_ = Spi::RegLo;
            return uint8_t(read_reg(spi_reg_) >> 8);
        }
        spi_hi_ = b;
        spi_ = Spi::RegLo;
        return status();
    }
    case Spi::RegLo: {
        spi_ = Spi::Address;   // further bytes in this CSn frame are new addresses
        if (spi_read_) return spi_hi_;
        write_reg(spi_reg_, uint16_t((spi_hi_ << 8) | b));
        return status();
    }
    case Spi::RamAddr2:
        spi_ram_ = uint16_t(spi_ram_ | (uint16_t(b >> 6) << 7));
        spi_read_ = b & kRamRead;
        spi_ = Spi::RamData;
        return status();
    case Spi::RamData: {
        // The chip needs its crystal for RAM access.
        const uint16_t a = uint16_t(spi_ram_ % kRamSize);
        spi_ram_ = uint16_t(spi_ram_ + 1);
        if (!osc_stable()) return 0;
        const uint8_t old = ram_[a];
        if (!spi_read_) {
            ram_[a] = b;
        }
        return old;
    }
    case Spi::TxFifo:
        if (osc_stable()) {
            if (tx_count_ < kFifoSize) ram_[RAM_TXFIFO + tx_count_++] = b;
            else tx_underflow_ = true;   // the datasheet calls a TXFIFO overflow an underflow too
        }
        return status();
    case Spi::RxFifo:
        return osc_stable() ? rx_pop() : 0;
    case Spi::Ignore:
        return status();
    }
    return 0;
}

uint16_t Cc2420Model::read_reg(uint8_t a) {
    switch (a) {
    case RSSI: {
        uint8_t val = 0x80;   // -128: not valid
        if (rssi_valid() && medium_) {
            const double e =
                std::round(medium_->energy_dbm(node_, now()) + medium_->rssi_noise_db(node_, now()) - kRssiOffset);
            val = uint8_t(int8_t(std::clamp(e, -128.0, 127.0)));
        }
        return uint16_t((regs_[RSSI] & 0xFF00) | val);
    }
    case FSMSTATE:
        switch (fsm_) {
        case Fsm::Off:
        case Fsm::PowerDown: return kFsmPowerDown;
        case Fsm::Idle: return kFsmIdle;
        case Fsm::RxCalibrate: return kFsmRxCalibrate;
        case Fsm::Rx: return kFsmRx;
        case Fsm::TxCalibrate: return kFsmTxCalibrate;
        case Fsm::Tx: return kFsmTx;
        }
        return 0;
    default: return regs_[a & 0x3F];
    }
}

void Cc2420Model::write_reg(uint8_t a, uint16_t v) {
    switch (a) {
    case MANFIDL:
    case MANFIDH:
    case FSMSTATE: return;   // read only
    case MAIN:
        if (!(v & 0x8000)) {   // RESETn bit low: a software reset of everything but MAIN
            reset_chip();
            regs_[MAIN] = v;
            return;
        }
        break;
    default: break;
    }
    regs_[a & 0x3F] = v;
    if ((a & 0x3F) == FSCTRL) check_channel();
    update_pins();   // IOCFG0 polarity or threshold may have changed
}

void Cc2420Model::strobe(uint8_t s) {
    const uint64_t t = now();
    switch (s) {
    case SNOP: return;
    case SXOSCON:
        if (!osc_on_) {
            osc_on_ = true;
            osc_on_at_ = t;
            if (fsm_ == Fsm::PowerDown) fsm_ = Fsm::Idle;
        }
        return;
    case SXOSCOFF:
        abort_rx();
        if (fsm_ == Fsm::Tx || fsm_ == Fsm::TxCalibrate) end_tx();
        osc_on_ = false;
        fsm_ = Fsm::PowerDown;
        cancel(kEvRxOn);
        cancel(kEvRssiValid);
        update_pins();
        return;
    case SFLUSHRX:
        flush_rx();
        return;
    case SFLUSHTX:
        tx_count_ = 0;
        tx_underflow_ = false;
        return;
    default: break;
    }
    if (!osc_stable()) {
        ++counters_.strobes_ignored;
        return;
    }
    switch (s) {
    case SRXON:
        if (fsm_ == Fsm::Tx || fsm_ == Fsm::TxCalibrate) end_tx();
        start_rx(t);
        break;
    case STXON:
        if (fsm_ != Fsm::Tx && fsm_ != Fsm::TxCalibrate) start_tx();
        break;
    case STXONCCA:
        if (fsm_ == Fsm::Rx && cca_clear()) start_tx();
        break;
    case SRFOFF:
        abort_rx();
        if (fsm_ == Fsm::Tx || fsm_ == Fsm::TxCalibrate) end_tx();
        fsm_ = Fsm::Idle;
        cancel(kEvRxOn);
        cancel(kEvRssiValid);
        update_pins();
        break;
    case STXCAL:
        break;
    default:
        ++counters_.strobes_ignored;   // SACK/SACKPEND/security strobes are not modelled
        break;
    }
}

void Cc2420Model::start_rx(uint64_t t) {
    abort_rx();
    fsm_ = Fsm::RxCalibrate;
    rx_on_at_ = t + kTurnaroundNs;   // 12 symbols of calibration
    cancel(kEvRxOn);
    cancel(kEvRssiValid);
    schedule(rx_on_at_, kEvRxOn);
    schedule(rx_on_at_ + kRssiValidUs * kUs, kEvRssiValid);
    update_pins();
}

void Cc2420Model::start_tx() {
    abort_rx();
    cancel(kEvRxOn);
    cancel(kEvRssiValid);
    fsm_ = Fsm::TxCalibrate;
    const uint64_t air_start = now() + kTurnaroundNs;
    const bool autocrc = regs_[MDMCTRL0] & MDMCTRL0_AUTOCRC;
    const uint8_t len = uint8_t(ram_[RAM_TXFIFO] & 0x7F);
    std::vector<uint8_t> mpdu;
    const size_t needed = size_t(1 + len - (autocrc && len >= 2 ? 2 : 0));
    if (tx_count_ < needed || len < 2) {
        // Underflow: the chip sends what it has and flags it; receivers get a broken frame.
        tx_underflow_ = true;
        ++counters_.tx_underflow;
    }
    for (uint8_t i = 0; i < len; ++i) mpdu.push_back(ram_[RAM_TXFIFO + 1 + i]);
    if (autocrc && len >= 2) {
        const uint16_t c = net::fcs16(mpdu.data(), len - 2);
        mpdu[len - 2] = uint8_t(c);
        mpdu[len - 1] = uint8_t(c >> 8);
    }
    ++counters_.tx_frames;
    tx_end_ = air_start + (kSyncHeaderBytes + 1 + uint64_t(len)) * kByteNs;
    tx_frame_ = medium_ ? medium_->transmit(node_, air_start, std::move(mpdu), tx_power_dbm(), channel()) : 0;
    schedule(air_start + kSyncHeaderBytes * kByteNs, kEvTxSfd);
    schedule(tx_end_, kEvTxEnd);
    update_pins();
}

void Cc2420Model::end_tx() {
    cancel(kEvTxSfd);
    cancel(kEvTxEnd);
    if (fsm_ == Fsm::TxCalibrate || fsm_ == Fsm::Tx) {
        if (medium_ && tx_frame_ && now() < tx_end_) medium_->truncate(tx_frame_, now());
    }
    tx_frame_ = 0;
    fsm_ = Fsm::Idle;
}

void Cc2420Model::abort_rx() {
    if (locked_frame_) locked_frame_ = 0;
}

void Cc2420Model::flush_rx() {
    rxfifo_.clear();
    rx_frames_.clear();
    rx_head_read_ = 0;
    rx_overflow_ = false;
    update_pins();
}

void Cc2420Model::post_air_event(uint64_t at_ns, int kind, uint64_t frame) { schedule(at_ns, kind, frame); }

void Cc2420Model::schedule(uint64_t at, int kind, uint64_t frame) {
    events_.emplace(at, Event{kind, frame});
    arm_wake();
}

void Cc2420Model::cancel(int kind) {
    for (auto it = events_.begin(); it != events_.end();)
        it = it->second.kind == kind ? events_.erase(it) : std::next(it);
    arm_wake();
}

void Cc2420Model::arm_wake() {
    const uint64_t next = events_.empty() ? UINT64_MAX : events_.begin()->first;
    if (next == wake_requested_) return;
    wake_requested_ = next;
    if (next != UINT64_MAX && env_.wake_at) env_.wake_at(next);
}

void Cc2420Model::service() {
    const uint64_t t = now();
    wake_requested_ = UINT64_MAX;
    while (!events_.empty() && events_.begin()->first <= t) {
        const auto it = events_.begin();
        const Event e = it->second;
        const uint64_t at = it->first;
        events_.erase(it);
        handle(e, at);
    }
    arm_wake();
}

void Cc2420Model::handle(const Event& e, uint64_t t) {
    switch (e.kind) {
    case kEvRxOn:
        if (fsm_ == Fsm::RxCalibrate) fsm_ = Fsm::Rx;
        break;
    case kEvRssiValid: break;   // CCA becomes valid: update_pins below
    case kEvTxSfd:
        fsm_ = Fsm::Tx;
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
        if (locked_frame_ == e.frame) rx_frame_end(e.frame);
        break;
    default: break;
    }
    update_pins();
}

bool Cc2420Model::address_ok(const std::vector<uint8_t>& m) const {
    // Datasheet 18.1 "Address recognition", for the frame types it lets through.
    if (m.size() < 5) return false;
    const uint16_t fc = uint16_t(m[0] | (m[1] << 8));
    const int type = fc & 7, dst_mode = (fc >> 10) & 3, src_mode = (fc >> 14) & 3;
    const bool intra = fc & (1u << 6);
    if (type == 2) return m.size() == 5;   // ACK
    if (type > 3) return false;            // reserved types are rejected
    const uint16_t pan = ram16(RAM_PANID), shortadr = ram16(RAM_SHORTADR);
    size_t p = 3;
    if (dst_mode == 1) return false;
    if (dst_mode >= 2) {
        if (m.size() < p + 2) return false;
        const uint16_t dpan = uint16_t(m[p] | (m[p + 1] << 8));
        p += 2;
        if (dpan != 0xFFFF && dpan != pan) return false;
        if (dst_mode == 2) {
            if (m.size() < p + 2) return false;
            const uint16_t d = uint16_t(m[p] | (m[p + 1] << 8));
            if (d != 0xFFFF && d != shortadr) return false;
            p += 2;
        } else {
            if (m.size() < p + 8) return false;
            if (!std::equal(m.begin() + long(p), m.begin() + long(p + 8), ram_ + RAM_IEEEADR)) return false;
            p += 8;
        }
    }
    if (src_mode == 1) return false;
    if (type == 0) {   // beacon: source PAN must match, unless ours is 0xFFFF
        if (src_mode < 2 || m.size() < p + 2) return false;
        const uint16_t span = uint16_t(m[p] | (m[p + 1] << 8));
        return pan == 0xFFFF || span == pan || (regs_[IOCFG0] & IOCFG0_BCN_ACCEPT);
    }
    if (dst_mode == 0) {   // no destination: only a PAN coordinator takes it; we are none
        (void)intra;
        return false;
    }
    return true;
}

void Cc2420Model::rx_frame_end(uint64_t frame) {
    locked_frame_ = 0;
    const Medium::Reception r = medium_->finish(frame, node_);
    if (!r.ok) return;   // lost in a collision: the demodulator gave up
    const std::vector<uint8_t>* src = medium_->frame_bytes(frame);
    if (!src || src->empty()) return;
    std::vector<uint8_t> m = *src;
    if (r.bit_errors) m[m.size() / 2] ^= 0x10;   // one flipped bit: the FCS check catches it
    const bool crc_ok = m.size() >= 2 && net::fcs_ok(m.data(), m.size());
    if ((regs_[MDMCTRL0] & MDMCTRL0_ADR_DECODE) && !address_ok(m)) {
        ++counters_.rx_address_rejected;
        return;
    }
    if (regs_[MDMCTRL0] & MDMCTRL0_AUTOCRC && m.size() >= 2) {
        const double corr = std::clamp(50.0 + r.sinr_db * 3.0, 50.0, 110.0);   // correlation grows with SINR
        m[m.size() - 2] = uint8_t(int8_t(std::clamp(std::round(r.rssi_dbm - kRssiOffset), -128.0, 127.0)));
        m[m.size() - 1] = uint8_t((crc_ok ? kFooterCrcOk : 0) | (uint8_t(corr) & 0x7F));
    }
    if (crc_ok) ++counters_.rx_ok;
    else ++counters_.rx_crc_bad;
    std::vector<uint8_t> bytes;
    bytes.push_back(uint8_t(m.size()));
    bytes.insert(bytes.end(), m.begin(), m.end());
    rx_push(bytes);
}

void Cc2420Model::rx_push(const std::vector<uint8_t>& bytes) {
    if (rx_overflow_) return;
    if (rxfifo_.size() + bytes.size() > kFifoSize) {
        // Overflow: what fits is written, then the chip stops receiving until SFLUSHRX.
        while (rxfifo_.size() < kFifoSize) rxfifo_.push_back(bytes[rxfifo_.size() % bytes.size()]);
        rx_overflow_ = true;
        ++counters_.rx_overflow;
        return;
    }
    rxfifo_.insert(rxfifo_.end(), bytes.begin(), bytes.end());
    rx_frames_.push_back(bytes.size());
}

uint8_t Cc2420Model::rx_pop() {
    if (rxfifo_.empty()) return 0;
    const uint8_t b = rxfifo_.front();
    rxfifo_.pop_front();
    if (!rx_frames_.empty()) {
        if (++rx_head_read_ >= rx_frames_.front()) {
            rx_frames_.pop_front();
            rx_head_read_ = 0;
        }
    }
    update_pins();
    return b;
}

void Cc2420Model::update_pins() {
    bool level[size_t(Pin::kCount)] = {};
    const uint16_t io = regs_[IOCFG0];
    if (powered()) {
        const size_t thr = io & IOCFG0_FIFOP_THR_MASK;
        // A complete frame not yet started on, or the threshold reached, raises FIFOP.
        const size_t untouched = rx_frames_.size() - (rx_head_read_ > 0 && !rx_frames_.empty() ? 1 : 0);
        const bool fifo = !rxfifo_.empty() && !rx_overflow_;
        const bool fifop = rx_overflow_ || untouched > 0 || (thr > 0 && rxfifo_.size() >= thr && !rx_frames_.empty());
        const bool sfd = locked_frame_ != 0 || fsm_ == Fsm::Tx;
        const bool cca = fsm_ == Fsm::Rx && cca_clear();
        level[size_t(Pin::Fifo)] = fifo != bool(io & IOCFG0_FIFO_POLARITY);
        level[size_t(Pin::Fifop)] = fifop != bool(io & IOCFG0_FIFOP_POLARITY);
        level[size_t(Pin::Sfd)] = sfd != bool(io & IOCFG0_SFD_POLARITY);
        level[size_t(Pin::Cca)] = cca != bool(io & IOCFG0_CCA_POLARITY);
    }
    for (size_t i = 0; i < size_t(Pin::kCount); ++i) {
        if (level[i] == pins_[i]) continue;
        pins_[i] = level[i];
        if (env_.set_pin) env_.set_pin(Pin(i), level[i]);
    }
}

}  // namespace sim
