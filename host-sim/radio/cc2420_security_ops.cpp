#include <algorithm>

#include "radio/cc2420_model.hpp"
#include "radio/cc2420_security.hpp"

// The CC2420 model's security engine (datasheet 21): the strobes SAES, STXENC and SRXDEC,
// in-line TX security at STXON / STXONCCA, ENC_BUSY for the operation's time, and where the
// results land. The arithmetic is cc2420_security.cpp's.
//
// Choices where the datasheet is silent (docs/radio.md "Security engine"):
// - a result is applied when ENC_BUSY ends (SAES: SABUF; STXENC: TX FIFO; SRXDEC: the unread
//   bytes of the first RX FIFO frame); in-line TX security applies at once, before the air;
// - STXON while STXENC runs sends STXENC's result, without a second pass; in-line TX security
//   while SAES or SRXDEC runs still takes place, and ENC_BUSY lasts for both;
// - STXENC before the frame is loaded waits (ENC_BUSY) until the plaintext is in; SFLUSHTX
//   drops it; SRXDEC without a complete frame in the RX FIFO is ignored;
// - a frame too short for its clear part and MIC is left as it is (SRXDEC reports a MIC
//   failure in its last byte before the footer).

namespace sim {

using namespace cc2420;
namespace sec = cc2420_sec;

namespace {

// 16 bytes of chip RAM (little endian) in the standard's order.
void read_reversed(const uint8_t* ram, uint16_t base, uint8_t out[16]) {
    for (int i = 0; i < 16; ++i) out[i] = ram[base + 15 - i];
}

sec::Setup setup_from(const uint16_t* regs, const uint8_t* ram, bool tx) {
    sec::Setup s;
    const uint16_t c0 = regs[SECCTRL0], c1 = regs[SECCTRL1];
    s.mode = sec::Mode(c0 & SECCTRL0_SEC_MODE_MASK);
    s.mic_len = uint8_t(2 * ((c0 >> SECCTRL0_SEC_M_SHIFT) & 7) + 2);
    s.cbc_head = c0 & SECCTRL0_SEC_CBC_HEAD;
    const bool key1 = c0 & (tx ? SECCTRL0_SEC_TXKEYSEL : SECCTRL0_SEC_RXKEYSEL);
    read_reversed(ram, key1 ? RAM_KEY1 : RAM_KEY0, s.key);
    read_reversed(ram, tx ? RAM_TXNONCE : RAM_RXNONCE, s.nonce);
    s.clear_len = uint8_t(tx ? (c1 >> SECCTRL1_SEC_TXL_SHIFT) & 0x7F : c1 & SECCTRL1_SEC_RXL_MASK);
    return s;
}

}  // namespace

void Cc2420Model::sec_reset() {
    sec_op_ = SecOp::None;
    sec_busy_until_ = 0;
    sec_result_.clear();
}

std::vector<uint8_t> Cc2420Model::tx_frame_bytes() const {
    const size_t n = std::min<size_t>(1 + (ram_[RAM_TXFIFO] & 0x7F), kFifoSize);
    return std::vector<uint8_t>(ram_ + RAM_TXFIFO, ram_ + RAM_TXFIFO + n);
}

// The first frame of the RX FIFO whole, the bytes already read included.
std::vector<uint8_t> Cc2420Model::rx_head_frame() const {
    std::vector<uint8_t> f(rx_head_popped_);
    const size_t size = rx_frames_.front();
    for (size_t i = f.size(); i < size; ++i) f.push_back(rxfifo_[i - rx_head_read_]);
    return f;
}

void Cc2420Model::sec_strobe(uint8_t s) {
    if (sec_busy() || sec_op_ != SecOp::None) {   // datasheet 21: ignored, the running one completes
        ++counters_.strobes_ignored;
        return;
    }
    const uint64_t t = now();
    switch (s) {
    case SAES: {
        uint8_t key[16], out[16];
        read_reversed(ram_, (regs_[SECCTRL0] & SECCTRL0_SEC_SAKEYSEL) ? RAM_KEY1 : RAM_KEY0, key);
        sec::aes128_encrypt(key, ram_ + RAM_SABUF, out);
        sec_result_.assign(out, out + 16);
        sec_op_ = SecOp::Saes;
        sec_busy_until_ = t + sec::saes_ns();
        break;
    }
    case STXENC:
        sec_op_ = SecOp::TxWait;
        sec_try_txenc();
        return;
    case SRXDEC: {
        if (rx_frames_.empty()) {   // no complete frame to work on
            ++counters_.strobes_ignored;
            return;
        }
        const sec::Setup st = setup_from(regs_, ram_, false);
        sec_result_ = rx_head_frame();
        sec_busy_until_ = t + sec::inline_ns(st, sec_result_);
        if (!sec::unprotect(st, sec_result_) && st.mode != sec::Mode::Ctr && st.mode != sec::Mode::Off)
            ++counters_.sec_mic_failed;
        sec_rx_gen_ = rx_head_gen_;
        sec_op_ = SecOp::RxDec;
        update_pins();   // FIFO and FIFOP go inactive
        break;
    }
    default: return;
    }
    ++counters_.sec_ops;
    schedule(sec_busy_until_, kEvSecDone);
}

void Cc2420Model::sec_try_txenc() {
    const sec::Setup st = setup_from(regs_, ram_, true);
    std::vector<uint8_t> f = tx_frame_bytes();
    const sec::Layout l = sec::layout(st, f);
    if (tx_count_ == 0 || (l.fits && tx_count_ < l.body_end)) {   // the plaintext is not all in yet
        sec_busy_until_ = UINT64_MAX;
        return;
    }
    sec_busy_until_ = now() + sec::inline_ns(st, f);
    sec_result_.clear();   // what goes back into the FIFO: up to the FCS (nothing if it does not fit)
    if (sec::protect(st, f)) sec_result_.assign(f.begin(), f.begin() + long(l.fcs_begin));
    sec_op_ = SecOp::TxEnc;
    ++counters_.sec_ops;
    schedule(sec_busy_until_, kEvSecDone);
}

void Cc2420Model::sec_cancel_tx() {
    if (sec_op_ != SecOp::TxWait && sec_op_ != SecOp::TxEnc) return;
    cancel(kEvSecDone);
    sec_reset();
}

void Cc2420Model::sec_inline_tx() {
    if (sec_op_ == SecOp::TxEnc) {   // STXENC is still running: its result goes out
        cancel(kEvSecDone);
        sec_done();
        return;
    }
    if (sec_op_ == SecOp::TxWait) sec_reset();   // superseded by the in-line operation
    const sec::Setup st = setup_from(regs_, ram_, true);
    std::vector<uint8_t> f = tx_frame_bytes();
    const sec::Layout l = sec::layout(st, f);
    if (l.fits && tx_count_ < l.body_end) {   // an underflow: cut on air, but not in plaintext
        sec::encrypt_loaded(st, f, tx_count_);
        std::copy(f.begin(), f.begin() + long(tx_count_), ram_ + RAM_TXFIFO);
    } else if (sec::protect(st, f)) {
        std::copy(f.begin(), f.begin() + long(l.fcs_begin), ram_ + RAM_TXFIFO);
        tx_count_ = uint8_t(std::max<size_t>(tx_count_, l.fcs_begin));   // the MIC is in the FIFO now
    }
    sec_busy_until_ = std::max(sec_busy_until_, now()) + sec::inline_ns(st, f);
    ++counters_.sec_ops;
}

void Cc2420Model::sec_done() {
    const SecOp op = sec_op_;
    sec_op_ = SecOp::None;
    switch (op) {
    case SecOp::Saes: std::copy(sec_result_.begin(), sec_result_.end(), ram_ + RAM_SABUF); break;
    case SecOp::TxEnc:
        std::copy(sec_result_.begin(), sec_result_.end(), ram_ + RAM_TXFIFO);
        tx_count_ = uint8_t(std::max<size_t>(tx_count_, sec_result_.size()));   // the MIC is in
        break;
    case SecOp::RxDec:
        // Only the unread bytes of the same frame take the result; a flushed frame takes none.
        if (sec_rx_gen_ == rx_head_gen_ && !rx_frames_.empty()) {
            const size_t at = size_t(rx_ram_pos_) + size_t(128) * 2 - rxfifo_.size() - rx_head_read_;   // the frame in RAM
            for (size_t i = 0; i < sec_result_.size(); ++i) ram_[rx_ram_at(at + i)] = sec_result_[i];
            for (size_t i = rx_head_read_; i < sec_result_.size() && i - rx_head_read_ < rxfifo_.size(); ++i)
                rxfifo_[i - rx_head_read_] = sec_result_[i];
        }
        break;
    case SecOp::None:
    case SecOp::TxWait: break;
    }
    sec_result_.clear();
    update_pins();
}

}  // namespace sim
