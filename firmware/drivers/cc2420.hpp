#pragma once
// CC2420 driver: power-up, configuration, unslotted CSMA-CA transmit and
// FIFOP-driven receive into a small queue, over the register layer in
// cc2420_bus.hpp. Templated over the board (Spi, Clock, Power and the Radio*
// pins of boards/*/board.hpp).
//
// The radio contract the layers above use (after Contiki's radio.h):
//   init(cfg) -> InitResult      power-up, MANFID check, channel/addresses/CCA/power
//   on() / off()                 RX on / RF off + oscillator off (registers and RAM kept)
//   prepare(psdu, len)           load the TX FIFO (header + payload; AUTOCRC adds the FCS)
//   transmit(now) -> TxResult    start CSMA-CA; Pending until poll(now) returns the result
//   poll(now) -> TxResult        advance CSMA at wake_at(); Sent / Busy / Failed / Pending
//   read(RxFrame&) -> bool       take the oldest received frame
//   channel_clear() -> bool      CCA now
//   service()                    on kEventRadio (FIFOP): drain the RX FIFO into the queue
// In-line security (cc2420_security.hpp), for a node with a key:
//   enable_security(key, mic)    KEY0 and the MIC length; prepare() then leaves room for the MIC
//   encrypt_tx(nonce, clear)     the loaded frame encrypted in place (from poll's before_tx)
//   service(hook)                `hook` reads each frame's clear head and gives its nonce: the
//                                frame is decrypted and checked in the FIFO before it is read
// The firmware is tickless: CSMA backoffs are not spun but returned as a
// wake-up time (wake_at()) the caller turns into a timer; only waits shorter
// than a millisecond (SFD after the strobe, oscillator start) poll the clock.
#include <stdint.h>

#include "drivers/cc2420_bus.hpp"
#include "drivers/cc2420_definitions.hpp"
#include "drivers/cc2420_security.hpp"
#include "hal/events.hpp"

namespace cc2420 {

struct Config {
    uint8_t channel;           // 11-26
    uint16_t pan_id;
    uint16_t short_addr;
    uint8_t ieee_addr[8];      // little endian, as in RAM
    int8_t cca_threshold_dbm;  // -77 at reset
    uint8_t tx_power;          // PA_LEVEL 0-31 (31 = 0 dBm)
};

enum class InitResult : uint8_t { Ok = 0, NoChip, WrongChip, OscillatorTimeout };
enum class TxResult : uint8_t { Pending = 0, Sent, Busy, Failed };

struct Counters {
    uint16_t tx_sent = 0, tx_busy = 0, tx_failed = 0, cca_busy = 0;
    uint16_t rx_frames = 0, rx_crc_bad = 0, rx_overflow = 0, rx_queue_full = 0, rx_too_long = 0, rx_bad_length = 0;
};

enum : uint8_t { kRxSecNone = 0, kRxSecChecked = 1, kRxSecTimeout = 2 };

// service()'s default: no frame is decrypted.
struct NoRxSecurity {
    static constexpr uint8_t kHead = 0;
    bool operator()(const uint8_t*, uint8_t, uint8_t (&)[13], uint8_t&) const { return false; }
};

template <uint8_t kMaxPsdu>
struct RxFrame {
    uint8_t len;               // header + payload (the footer is taken off)
    int8_t rssi_dbm;
    uint8_t lqi;               // correlation value, 7 bits
    bool crc_ok;
    uint8_t sec;               // kRxSecNone, or the in-line check ran (kRxSecChecked) or hung
    uint8_t data[kMaxPsdu];
};

template <class Board, uint8_t kQueue = 4, uint8_t kMaxPsdu = 48>
class Radio {
public:
    using Frame = RxFrame<kMaxPsdu>;
    using Io = Bus<typename Board::Spi, typename Board::RadioCsn>;
    using Clock = typename Board::Clock;

    // IEEE 802.15.4 unslotted CSMA-CA (7.5.1.4)
    static constexpr uint8_t kMacMinBE = 3, kMacMaxBE = 5, kMacMaxCsmaBackoffs = 4;

    static constexpr uint32_t ticks_us(uint32_t us) {
        return (us * uint32_t(Clock::kTicksPerSecond / 100) + 9999u) / 10000u;   // rounded up
    }

    InitResult init(const Config& cfg) {
        using P = Board;
        Io::init();
        P::RadioFifo::make_input(false);
        P::RadioFifop::make_input(false);
        P::RadioSfd::make_input(false);
        P::RadioCca::make_input(false);
        P::RadioResetn::make_output();
        P::RadioVregEn::make_output();
        // Power-up (datasheet 13.6): VREG_EN, regulator start-up (~0.6 ms), a RESETn pulse.
        P::RadioResetn::clear();
        P::RadioVregEn::set();
        wait_ticks(ticks_us(600));
        P::RadioResetn::set();
        wait_ticks(ticks_us(20));
        state_ = State::Off;

        const uint16_t id = Io::read_reg(MANFIDL);
        version_ = uint8_t(Io::read_reg(MANFIDH) >> 12);
        if (id == 0x0000 || id == 0xFFFF) return InitResult::NoChip;   // nothing answering on MISO
        if (id != kManfidl) return InitResult::WrongChip;
        manfid_ = id;
        if (!start_oscillator()) return InitResult::OscillatorTimeout;

        // Address recognition and AUTOCRC on, AUTOACK off (broadcast floods are not acked);
        // CCA mode 3 and hysteresis at their reset values.
        Io::write_reg(MDMCTRL0, uint16_t((kResetMdmctrl0 | MDMCTRL0_ADR_DECODE | MDMCTRL0_AUTOCRC) & ~MDMCTRL0_AUTOACK));
        Io::write_reg(MDMCTRL1, uint16_t(20u << MDMCTRL1_CORR_THR_SHIFT));   // datasheet: CORR_THR = 20
        // FIFOP when a whole frame is in (threshold 127), active high: INT6 on the rising edge.
        Io::write_reg(IOCFG0, uint16_t(IOCFG0_FIFOP_THR_MASK));
        // RXFIFO_PROTECTION off, as the public stacks do (no in-line security).
        Io::write_reg(SECCTRL0, uint16_t(kResetSecctrl0 & ~SECCTRL0_RXFIFO_PROTECTION));
        set_channel(cfg.channel);
        set_tx_power(cfg.tx_power);
        set_cca_threshold(cfg.cca_threshold_dbm);
        set_addresses(cfg.pan_id, cfg.short_addr, cfg.ieee_addr);
        seed_ = gather_entropy() ^ uint16_t(cfg.short_addr * 40503u);
        rng_ = seed_ | 1u;
        Io::strobe(SFLUSHTX);
        flush_rx();
        Board::RadioFifopIrq::enable_rising();
        off();
        return InitResult::Ok;
    }

    void set_channel(uint8_t channel) {
        if (channel < 11 || channel > 26) return;
        Io::write_reg(FSCTRL, uint16_t((kResetFsctrl & ~FSCTRL_FREQ_MASK) | freq_for_channel(channel)));
        channel_ = channel;
    }
    void set_tx_power(uint8_t pa_level) {
        Io::write_reg(TXCTRL, uint16_t((kResetTxctrl & ~TXCTRL_PA_LEVEL_MASK) | (pa_level & TXCTRL_PA_LEVEL_MASK)));
    }
    void set_cca_threshold(int8_t dbm) {
        const int8_t thr = int8_t(dbm - kRssiOffset);
        Io::write_reg(RSSI, uint16_t(uint16_t(uint8_t(thr)) << 8));
    }
    void set_addresses(uint16_t pan, uint16_t short_addr, const uint8_t (&ieee)[8]) {
        const uint8_t p[2] = {uint8_t(pan), uint8_t(pan >> 8)};
        const uint8_t s[2] = {uint8_t(short_addr), uint8_t(short_addr >> 8)};
        Io::write_ram(RAM_IEEEADR, ieee, 8);
        Io::write_ram(RAM_PANID, p, 2);
        Io::write_ram(RAM_SHORTADR, s, 2);
    }

    // RX on. Starts the oscillator if it was stopped (a sub-millisecond wait).
    bool on() {
        if (state_ == State::Listening) return true;
        if (!(Io::status() & XOSC16M_STABLE) && !start_oscillator()) return false;
        // A frame left from the last window would hold FIFOP high: no edge, no
        // interrupt for the frames to come. Start empty.
        flush_rx();
        Io::strobe(SRXON);
        state_ = State::Listening;
        return true;
    }

    // RF off and the oscillator stopped (power-down: registers and RAM are kept).
    void off() {
        Io::strobe(SRFOFF);
        Io::strobe(SXOSCOFF);
        tx_ = Tx::Idle;
        state_ = State::Off;
    }
    bool is_on() const { return state_ == State::Listening; }

    // Loads header + payload; the chip appends the FCS (AUTOCRC), so the
    // length byte counts two more. Two steps, as the public stacks do.
    bool prepare(const uint8_t* psdu, uint8_t len) {
        const uint8_t mic = secured_ ? sec_.mic_len() : 0;
        if (len + mic + 2 > 127 || state_ != State::Listening || tx_ != Tx::Idle) return false;
        Io::strobe(SFLUSHTX);
        const uint8_t phy_len = uint8_t(len + mic + 2);
        Io::write_fifo(&phy_len, 1);
        Io::write_fifo(psdu, len);
        if (mic) {   // room for the MIC the engine writes in place
            const uint8_t zero[16] = {};
            Io::write_fifo(zero, mic);
        }
        tx_len_ = uint8_t(len + mic);
        return true;
    }

    // Starts CSMA-CA for the prepared frame; the first backoff ends at wake_at().
    TxResult transmit(uint32_t now) {
        if (state_ != State::Listening || tx_ != Tx::Idle || tx_len_ == 0) {
            ++counters_.tx_failed;
            return TxResult::Failed;
        }
        nb_ = 0;
        be_ = kMacMinBE;
        schedule_backoff(now);
        return TxResult::Pending;
    }

    // Overwrites bytes of the loaded frame in TXFIFO RAM (offset 0 = first MPDU byte).
    void patch_tx(uint8_t offset, const uint8_t* bytes, uint8_t n) {
        if (uint16_t(offset) + n > tx_len_) return;
        Io::write_ram(uint16_t(RAM_TXFIFO + 1 + offset), bytes, n);
    }

    bool tx_pending() const { return tx_ != Tx::Idle; }
    uint32_t wake_at() const { return wake_; }

    // Security on: KEY0 loaded, frames get `mic_len` bytes of MIC (4, 8 or 16).
    // RAM is written only while the oscillator runs (it keeps its contents when it stops).
    // False: KEY0 did not read back as written (security stays off).
    bool enable_security(const uint8_t (&key)[16], uint8_t mic_len) {
        const bool was_on = Io::status() & XOSC16M_STABLE;
        if (!was_on && !start_oscillator()) return false;
        secured_ = sec_.load_key(key, mic_len);
        if (!was_on) Io::strobe(SXOSCOFF);
        return secured_;
    }
    bool secured() const { return secured_; }
    bool encrypt_tx(const uint8_t (&nonce)[13], uint8_t clear) {
        return secured_ && tx_len_ && sec_.encrypt_tx(nonce, clear);
    }
    uint16_t sec_timeouts() const { return sec_.busy_timeouts(); }

    struct NoPatch {
        bool operator()() const { return true; }
    };
    TxResult poll(uint32_t now) { return poll(now, NoPatch()); }

    // As poll(now); `before_tx()` runs just before each STXONCCA strobe, so a
    // caller can stamp time fields into the loaded frame with patch_tx() (and
    // encrypt it); false from it: the frame is not sent (Failed).
    template <class BeforeTx>
    TxResult poll(uint32_t now, BeforeTx&& before_tx) {
        if (tx_ == Tx::Idle || int32_t(now - wake_) < 0) return tx_ == Tx::Idle ? TxResult::Failed : TxResult::Pending;
        if (tx_ == Tx::Backoff) {
            // STXONCCA transmits only if CCA (valid after 8 symbols of RX) says clear.
            if (!wait_status(RSSI_VALID, ticks_us(kTurnaroundUs + kRssiValidUs + 64))) return finish(TxResult::Failed);
            if (!before_tx()) return recover_tx();
            Io::strobe(STXONCCA);
            if (!(Io::status() & TX_ACTIVE)) {
                ++counters_.cca_busy;
                if (++nb_ > kMacMaxCsmaBackoffs) return finish(TxResult::Busy);
                if (be_ < kMacMaxBE) ++be_;
                schedule_backoff(now);
                return TxResult::Pending;
            }
            // SFD goes out after the turnaround and the sync header (352 us).
            if (!wait_pin_high<typename Board::RadioSfd>(ticks_us(kTurnaroundUs + kSyncHeaderBytes * kByteUs + 200)))
                return recover_tx();
            tx_ = Tx::OnAir;
            wake_ = Clock::now() + ticks_us(uint32_t(tx_len_ + 3) * kByteUs);   // length byte, MPDU, FCS
            tx_deadline_ = wake_ + ticks_us(2000);
            return TxResult::Pending;
        }
        // On air: done when TX_ACTIVE and SFD drop.
        if (!(Io::status() & TX_ACTIVE) && !Board::RadioSfd::read()) {
            tx_len_ = 0;
            return finish(TxResult::Sent);
        }
        if (int32_t(now - tx_deadline_) >= 0) return recover_tx();
        wake_ = now + ticks_us(kByteUs * 4);
        return TxResult::Pending;
    }

    bool channel_clear() {
        if (state_ != State::Listening) return false;
        if (!(Io::status() & RSSI_VALID)) return false;
        return Board::RadioCca::read();
    }

    // Signal strength now (dBm), for diagnostics.
    int8_t rssi_dbm() { return int8_t(int8_t(uint8_t(Io::read_reg(RSSI))) + kRssiOffset); }

    // Drains complete frames from the RX FIFO into the queue (call on kEventRadio).
    void service() { service(NoRxSecurity()); }
    // As service(); `hook(head, body_len, nonce, clear)` sees the first Hook::kHead bytes of
    // each frame (when it has that many) and returns true to have it decrypted and its MIC
    // checked in the FIFO first (`clear`: the bytes after the length byte not encrypted).
    template <class Hook>
    void service(const Hook& hook) {
        if (state_ == State::Off) return;
        uint8_t guard = 0;
        for (; guard < kDrainPerCall && Board::RadioFifop::read(); ++guard) {
            if (!Board::RadioFifo::read()) {
                // Overflow: FIFOP high, FIFO low. Datasheet 14.3: read one byte, flush twice.
                ++counters_.rx_overflow;
                flush_rx();
                return;
            }
            const uint8_t len = uint8_t(Io::read_fifo_byte() & 0x7F);
            if (len < 2 + 2) {   // shorter than an FCF and the footer: nothing we can use
                ++counters_.rx_bad_length;
                if (len) Io::discard_fifo(len);
                continue;
            }
            const uint8_t body = uint8_t(len - 2);
            if (body > kMaxPsdu || count_ == kQueue) {
                if (body > kMaxPsdu) ++counters_.rx_too_long;
                else ++counters_.rx_queue_full;
                Io::discard_fifo(len);
                continue;
            }
            Frame& f = queue_[uint8_t((head_ + count_) % kQueue)];
            read_body(f, body, hook);
            uint8_t footer[2];
            Io::read_fifo(footer, 2);
            f.len = body;
            f.rssi_dbm = int8_t(int8_t(footer[0]) + kRssiOffset);
            f.crc_ok = footer[1] & kFooterCrcOk;
            f.lqi = uint8_t(footer[1] & 0x7F);
            if (!f.crc_ok) {
                ++counters_.rx_crc_bad;
                continue;
            }
            ++counters_.rx_frames;
            ++count_;
        }
        // Still more: FIFOP stays high and makes no new edge, so come back for it.
        if (guard == kDrainPerCall && Board::RadioFifop::read()) Board::Events::raise(hal::kEventRadio);
    }

    bool read(Frame& out) {
        if (!count_) return false;
        out = queue_[head_];
        pop();
        return true;
    }
    // The oldest frame in place (nullptr: none), until pop(): no copy of its bytes. service()
    // fills only free slots, so it stays as it is until then.
    const Frame* front() const { return count_ ? &queue_[head_] : nullptr; }
    void pop() {
        head_ = uint8_t((head_ + 1) % kQueue);
        --count_;
    }
    uint8_t queued() const { return count_; }

    const Counters& counters() const { return counters_; }
    uint16_t manfid() const { return manfid_; }
    uint8_t version() const { return version_; }
    uint8_t channel() const { return channel_; }
    // Random bits from RSSI noise at power-up, as the public stacks seed their PRNGs.
    uint16_t random_seed() const { return seed_; }

private:
    static constexpr uint8_t kDrainPerCall = 8;
    enum class State : uint8_t { Off, Listening };
    enum class Tx : uint8_t { Idle, Backoff, OnAir };

    // The waits take clock ticks: callers pass ticks_us(a constant), worked out by the compiler
    // (ticks_us at run time is a 32-bit division, ~700 cycles on the AVR).
    static void wait_ticks(uint32_t n) {
        const uint32_t t0 = Clock::now();
        while (uint32_t(Clock::now() - t0) < n) Board::Power::spin();
    }
    static bool wait_status(uint8_t bits, uint32_t timeout_ticks) {
        const uint32_t t0 = Clock::now();
        while (!(Io::status() & bits)) {
            if (uint32_t(Clock::now() - t0) > timeout_ticks) return false;
            Board::Power::spin();
        }
        return true;
    }
    template <class Pin>
    static bool wait_pin_high(uint32_t timeout_ticks) {
        const uint32_t t0 = Clock::now();
        while (!Pin::read()) {
            if (uint32_t(Clock::now() - t0) > timeout_ticks) return false;
            Board::Power::spin();
        }
        return true;
    }

    bool start_oscillator() {
        Io::strobe(SXOSCON);
        return wait_status(XOSC16M_STABLE, ticks_us(2000));   // typically 0.86 ms (datasheet 13.6)
    }

    // The low bits of RSSI in RX: noise, different on every node and every boot.
    uint16_t gather_entropy() {
        Io::strobe(SRXON);
        uint16_t bits = 0;
        if (wait_status(RSSI_VALID, ticks_us(kTurnaroundUs + kRssiValidUs + 64))) {
            for (uint8_t i = 0; i < 16; ++i) {
                wait_ticks(ticks_us(kRssiValidUs));   // a fresh 8-symbol average each time
                bits = uint16_t((bits << 1 | (bits >> 15)) ^ Io::read_reg(RSSI));
            }
        }
        Io::strobe(SRFOFF);
        return bits;
    }

    template <class Hook>
    void read_body(Frame& f, uint8_t body, const Hook& hook) {
        f.sec = kRxSecNone;
        uint8_t got = 0;
        if (Hook::kHead && body >= Hook::kHead) {
            Io::read_fifo(f.data, Hook::kHead);
            got = Hook::kHead;
            uint8_t nonce[13], clear = 0;
            if (hook(f.data, body, nonce, clear))
                f.sec = sec_.decrypt_rx(nonce, clear) ? kRxSecChecked : kRxSecTimeout;
        }
        if (body > got) Io::read_fifo(f.data + got, uint8_t(body - got));
    }

    void flush_rx() {
        Io::read_fifo_byte();
        Io::strobe(SFLUSHRX);
        Io::strobe(SFLUSHRX);
    }

    uint16_t random() {
        rng_ ^= uint16_t(rng_ << 7);
        rng_ ^= uint16_t(rng_ >> 9);
        rng_ ^= uint16_t(rng_ << 8);
        return rng_;
    }

    void schedule_backoff(uint32_t now) {
        const uint16_t periods = uint16_t(random() & ((1u << be_) - 1u));
        wake_ = now + ticks_us(uint32_t(periods) * kUnitBackoffUs);
        tx_ = Tx::Backoff;
    }

    TxResult finish(TxResult r) {
        tx_ = Tx::Idle;
        if (r == TxResult::Sent) ++counters_.tx_sent;
        else if (r == TxResult::Busy) ++counters_.tx_busy;
        else ++counters_.tx_failed;
        return r;
    }

    // TX stuck (no SFD, or TX_ACTIVE never dropped): back to a known state.
    TxResult recover_tx() {
        Io::strobe(SRFOFF);
        Io::strobe(SFLUSHTX);
        Io::strobe(SRXON);
        tx_len_ = 0;
        return finish(TxResult::Failed);
    }

    Frame queue_[kQueue];
    uint8_t head_ = 0, count_ = 0;
    Counters counters_;
    State state_ = State::Off;
    Tx tx_ = Tx::Idle;
    uint8_t tx_len_ = 0;
    uint8_t nb_ = 0, be_ = kMacMinBE;
    uint32_t wake_ = 0, tx_deadline_ = 0;
    uint16_t rng_ = 1, seed_ = 0;
    uint16_t manfid_ = 0;
    uint8_t version_ = 0;
    uint8_t channel_ = 0;
    InlineSecurity<Io, Clock, typename Board::Power> sec_;
    bool secured_ = false;
};

}  // namespace cc2420
