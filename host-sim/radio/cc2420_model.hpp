#pragma once
// A CC2420 device model (Chipcon/TI CC2420 datasheet SWRS041): the SPI
// protocol with the status byte, the registers with their reset values,
// MANFID, command strobes, the 368-byte RAM with TX/RX FIFOs and addresses,
// address recognition with its frame-type rules (RESERVED_FRAME_MODE,
// PAN_COORDINATOR), AUTOCRC (FCS on TX; RSSI and CRC_OK|correlation in its
// place on RX), acknowledge frames (AUTOACK, SACK, SACKPEND: sent 12 symbols
// after the acknowledged frame), the FIFO/FIFOP/SFD/CCA pins (thresholds and
// polarities from IOCFG0, the CCA/SFD multiplexers of IOCFG1), CCA per
// MDMCTRL0.CCA_MODE with threshold and hysteresis, RX overflow, TX underflow,
// and the state machine with the chip's timing: oscillator start 860 us,
// 12-symbol RX/TX calibration, 32 us per byte, SFD after preamble and SFD byte.
// The security engine (SAES, STXENC, SRXDEC, in-line TX security at STXON/STXONCCA; CTR,
// CBC-MAC, CCM; ENC_BUSY) is in cc2420_security_ops.cpp, its arithmetic in cc2420_security.hpp.
//
// Independent of simavr: the binding (cc2420_avr.cpp for simavr nodes, a
// host-HAL test harness) feeds MCU pin levels and SPI bytes in, drives the
// model's output pins from set_pin, and calls service() at the times asked for
// with wake_at. The radio medium (medium.hpp) carries frames between models.
//
// It accepts what the public MicaZ stacks do, not only our driver: bytes after
// a register access in the same CSn frame are new address bytes (an extra 0x00
// is an SNOP), the RX FIFO read position persists across CSn frames, and the
// TX FIFO may be loaded in several CSn frames.
// Simplification: a received frame enters the RX FIFO whole at its last byte
// (the FIFO pin rises then, not after the first byte), which is what FIFOP-
// driven drivers (threshold 127) see anyway.
//
// The definitions: cc2420_model.cpp (power, status, CCA, pins, events), cc2420_spi.cpp
// (SPI, registers, RAM, strobes), cc2420_frames.cpp (TX, RX, address recognition),
// cc2420_ack.cpp (acknowledge frames).
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "drivers/cc2420_definitions.hpp"

namespace sim {

class Medium;

struct Cc2420Counters {
    uint64_t tx_frames = 0, tx_underflow = 0, rx_locked = 0, rx_ok = 0, rx_crc_bad = 0, rx_address_rejected = 0,
             rx_overflow = 0, spi_bytes = 0, strobes_ignored = 0, acks_sent = 0;
    uint64_t sec_ops = 0, sec_mic_failed = 0;   // security operations run; SRXDEC MIC checks failed
};

class Cc2420Model {
public:
    enum class Pin : uint8_t { Fifo = 0, Fifop, Sfd, Cca, kCount };
    static constexpr uint64_t kOscStartNs = 860000;   // datasheet: 860 us typical

    struct Env {
        std::function<uint64_t()> now_ns;
        std::function<void(uint64_t at_ns)> wake_at;   // call service() then (replaces the previous request)
        std::function<void(Pin, bool level)> set_pin;
    };

    explicit Cc2420Model(Env env);

    // MCU side
    void set_vreg_en(bool on);
    void set_resetn(bool high);
    void set_csn(bool high);
    // The supply (a power fault): off, what is on air stops and the chip is off whatever its pins
    // say; on, it starts as at power-up if VREG_EN and RESETn are high (else when they go high).
    void power_off();
    void power_on();
    // The MCU was reset (its timers with it: the binding's wake-up is gone) while the chip ran
    // on: ask for the next event's wake-up again.
    void rearm() {
        wake_requested_ = UINT64_MAX;
        arm_wake();
    }
    uint8_t spi_byte(uint8_t mosi);   // returns the byte on MISO for this one
    void service();                   // runs the events due now

    // Medium side
    void attach(Medium* medium, int node) {
        medium_ = medium;
        node_ = node;
    }
    void post_air_event(uint64_t at_ns, int kind, uint64_t frame_id);   // kind: Medium::AirEvent
    uint8_t channel() const;
    bool listening(uint64_t now) const { return now >= listening_from(); }   // RX on and calibrated: can lock on a frame
    // While the state stays: listening from this time on (UINT64_MAX: not at all).
    uint64_t listening_from() const { return powered() && fsm_ == Fsm::Rx ? rx_on_at_ : UINT64_MAX; }
    double tx_power_dbm() const;

    // Inspection (tests, summary)
    uint16_t reg(uint8_t a) const { return regs_[a & 0x3F]; }
    uint8_t ram(uint16_t a) const { return ram_[a % cc2420::kRamSize]; }
    size_t rx_fifo_bytes() const { return rxfifo_.size(); }
    const Cc2420Counters& counters() const { return counters_; }
    bool pin(Pin p) const { return pins_[size_t(p)]; }
    bool powered() const { return supply_ && vreg_ && resetn_; }
    // RF on: receiving, calibrating or transmitting (not idle or powered down).
    bool rf_on() const { return powered() && fsm_ != Fsm::Off && fsm_ != Fsm::PowerDown && fsm_ != Fsm::Idle; }

private:
    enum class Fsm : uint8_t { Off, PowerDown, Idle, RxCalibrate, Rx, TxCalibrate, Tx };
    enum EventKind : int { kEvRxOn = 100, kEvRssiValid, kEvTxSfd, kEvTxEnd, kEvOscStable, kEvSecDone };
    struct Event {
        int kind;
        uint64_t frame;
    };

    uint64_t now() const { return env_.now_ns(); }
    void reset_chip();
    void clear_events();            // drops every pending event, the medium's included
    void check_channel();           // tells the medium when channel() changed
    uint8_t channel_told_ = 0;
    void schedule(uint64_t at, int kind, uint64_t frame = 0);
    void cancel(int kind);
    void arm_wake();
    void handle(const Event& e, uint64_t t);
    void strobe(uint8_t s);
    void write_reg(uint8_t a, uint16_t v);
    uint16_t read_reg(uint8_t a);
    uint8_t status();
    // (The forms with t: at time t, now() asked once by a caller that asks several.)
    bool osc_stable() const { return osc_stable(now()); }
    bool osc_stable(uint64_t t) const;
    bool rssi_valid() const { return rssi_valid(now()); }
    bool rssi_valid(uint64_t t) const;
    bool cca_clear() { return cca_clear(now()); }
    bool cca_clear(uint64_t t);
    double energy_dbm(uint64_t t);   // the medium's energy at this node at t, cached while it cannot change
    void start_rx(uint64_t at);
    void start_tx();
    void go_on_air(std::vector<uint8_t> mpdu, uint64_t air_start, size_t sent_bytes);   // TX calibrate, then air
    void end_tx();
    void abort_rx();
    void rx_frame_end(uint64_t frame, uint64_t t);
    bool address_ok(const std::vector<uint8_t>& mpdu) const;
    bool frame_type_ok(const std::vector<uint8_t>& mpdu, bool* done) const;
    // Acknowledge frames (cc2420_ack.cpp)
    void ack_after_rx(const std::vector<uint8_t>& mpdu, bool crc_ok, bool manual, uint64_t t);
    void strobe_ack(bool pending);
    void send_ack(uint8_t dsn, uint64_t air_start);
    bool mux_signal(uint8_t select, bool normal, uint64_t t) const;
    void rx_push(const std::vector<uint8_t>& bytes);
    uint8_t rx_pop();
    void flush_rx();
    void update_pins();
    void log_state(bool cca_busy);   // to the medium's radio event log
    bool logged_rf_on_ = false, logged_cca_busy_ = false;
    uint16_t ram16(uint16_t a) const { return uint16_t(ram_[a] | (ram_[a + 1] << 8)); }
    void rx_fifo_write(uint8_t b);   // a byte written to the RXFIFO register over SPI
    // A byte into the RX FIFO, and into its RAM (0x080-0x0FF, circular) where RAM reads see it.
    void rx_store(uint8_t b) {
        rxfifo_.push_back(b);
        ram_[rx_ram_at(rx_ram_pos_)] = b;
        rx_ram_pos_ = uint8_t((rx_ram_pos_ + 1) & 0x7F);
    }
    static uint16_t rx_ram_at(size_t pos) { return uint16_t(cc2420::RAM_RXFIFO + (pos & 0x7F)); }
    // Security engine (cc2420_security_ops.cpp)
    void sec_reset();
    bool sec_busy() const { return now() < sec_busy_until_; }
    void sec_strobe(uint8_t s);       // SAES, STXENC, SRXDEC
    void sec_try_txenc();             // STXENC once the TX FIFO holds the plaintext
    void sec_inline_tx();             // at STXON / STXONCCA with SEC_MODE != 0
    void sec_done();                  // the operation's result lands when ENC_BUSY ends
    void sec_cancel_tx();             // SFLUSHTX drops a TX operation
    std::vector<uint8_t> tx_frame_bytes() const;
    std::vector<uint8_t> rx_head_frame() const;

    Env env_;
    Medium* medium_ = nullptr;
    int node_ = -1;
    bool vreg_ = false, resetn_ = false, csn_high_ = true;
    bool supply_ = true;   // power_off / power_on
    Fsm fsm_ = Fsm::Off;
    uint16_t regs_[64] = {};
    uint8_t ram_[cc2420::kRamSize] = {};
    uint64_t osc_on_at_ = 0, rx_on_at_ = 0;
    bool osc_on_ = false;
    bool tx_underflow_ = false;

    // SPI frame state
    enum class Spi : uint8_t { Address, RegHi, RegLo, RamAddr2, RamData, TxFifo, RxFifo, RxFifoWrite, Ignore };
    Spi spi_ = Spi::Address;
    uint8_t spi_reg_ = 0;
    bool spi_read_ = false;
    uint16_t spi_ram_ = 0;
    uint8_t spi_hi_ = 0;

    // TX
    uint8_t tx_count_ = 0;   // bytes loaded through the TXFIFO register
    uint64_t tx_frame_ = 0;
    uint64_t tx_end_ = 0;

    // Acknowledge frames
    bool ack_pending_ = false;        // SACKPEND given: acks carry frame pending until SACK
    bool manual_ack_ = false;         // SACK/SACKPEND during reception: ack this frame
    bool last_rx_ackable_ = false;    // the last frame received can be acked by a strobe now
    uint8_t last_rx_dsn_ = 0;

    // Security engine: one operation at a time; its result is applied when it ends.
    enum class SecOp : uint8_t { None, Saes, TxWait, TxEnc, RxDec };
    SecOp sec_op_ = SecOp::None;
    uint64_t sec_busy_until_ = 0;      // ENC_BUSY until then
    std::vector<uint8_t> sec_result_;  // SABUF, or the TX / RX FIFO frame (length byte first)
    uint64_t sec_rx_gen_ = 0;          // the RX head frame SRXDEC worked on

    // CCA: the energy comparison with hysteresis (busy at the threshold, clear below it minus CCA_HYST)
    bool cca_energy_busy_ = false;

    // RX
    std::deque<uint8_t> rxfifo_;
    std::deque<size_t> rx_frames_;   // sizes of the complete frames in the FIFO, oldest first
    size_t rx_head_read_ = 0;        // bytes already read of the oldest frame
    std::vector<uint8_t> rx_head_popped_;   // those bytes (SRXDEC works on the whole frame)
    uint64_t rx_head_gen_ = 0;       // counts the frames that left the head (read out, flushed)
    size_t rx_write_left_ = 0, rx_write_size_ = 0;   // a frame being written over SPI
    uint8_t rx_ram_pos_ = 0;         // where the next RX FIFO byte goes in RAM
    bool rx_overflow_ = false;
    uint64_t locked_frame_ = 0;      // 0: none
    std::vector<uint8_t> rx_frame_, rx_bytes_;   // rx_frame_end's work: the MPDU, the FIFO's bytes

    // CCA is evaluated at every pin update (each RX FIFO byte read): the medium's sum is
    // reused while the frames on air, the channel and the stretch of time it holds for stay.
    struct EnergyCache {
        uint64_t version = UINT64_MAX, from = 0, until = 0;
        uint8_t channel = 0;
        double dbm = 0;
    } energy_;

    // Pending events by time, those of one time in the order scheduled (a multimap's order): a
    // handful at a time, so a sorted vector beats a tree's allocations.
    std::vector<std::pair<uint64_t, Event>> events_;
    uint64_t wake_requested_ = UINT64_MAX;
    bool pins_[size_t(Pin::kCount)] = {};
    Cc2420Counters counters_;
};

}  // namespace sim
