#include "radio/cc2420_model.hpp"

#include <algorithm>
#include <cmath>

#include "radio/medium.hpp"

// The SPI side of the CC2420 model: the access protocol with the status byte, the
// registers, the RAM and the FIFO registers, and the command strobes.

namespace sim {

using namespace cc2420;

namespace {
// FSMSTATE values (datasheet figure 25)
constexpr uint16_t kFsmIdle = 1, kFsmRxCalibrate = 2, kFsmRx = 6, kFsmTxCalibrate = 32, kFsmTx = 36, kFsmPowerDown = 0;
}  // namespace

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
            spi_ = (b & kRegRead) ? Spi::RxFifo : Spi::RxFifoWrite;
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
            if (sec_op_ == SecOp::TxWait) sec_try_txenc();   // STXENC waits for its plaintext
        }
        return status();
    case Spi::RxFifoWrite:   // the datasheet's way to decrypt a frame not received over RF
        if (osc_stable()) rx_fifo_write(b);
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
            cancel(kEvOscStable);
            schedule(t + kOscStartNs, kEvOscStable);
        }
        return;
    case SXOSCOFF:
        abort_rx();
        if (fsm_ == Fsm::Tx || fsm_ == Fsm::TxCalibrate) end_tx();
        osc_on_ = false;
        fsm_ = Fsm::PowerDown;
        cancel(kEvOscStable);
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
        sec_cancel_tx();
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
    case SACK:
    case SACKPEND:
        strobe_ack(s == SACKPEND);
        break;
    case SRXDEC:
    case STXENC:
    case SAES:
        sec_strobe(s);
        break;
    default:
        ++counters_.strobes_ignored;
        break;
    }
}

}  // namespace sim
