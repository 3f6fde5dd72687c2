#pragma once
// The node's radio link: the CC2420 driver, 802.15.4 framing and flooding,
// and the slot messages, behind a few hooks NodeApp calls:
//   set_boot_count(n)              this boot's count (core/boot_record.hpp): the flooding epoch
//   boot(cfg)                      power-up and configure the radio (logs the outcome)
//   listen() / sleep()             radio on / off out of the window: a robot without a slot clock,
//                                  until a beacon is heard; a follower, for a failed move ahead,
//                                  and a robot whose move failed, to say so, until the next window
//   comm_start(start, slot, ...)   the communication window opened: radio on; a node that
//                                  leads the clock queues its slot message
//   set_slot_timing(delay, standin) when a leader's slot message goes out into the window, and
//                                  whether it is flagged a stand-in's (a robot that took over)
//   cancel_slot() / slot_sent()    drop this window's slot message if not sent yet / whether one
//                                  was originated since the last call
//   comm_end()                     the window closed: pending forwards dropped, radio off
//   on_radio_event(now)            kEventRadio (FIFOP): frames in; returns a heard slot message
//   on_timer(now)                  the radio timer expired (CSMA backoff, forward jitter)
//   next_wake(t)                   when the radio timer must fire next
//   probe(now) / report()          console: originate a test flood / print the counters
//   send_state(m, now, hops)       originate this robot's state message (kMsgState) by flooding
//   pop_state(m)                   the next state message heard from another robot
//   states_sent() / states_heard() state messages originated / heard, for the escape report
//   shutdown()                     radio off for good (an escaped robot)
// Frames go out one at a time: originated messages first, then due forwards.
// With a key in EEPROM (app/link_security.hpp) every frame is secured by the radio (CCM*),
// forwards and repeats included, each with a new frame counter; unsecured, replayed, wrongly
// keyed frames and MIC failures are dropped and counted. Acceptance rules, with or without
// security (docs/security.md): a robot takes slot messages without the stand-in flag only
// from the assistance node (the first origin it heard send one this boot), with the flag only
// from a robot of the game (an origin whose state messages it heard; any while it heard none);
// a state message's game id is bound to the first origin heard with it (and must be one).
#include <stdint.h>

#include "core/boot_record.hpp"
#include "core/experiment_config.hpp"
#include "core/log.hpp"
#include "core/node_config.hpp"
#include "app/link_security.hpp"
#include "drivers/cc2420.hpp"
#include "hal/flash_string.hpp"
#include "net/flood.hpp"
#include "net/frame.hpp"
#include "net/messages.hpp"

namespace app {

struct SlotHeard {
    bool heard;
    uint16_t slot;
    uint32_t elapsed_ticks;   // since the slot's communication window began, as of `at`
    uint32_t at;
    uint16_t origin = 0;      // the node that leads the clock
    bool standin = false;     // it stands in for the assistance node (net::kSlotStandIn)
};

template <class Board>
class RadioLink {
public:
    using Clock = typename Board::Clock;
    // 54: the longest secured frame (header 9, auxiliary header 6, message 23, MIC 16).
    using Radio = cc2420::Radio<Board, 4, 54>;
    // 12 origins in the duplicate table: with more flooding nodes the oldest is
    // evicted (a late copy from it can be taken as new once more). 25 origins cost
    // 156 B of RAM and moved the firmware's timing enough to break a slot-by-slot
    // model match (3v3 TYPES seed 1); see the speed branch's closing note.
    // 6 forwards held: a forward stays after it went out while it waits for its acknowledgement.
    using Flood = net::Flooder<12, 6>;
    static constexpr uint32_t kSecond = Clock::kTicksPerSecond;
    static constexpr uint8_t kHopLimit = 32;                   // a line of 30 nodes needs 29 hops
    static constexpr uint32_t kBeaconDelay = kSecond / 20;     // slot message 50 ms into the window
    // Forwards 2..12 ms after hearing: 29 hops of a longer jitter leave no room for repeats.
    static constexpr uint32_t kJitterMin = kSecond / 500;
    static constexpr uint32_t kJitterSpan = kSecond / 100;
    // Repeats (net/flood.hpp): up to 5, each 16..22 ms after the last send, until a node no
    // nearer the origin was heard with a copy, or every neighbour (heard in the last 20 s, five
    // slots) was (a neighbour's forward comes at most 12 ms + CSMA + air after it heard ours).
    static constexpr uint8_t kRepeats = 5;
    static constexpr uint32_t kAckWait = kSecond * 16 / 1000;
    static constexpr uint32_t kAckSpan = kSecond * 6 / 1000;
    static constexpr uint32_t kNeighbourLifetime = 20 * kSecond;
    static constexpr uint32_t kDedupLifetime = 60 * kSecond;   // forget a silent origin after a minute
    // CCA energy threshold. The reset value (-77 dBm) is above what a neighbour
    // at the edge of range delivers (about -88 dBm): energy detection would
    // miss its preamble and only carrier sense (after its SFD) would defer.
    // -94 dBm stays clear of the noise floor (-100 dBm) and sees every neighbour.
    static constexpr int8_t kCcaThresholdDbm = -94;

    RadioLink() : flood_(0, kHopLimit, kJitterMin, kJitterSpan, kDedupLifetime) {
        flood_.set_repeats(kRepeats, kAckWait, kAckSpan, kNeighbourLifetime);
        for (uint16_t& o : state_origin_) o = kNoOrigin;
    }

    // Microseconds <-> clock ticks without 32-bit overflow for a whole slot.
    static uint32_t us_to_ticks(uint32_t us) {
        return (us / 10000u) * (kSecond / 100u) + (us % 10000u) * (kSecond / 100u) / 10000u;
    }
    static uint32_t ticks_to_us(uint32_t t) {
        return (t / (kSecond / 100u)) * 10000u + (t % (kSecond / 100u)) * 10000u / (kSecond / 100u);
    }

    void set_boot_count(uint32_t count) { flood_.set_epoch(uint8_t(count)); }

    void boot(const core::NodeConfig& cfg) {
        self_ = cfg.node_id;
        pan_ = cfg.pan_id;
        flood_.set_self(self_);
        cc2420::Config rc{cfg.channel, cfg.pan_id, cfg.node_id, {}, kCcaThresholdDbm, cfg.tx_power};
        rc.ieee_addr[0] = uint8_t(cfg.node_id);
        rc.ieee_addr[1] = uint8_t(cfg.node_id >> 8);
        rc.ieee_addr[7] = 0xA1;   // a locally made-up EUI-64: the alley's nodes have no OUI
        const cc2420::InitResult r = radio_.init(rc);
        ok_ = r == cc2420::InitResult::Ok;
        if (ok_) sec_.boot(radio_, log_);
        if (ok_) flood_.seed((uint32_t(radio_.random_seed()) << 16) ^ 0x9E3779B9u ^ self_);
        log_ << HAL_FLASH_STR("radio ");
        switch (r) {
        case cc2420::InitResult::Ok:
            log_ << HAL_FLASH_STR("ok cc2420 v") << radio_.version() << HAL_FLASH_STR(" ch=") << cfg.channel
                 << HAL_FLASH_STR(" pan=") << core::hex16(cfg.pan_id) << HAL_FLASH_STR(" addr=") << cfg.node_id
                 << HAL_FLASH_STR(" epoch=") << flood_.epoch();
            break;
        case cc2420::InitResult::NoChip: log_ << HAL_FLASH_STR("error: no chip answers (MANFID)"); break;
        case cc2420::InitResult::WrongChip: log_ << HAL_FLASH_STR("error: not a CC2420 (MANFID)"); break;
        case cc2420::InitResult::OscillatorTimeout: log_ << HAL_FLASH_STR("error: oscillator did not start"); break;
        }
        log_.end();
    }
    bool ok() const { return ok_; }
    bool secured() const { return sec_.on(); }
    // A robot applies the acceptance rules for slot messages (the assistance node does not:
    // it rejoins any running clock after a reset).
    void set_robot(bool robot) { robot_ = robot; }
    // A state message the robot application found to be from no robot of its game.
    void reject_state() { ++bad_origin_; }

    void listen() {
        if (ok_) radio_.on();
    }
    // Radio off out of the window: the end of listen().
    void sleep() {
        if (ok_) radio_.off();
    }

    void comm_start(uint32_t start, uint16_t slot, bool beacon, uint16_t comm_ms, uint16_t move_ms) {
        if (!ok_) return;
        radio_.on();
        comm_start_ = start;
        slot_ = slot;
        comm_ms_ = comm_ms;
        move_ms_ = move_ms;
        beacon_due_ = beacon;
        beacon_at_ = start + slot_delay_;
    }
    void set_slot_timing(uint32_t delay, bool standin) {
        slot_delay_ = delay;
        standin_ = standin;
    }
    void cancel_slot() { beacon_due_ = false; }
    bool slot_sent() {
        const bool s = slot_sent_;
        slot_sent_ = false;
        return s;
    }

    void comm_end() {
        if (!ok_) return;
        flood_.expire();
        beacon_due_ = false;
        orig_len_ = 0;
        radio_.off();
        sec_.persist();
        report_security();
    }

    void probe(uint32_t now) {
        if (!ok_ || !radio_.is_on()) {
            log_ << HAL_FLASH_STR("probe: radio off");
            log_.end();
            return;
        }
        const uint8_t body[2] = {uint8_t(self_), uint8_t(self_ >> 8)};
        const uint8_t seq = flood_.next_seq();
        orig_len_ = flood_.originate(net::kMsgProbe, body, 2, orig_, sizeof orig_, now);
        log_ << HAL_FLASH_STR("flood tx probe seq=") << seq;
        log_.end();
        pump(now);
    }

    SlotHeard on_radio_event(uint32_t now) {
        SlotHeard out{false, 0, 0, now, 0, false};
        if (!ok_) return out;
        if (sec_.on()) radio_.service(sec_.rx_hook());
        else radio_.service();
        for (const typename Radio::Frame* in; (in = radio_.front()) != nullptr; radio_.pop()) {
            const typename Radio::Frame& f = *in;
            net::DataFrame d;
            const net::FrameError e = sec_.on() ? sec_.accept(f, d) : net::decode_frame(f.data, f.len, false, d);
            frame_stats_.add(e);
            if (e != net::FrameError::Ok || d.pan_id != pan_) continue;
            net::NetHeader h;
            const uint8_t* body;
            uint8_t blen;
            if (flood_.on_receive(d.payload, d.payload_len, now, h, body, blen, d.src) != Flood::Verdict::Deliver)
                continue;
            log_.line(HAL_FLASH_STR("flood rx o={} s={} h={} rssi={}"), h.origin, h.seq,
                      uint8_t(kHopLimit + 1 - h.hops_left), int32_t(f.rssi_dbm));
            net::StateMsg sm;   // queued for the robot application (pop_state)
            if (h.type == net::kMsgState && net::decode_state(body, blen, sm) == net::MsgError::Ok &&
                state_origin_ok(sm.id, h.origin)) {
                ++states_heard_;
                if (state_count_ < kStateQueue) {
                    rx_queue_[uint8_t((state_head_ + state_count_) % kStateQueue)] = sm;
                    ++state_count_;
                }
            }
            net::SlotMsg m;
            if (h.type == net::kMsgSlot && net::decode_slot(body, blen, m) == net::MsgError::Ok &&
                slot_origin_ok(h.origin, (m.flags & net::kSlotStandIn) != 0)) {
                // The message left the sender (SFD) about an airtime before its FIFOP.
                out.heard = true;
                out.slot = m.slot;
                out.elapsed_ticks = us_to_ticks(m.elapsed_us + air_us(f.len));
                out.origin = h.origin;
                out.standin = (m.flags & net::kSlotStandIn) != 0;
            }
        }
        pump(now);
        return out;
    }

    void on_timer(uint32_t now) {
        if (!ok_) return;
        if (beacon_due_ && int32_t(now - beacon_at_) >= 0) originate_slot(now);
        if (radio_.tx_pending()) {
            const cc2420::TxResult r = radio_.poll(now, [this] { return before_tx(); });
            if (r == cc2420::TxResult::Pending) return;
        }
        pump(now);
    }

    bool next_wake(uint32_t& t) const {
        if (!ok_) return false;
        if (radio_.tx_pending()) {
            t = radio_.wake_at();
            return true;
        }
        bool any = false;
        if (beacon_due_) {
            t = beacon_at_;
            any = true;
        }
        uint32_t due = 0;
        if (radio_.is_on() && flood_.next_due(due) && (!any || int32_t(due - t) < 0)) {
            t = due;
            any = true;
        }
        return any;
    }

    void report() {
        const cc2420::Counters& c = radio_.counters();
        const net::FloodCounters& fc = flood_.counters();
        log_ << HAL_FLASH_STR("radio tx=") << c.tx_sent << HAL_FLASH_STR(" busy=") << c.tx_busy
             << HAL_FLASH_STR(" fail=") << c.tx_failed << HAL_FLASH_STR(" cca=") << c.cca_busy
             << HAL_FLASH_STR(" rx=") << c.rx_frames << HAL_FLASH_STR(" crc=") << c.rx_crc_bad
             << HAL_FLASH_STR(" ovf=") << c.rx_overflow << HAL_FLASH_STR(" bad=") << frame_stats_.rejected();
        log_.end();
        log_ << HAL_FLASH_STR("flood orig=") << fc.originated << HAL_FLASH_STR(" dlv=") << fc.delivered
             << HAL_FLASH_STR(" fwd=") << fc.forwarded << HAL_FLASH_STR(" rep=") << fc.repeated
             << HAL_FLASH_STR(" dup=") << fc.duplicates
             << HAL_FLASH_STR(" hop=") << fc.hop_limit << HAL_FLASH_STR(" exp=") << fc.expired
             << HAL_FLASH_STR(" qfull=") << fc.queue_full << HAL_FLASH_STR(" bad=") << fc.malformed;
        log_.end();
        log_security();
    }

    const Radio& radio() const { return radio_; }
    const Flood& flood() const { return flood_; }
    const net::FrameStats& frame_stats() const { return frame_stats_; }   // decode and drop reasons

    // Robot state messages (app/robot/messages.hpp). False while the radio is off or the
    // previous originated message has not gone out yet (the caller retries).
    // `hops`: how far it floods (1: every robot in range, no forwards). `last`: the robot's last
    // message (escaped: its radio goes off for good after this window).
    bool send_state(const net::StateMsg& m, uint32_t now, uint8_t hops = kHopLimit, bool last = false) {
        if (!ok_ || !radio_.is_on() || orig_len_) return false;
        uint8_t body[net::kStateBodySize];
        net::encode_state(m, body, sizeof body);
        orig_len_ = flood_.originate(net::kMsgState, body, sizeof body, orig_, sizeof orig_, now,
                                     hops >= 1 && hops < kHopLimit ? hops : 0, last);
        if (!orig_len_) return false;
        ++states_sent_;
        pump(now);
        return true;
    }
    // The next state heard, oldest first. kStateQueue wait at most; one heard while the queue is
    // full is dropped (NodeApp empties it after every radio event).
    bool pop_state(net::StateMsg& m) {
        if (!state_count_) return false;
        m = rx_queue_[state_head_];
        state_head_ = uint8_t((state_head_ + 1) % kStateQueue);
        --state_count_;
        return true;
    }
    bool originate_pending() const { return orig_len_ != 0 || radio_.tx_pending(); }
    void shutdown() {
        if (!ok_) return;
        comm_end();
        ok_ = false;
    }
    uint16_t states_sent() const { return states_sent_; }
    uint16_t states_heard() const { return states_heard_; }

private:
    void originate_slot(uint32_t now) {
        beacon_due_ = false;
        net::SlotMsg m{slot_, ticks_to_us(now - comm_start_), comm_ms_, move_ms_,
                       uint8_t(standin_ ? net::kSlotStandIn : 0)};
        uint8_t body[net::kSlotBodySize];
        net::encode_slot(m, body, sizeof body);
        const uint8_t seq = flood_.next_seq();
        orig_len_ = flood_.originate(net::kMsgSlot, body, sizeof body, orig_, sizeof orig_, now);
        slot_sent_ = true;
        log_ << HAL_FLASH_STR("flood tx slot=") << slot_ << HAL_FLASH_STR(" seq=") << seq;
        log_.end();
    }

    // From the sender's STXONCCA strobe to the receiver's FIFOP: the turnaround,
    // then preamble, SFD, length byte, MPDU and FCS on air.
    static uint32_t air_us(uint8_t mpdu_without_fcs) {
        return cc2420::kTurnaroundUs + uint32_t(cc2420::kSyncHeaderBytes + 1 + mpdu_without_fcs + 2) * cc2420::kByteUs;
    }

    // Just before the strobe: where the slot will be at the strobe, into the
    // loaded slot message. The 32-bit divisions and the RAM write take a few
    // hundred microseconds on the AVR, so the value is computed for a strobe
    // time a little ahead, and the strobe waits for it (a sub-ms wait).
    // Secured, the stamp goes into the clear frame before the radio encrypts it (a nonce and
    // a 16-byte block write, the CCM* run: about 0.3 ms more), hence a longer lead.
    static constexpr uint32_t kStampLead = kSecond / 2500;          // 400 us
    static constexpr uint32_t kSecuredStampLead = kSecond / 1000;   // 1 ms
    void stamp_slot_time() {
        if (!tx_slot_) return;
        const uint32_t strobe_at = Clock::now() + kStampLead;
        const uint32_t us = tx_base_us_ + ticks_to_us(strobe_at - tx_base_tick_);
        const uint8_t b[4] = {uint8_t(us), uint8_t(us >> 8), uint8_t(us >> 16), uint8_t(us >> 24)};
        radio_.patch_tx(kElapsedOffset, b, 4);
        while (int32_t(Clock::now() - strobe_at) < 0) Board::Power::spin();
    }

    // Before each STXONCCA. Secured: encrypt the loaded frame once; a slot message is stamped
    // first, and on a CSMA retry its clear text is loaded again, stamped anew and encrypted
    // under the same counter (the first ciphertext never went on air).
    bool before_tx() {
        if (!sec_.on()) {
            stamp_slot_time();
            return true;
        }
        if (tx_encrypted_ && !tx_slot_) return true;
        const uint32_t strobe_at = Clock::now() + kSecuredStampLead;
        const uint8_t at = kSecuredHead + net::kNetHeaderSize + 2;   // SlotMsg.elapsed_us
        if (tx_slot_) net::le::put32(tx_plain_ + at, tx_base_us_ + ticks_to_us(strobe_at - tx_base_tick_));
        if (tx_encrypted_) radio_.patch_tx(kSecuredHead, tx_plain_ + kSecuredHead, uint8_t(tx_plain_len_ - kSecuredHead));
        else if (tx_slot_) radio_.patch_tx(at, tx_plain_ + at, 4);
        uint8_t nonce[net::kNonceSize];
        net::make_nonce(self_, tx_counter_, sec_.level(), nonce);
        if (!radio_.encrypt_tx(nonce, sec_.clear_len(tx_plain_len_))) return false;
        tx_encrypted_ = true;
        if (!tx_slot_) return true;
        if (int32_t(Clock::now() - strobe_at) > 0) ++stamp_late_;   // the stamp is a little early
        while (int32_t(Clock::now() - strobe_at) < 0) Board::Power::spin();
        return true;
    }

    // The acceptance rules (the header comment). A robot's only: the assistance node takes
    // what it hears as before.
    bool slot_origin_ok(uint16_t origin, bool standin) {
        if (!robot_) return true;
        bool ok;
        if (!standin) {
            if (assist_id_ == kNoOrigin) assist_id_ = origin;
            ok = origin == assist_id_;
        } else {   // a robot of the game; any origin while it knows none (no state heard yet)
            bool any = false;
            ok = false;
            for (uint8_t i = 0; i < core::kMaxGameRobots; ++i) {
                any = any || state_origin_[i] != kNoOrigin;
                ok = ok || state_origin_[i] == origin;
            }
            ok = ok || !any;
        }
        if (!ok) ++bad_origin_;
        return ok;
    }
    bool state_origin_ok(uint16_t id, uint16_t origin) {
        const bool ok = id < core::kMaxGameRobots && (state_origin_[id] == kNoOrigin || state_origin_[id] == origin);
        if (ok) state_origin_[id] = origin;
        else ++bad_origin_;
        return ok;
    }

public:
    // The security counters, when any changed since the last line (at the end of a window and
    // at the heartbeat): a run's last such line is the node's total (host-sim reads it).
    void report_security() {
        sec_.announce_off(log_);
        const uint16_t sum = uint16_t(frame_stats_.rejected() + bad_origin_ + stamp_late_ + sec_.exhausted());
        if (sum == sec_reported_) return;
        sec_reported_ = sum;
        log_security();
    }

private:
    void log_security() {
        using E = net::FrameError;
        log_ << HAL_FLASH_STR("sec ") << (sec_.on() ? HAL_FLASH_STR("on") : HAL_FLASH_STR("off"))
             << HAL_FLASH_STR(" mic_fail=") << frame_stats_[E::MicFail] << HAL_FLASH_STR(" replay=")
             << frame_stats_[E::Replay] << HAL_FLASH_STR(" unsecured=") << frame_stats_[E::Unsecured]
             << HAL_FLASH_STR(" bad_key=") << uint16_t(frame_stats_[E::BadKey] + frame_stats_[E::BadLevel])
             << HAL_FLASH_STR(" bad_sec=") << frame_stats_[E::Security] << HAL_FLASH_STR(" bad_origin=") << bad_origin_
             << HAL_FLASH_STR(" exhausted=") << sec_.exhausted() << HAL_FLASH_STR(" late=") << stamp_late_;
        log_.end();
    }

    // Starts the next frame if the radio is free: an originated message, else a due forward.
    void pump(uint32_t now) {
        if (!radio_.is_on() || radio_.tx_pending()) return;
        uint8_t msg[Flood::kMaxMessage];
        uint8_t n = 0;
        bool forward = false;
        uint32_t heard = now;
        if (orig_len_) {
            for (uint8_t i = 0; i < orig_len_; ++i) msg[i] = orig_[i];
            n = orig_len_;
            orig_len_ = 0;
        } else {
            n = flood_.pop_due(now, msg, sizeof msg, &heard);
            if (!n) return;
            forward = true;
        }
        // A slot message says where the slot is when it goes on air: its time
        // field is stamped at the strobe (stamp_slot_time), from the origin's
        // comm window start, or from when a forwarder heard it plus its airtime.
        net::SlotMsg m;
        tx_slot_ = n == net::kNetHeaderSize + net::kSlotBodySize && msg[net::kTypeOffset] == net::kMsgSlot &&
                   net::decode_slot(msg + net::kNetHeaderSize, net::kSlotBodySize, m) == net::MsgError::Ok;
        if (tx_slot_) {
            // A repeat of our own slot message: from when it was originated (its time field then).
            const bool own = forward && uint16_t(msg[2] | (msg[3] << 8)) == self_;
            const uint8_t heard_len = uint8_t(sec_.on() ? kSecuredHead + n + sec_.mic() : net::kHeaderSize + n);
            tx_base_us_ = forward ? m.elapsed_us + (own ? 0 : air_us(heard_len)) : 0;
            tx_base_tick_ = forward ? heard : comm_start_;
        }
        net::DataFrame d{mac_seq_++, pan_, net::kBroadcast, self_, msg, n};
        if (sec_.on()) {
            net::AuxHeader a;
            if (!sec_.aux(a)) return;   // no counters left: nothing is sent (counted)
            tx_counter_ = a.counter;
            tx_encrypted_ = false;
            tx_plain_len_ = net::encode_secured_frame(d, a, tx_plain_, sizeof tx_plain_);
            if (tx_plain_len_ && radio_.prepare(tx_plain_, tx_plain_len_)) radio_.transmit(now);
            return;
        }
        uint8_t frame[net::kHeaderSize + Flood::kMaxMessage];
        const uint8_t len = net::encode_frame(d, frame, sizeof frame, false);
        if (len && radio_.prepare(frame, len)) radio_.transmit(now);
    }

    core::Log<typename Board::LogUart> log_;
    Radio radio_;
    LinkSecurity<Board> sec_;
    static constexpr uint16_t kNoOrigin = 0xFFFF;
    uint16_t assist_id_ = kNoOrigin;
    uint16_t state_origin_[core::kMaxGameRobots];   // game id -> origin (kNoOrigin: none yet)
    uint8_t tx_plain_[kSecuredHead + Flood::kMaxMessage] = {};   // the frame being sent, in the clear
    uint8_t tx_plain_len_ = 0;
    uint32_t tx_counter_ = 0;
    bool tx_encrypted_ = false, robot_ = false;
    uint16_t bad_origin_ = 0, stamp_late_ = 0, sec_reported_ = 0;
    Flood flood_;
    net::FrameStats frame_stats_;
    bool ok_ = false;
    uint16_t self_ = 0, pan_ = 0;
    uint8_t mac_seq_ = 0;
    uint8_t orig_[Flood::kMaxMessage] = {};
    uint8_t orig_len_ = 0;
    static constexpr uint8_t kElapsedOffset = net::kHeaderSize + net::kNetHeaderSize + 2;   // SlotMsg.elapsed_us
    bool tx_slot_ = false;
    uint32_t tx_base_us_ = 0, tx_base_tick_ = 0;
    bool beacon_due_ = false, standin_ = false, slot_sent_ = false;
    uint32_t beacon_at_ = 0, comm_start_ = 0, slot_delay_ = kBeaconDelay;
    uint16_t slot_ = 0, comm_ms_ = 1000, move_ms_ = 3000;
    static constexpr uint8_t kStateQueue = 8;
    net::StateMsg rx_queue_[kStateQueue] = {};   // heard, not yet taken by pop_state()
    uint8_t state_head_ = 0, state_count_ = 0;
    uint16_t states_sent_ = 0, states_heard_ = 0;
};

}  // namespace app
