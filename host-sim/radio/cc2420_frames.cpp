#include "radio/cc2420_model.hpp"

#include <algorithm>
#include <cmath>

#include "net/fcs.hpp"
#include "radio/cc2420_timing.hpp"
#include "radio/medium.hpp"

// The frame path of the CC2420 model: RX on and off, TX from the TX FIFO onto the medium
// (AUTOCRC), and a received frame's way into the RX FIFO (address recognition, the RSSI
// and CRC_OK|correlation footer, overflow).

namespace sim {

using namespace cc2420;
using namespace cc2420_timing;

void Cc2420Model::start_rx(uint64_t t) {
    abort_rx();
    fsm_ = Fsm::RxCalibrate;
    cca_energy_busy_ = false;   // the RSSI is measured afresh
    rx_on_at_ = t + kTurnaroundNs;   // 12 symbols of calibration
    cancel(kEvRxOn);
    cancel(kEvRssiValid);
    schedule(rx_on_at_, kEvRxOn);
    schedule(rx_on_at_ + kRssiValidUs * kUs, kEvRssiValid);
    update_pins();
}

void Cc2420Model::start_tx() {
    abort_rx();
    last_rx_ackable_ = false;
    if (regs_[SECCTRL0] & SECCTRL0_SEC_MODE_MASK) sec_inline_tx();   // in-line security, in place
    const bool autocrc = regs_[MDMCTRL0] & MDMCTRL0_AUTOCRC;
    const uint8_t len = uint8_t(ram_[RAM_TXFIFO] & 0x7F);
    std::vector<uint8_t> mpdu;
    const size_t needed = size_t(1 + len - (autocrc && len >= 2 ? 2 : 0));
    size_t sent = size_t(1 + len);   // length byte and MPDU
    if (tx_count_ < needed || len < 2) {
        // Underflow: the TX FIFO runs dry; the chip stops sending there and flags
        // TX_UNDERFLOW until SFLUSHTX. Receivers get an unreceivable, cut frame.
        tx_underflow_ = true;
        ++counters_.tx_underflow;
        sent = std::max<size_t>(tx_count_, 1);
    }
    for (uint8_t i = 0; i < len; ++i) mpdu.push_back(ram_[RAM_TXFIFO + 1 + i]);
    if (autocrc && len >= 2) {   // without AUTOCRC the FCS bytes go out as loaded
        const uint16_t c = net::fcs16(mpdu.data(), len - 2);
        mpdu[len - 2] = uint8_t(c);
        mpdu[len - 1] = uint8_t(c >> 8);
    }
    ++counters_.tx_frames;
    go_on_air(std::move(mpdu), now() + kTurnaroundNs, sent);
}

void Cc2420Model::go_on_air(std::vector<uint8_t> mpdu, uint64_t air_start, size_t sent_bytes) {
    cancel(kEvRxOn);
    cancel(kEvRssiValid);
    fsm_ = Fsm::TxCalibrate;
    const size_t full = 1 + mpdu.size();
    tx_end_ = air_start + (kSyncHeaderBytes + uint64_t(std::min(sent_bytes, full))) * kByteNs;
    tx_frame_ = medium_ ? medium_->transmit(node_, air_start, std::move(mpdu), tx_power_dbm(), channel()) : 0;
    if (medium_ && tx_frame_ && sent_bytes < full) medium_->truncate(tx_frame_, tx_end_);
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
    rx_head_popped_.clear();
    ++rx_head_gen_;
    rx_write_left_ = rx_write_size_ = 0;
    rx_ram_pos_ = 0;
    rx_overflow_ = false;
    update_pins();
}

// The frame-type rules of address recognition: ACK frames (no address fields) pass, reserved
// types only with MDMCTRL0.RESERVED_FRAME_MODE and then without further checks (*done).
bool Cc2420Model::frame_type_ok(const std::vector<uint8_t>& m, bool* done) const {
    *done = true;
    if (m.size() < 3) return false;
    const int type = m[0] & 7;
    if (type == 2) return m.size() == 5;   // ACK: FCF, DSN, FCS
    if (type > 3) return regs_[MDMCTRL0] & MDMCTRL0_RESERVED_FRAME_MODE;
    *done = false;
    return m.size() >= 5;
}

bool Cc2420Model::address_ok(const std::vector<uint8_t>& m) const {
    // Datasheet 18 "Address recognition" (IEEE 802.15.4-2003 7.5.6.2).
    bool done = false;
    const bool type_ok = frame_type_ok(m, &done);
    if (done) return type_ok;
    const uint16_t fc = uint16_t(m[0] | (m[1] << 8));
    const int type = fc & 7, dst_mode = (fc >> 10) & 3, src_mode = (fc >> 14) & 3;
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
    if (dst_mode == 0) {   // only source fields: a PAN coordinator takes it from its own PAN
        if (!(regs_[MDMCTRL0] & MDMCTRL0_PAN_COORDINATOR) || src_mode < 2 || m.size() < p + 2) return false;
        return uint16_t(m[p] | (m[p + 1] << 8)) == pan;
    }
    return true;
}

void Cc2420Model::rx_frame_end(uint64_t frame, uint64_t t) {
    locked_frame_ = 0;
    const bool manual_ack = manual_ack_;   // SACK/SACKPEND strobed during this frame
    manual_ack_ = false;
    last_rx_ackable_ = false;
    const Medium::Reception r = medium_->finish(frame, node_);
    if (!r.ok) return;   // lost in a collision: the demodulator gave up
    const std::vector<uint8_t>* src = medium_->frame_bytes(frame);
    if (!src || src->empty()) return;
    std::vector<uint8_t>& m = rx_frame_;   // (kept: no allocation per frame heard)
    m.assign(src->begin(), src->end());
    if (r.bit_errors) m[m.size() / 2] ^= 0x10;   // one flipped bit: the FCS check catches it
    // The frame as sent: its FCS checked once for every receiver (the medium keeps the result).
    const bool crc_ok = m.size() >= 2 && (r.bit_errors ? net::fcs_ok(m.data(), m.size()) : medium_->fcs_ok(frame));
    if ((regs_[MDMCTRL0] & MDMCTRL0_ADR_DECODE) && !address_ok(m)) {
        ++counters_.rx_address_rejected;
        return;
    }
    if (regs_[MDMCTRL0] & MDMCTRL0_AUTOCRC && m.size() >= 2) {
        const double corr = Medium::correlation(r.sinr_db);   // correlation grows with SINR
        m[m.size() - 2] = uint8_t(int8_t(std::clamp(std::round(r.rssi_dbm - kRssiOffset), -128.0, 127.0)));
        m[m.size() - 1] = uint8_t((crc_ok ? kFooterCrcOk : 0) | (uint8_t(corr) & 0x7F));
    }
    if (crc_ok) ++counters_.rx_ok;
    else ++counters_.rx_crc_bad;
    std::vector<uint8_t>& bytes = rx_bytes_;
    bytes.assign(1, uint8_t(m.size()));
    bytes.insert(bytes.end(), m.begin(), m.end());
    rx_push(bytes);
    if (rx_overflow_) return;   // the chip no longer receives: nothing to acknowledge
    ack_after_rx(*src, crc_ok, manual_ack, t);
}

void Cc2420Model::rx_push(const std::vector<uint8_t>& bytes) {
    if (rx_overflow_) return;
    if (rxfifo_.size() + bytes.size() > kFifoSize) {
        // Overflow: what fits is written, then the chip stops receiving until SFLUSHRX.
        while (rxfifo_.size() < kFifoSize) rx_store(bytes[rxfifo_.size() % bytes.size()]);
        rx_overflow_ = true;
        ++counters_.rx_overflow;
        return;
    }
    for (uint8_t b : bytes) rx_store(b);
    rx_frames_.push_back(bytes.size());
}

uint8_t Cc2420Model::rx_pop() {
    if (rxfifo_.empty()) return 0;
    const uint8_t b = rxfifo_.front();
    rxfifo_.pop_front();
    if (!rx_frames_.empty()) {
        rx_head_popped_.push_back(b);
        if (++rx_head_read_ >= rx_frames_.front()) {
            rx_frames_.pop_front();
            rx_head_read_ = 0;
            rx_head_popped_.clear();
            ++rx_head_gen_;
        }
    }
    update_pins();
    return b;
}

// A frame written into the RX FIFO over SPI: the first byte is its length; the frame counts
// as received (FIFOP, SRXDEC) once that many bytes followed. Nothing is written past 128 bytes.
void Cc2420Model::rx_fifo_write(uint8_t b) {
    if (rx_overflow_ || rxfifo_.size() >= kFifoSize) return;
    rx_store(b);
    if (rx_write_left_ == 0) {
        rx_write_left_ = b & 0x7F;
        rx_write_size_ = 1;
    } else {
        ++rx_write_size_;
        --rx_write_left_;
    }
    if (rx_write_left_ == 0) rx_frames_.push_back(rx_write_size_);
    update_pins();
}

}  // namespace sim
