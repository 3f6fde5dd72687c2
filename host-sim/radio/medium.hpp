#pragma once
// The radio medium: where the nodes are, what each hears, and whether a frame
// survives. Log-distance path loss (exponent and loss at 1 m configurable)
// turns TX power into received power; a frame is received only if the
// receiver locked on it (in RX, above sensitivity, SINR above the capture
// threshold at its SFD) and its SINR over the whole frame, with every
// overlapping frame counted as interference, stays above the capture
// threshold; then bit errors follow the IEEE 802.15.4 O-QPSK model
// (802.15.4-2006 annex E). CCA sees the energy of every frame on air.
// Optional per-link and global extra loss script faults. Every random draw
// is a hash of (run seed, frame, receiver, purpose): independent of the order
// in which nodes are stepped, so runs are reproducible.
//
// Timing: a transmitter announces its frame at the STXON strobe (an ACK at the
// end of the frame it answers), 12 symbols (192 us) before the air time
// starts, and the medium posts the air events to
// each receiver. With a lock-step quantum of at most 192 us every receiver
// learns of a frame before it starts: delivery is exact.
//
// Capture: every frame on the air goes to a pcap file (LINKTYPE 195,
// IEEE802_15_4_WITHFCS) with its simulated start time, or (tap) as LINKTYPE 283,
// IEEE802_15_4_TAP, each frame with its channel and the RSS and LQI a receiver
// in the middle of the nodes measures (capture_tap.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "radio/channel_air.hpp"

namespace sim {

class Cc2420Model;

struct MediumParams {
    double path_loss_exponent = 3.0;
    double ref_loss_db = 40.0;        // at 1 m (2.4 GHz free space: 40 dB)
    double noise_dbm = -100.0;        // thermal noise in 2 MHz plus the receiver's noise figure
    double sensitivity_dbm = -95.0;   // datasheet: -95 dBm typical
    double capture_db = 3.0;          // minimum SINR to lock on and to survive overlaps
    double extra_loss = 0.0;          // probability that a receiver misses a frame, every link
    uint64_t seed = 1;
};

struct Position {
    double x = 0, y = 0;
};

// A window of lost frames (a loss fault): frames whose air time starts in [start_ns, end_ns),
// from `from` to `to` (medium node indices; -1: every node in [lo, hi)), lost independently
// with probability p, or by a Gilbert-Elliott channel per directed link: each frame on the link
// is lost with loss_bad in the bad state, loss_good in the good one (the link starts good),
// then the state moves good -> bad with p_bad, bad -> good with p_good. Decided when the frame
// is sent, for every receiver, from the medium's seeded hash.
struct LossWindow {
    int from = -1, to = -1;
    int lo = 0, hi = 1 << 30;
    uint64_t start_ns = 0, end_ns = UINT64_MAX;
    bool gilbert = false;
    double p = 0, p_bad = 0, p_good = 0, loss_bad = 1.0, loss_good = 0.0;
};

struct MediumCounters {
    uint64_t frames_sent = 0, locked = 0, delivered = 0, below_sensitivity = 0, collisions = 0, bit_errors = 0,
             link_losses = 0, busy_receiver = 0;
};

// One thing that happened on air or in a radio, for a run's radio event log (radio.csv): a frame
// or energy put on air (value: MPDU bytes), a receiver's fate of a frame it was listening for
// (peer: the sender; value: the received power, dBm), CCA going busy or clear, the RF going on
// or off (receiving, calibrating or sending against idle or powered down).
struct RadioEvent {
    enum Kind : uint8_t { Tx, Energy, RxOk, RxBad, RxCollision, RxLost, CcaBusy, CcaClear, RadioOn, RadioOff };
    uint64_t t_ns;
    int node;   // medium index
    Kind kind;
    uint64_t frame = 0;   // the medium's frame id (0: none)
    int peer = -1;
    double value = 0;
};
const char* radio_event_name(RadioEvent::Kind k);

class Medium {
public:
    enum AirEvent : int { kAirStart = 1, kAirSync = 2, kAirEnd = 3 };

    explicit Medium(MediumParams p);
    ~Medium();

    int attach(Cc2420Model* radio, Position pos);
    // A radio that is not a CC2420 model (an attacker, host-sim/attack/): it hears nothing
    // through the medium's events (it reads frames with frame_view) and sends with transmit()
    // and emit_energy(). Tuned to `channel` for good.
    int attach_antenna(Position pos, uint8_t channel);
    bool is_antenna(int node) const { return nodes_[size_t(node)].radio == nullptr; }
    void set_position(int node, Position pos);
    Position position(int node) const { return nodes_[size_t(node)].pos; }
    // Probability that `to` misses frames from `from` (on top of extra_loss).
    void set_link_loss(int from, int to, double p) { link_loss_[{from, to}] = p; }
    void add_loss_window(const LossWindow& w) { windows_.push_back(w); }
    // tap: LINKTYPE 283 with channel, RSS and LQI per frame, else LINKTYPE 195 (the MPDU alone).
    bool open_pcap(const std::string& path, std::string& error, bool tap = false);
    // The radio event log (off by default); the models report their CCA and RF state through it.
    void set_log(std::function<void(const RadioEvent&)> log) { log_ = std::move(log); }
    bool logging() const { return bool(log_); }
    void log(const RadioEvent& e) const {
        if (log_) log_(e);
    }

    // From a model: a frame whose air time (preamble) starts at air_start_ns.
    uint64_t transmit(int node, uint64_t air_start_ns, std::vector<uint8_t> mpdu, double tx_dbm, uint8_t channel);
    // A receiver hears of a frame (its air events) only while tuned to the frame's channel; on
    // air on another channel a frame can neither be locked on nor move its CCA. A model calls
    // retuned() when its channel changes (the air events still ahead, after t_ns, of the frames it
    // has not heard of are posted then) and forget() when it drops its pending events (a reset).
    void retuned(int node, uint64_t t_ns);
    void forget(int node) { nodes_[size_t(node)].first_frame = next_id_; }
    // The transmitter stopped early (SRFOFF): the frame ends now, unreceivable.
    void truncate(uint64_t frame, uint64_t now_ns);
    // Energy without a frame (a jammer's carrier or noise) from `node` over [start_ns, end_ns):
    // it moves CCA and interferes like a frame but no receiver can lock on it, and it is not
    // captured. end_ns - start_ns must be at most a frame's air time (4.3 ms): longer energy
    // is sent as several. Returns its frame id.
    uint64_t emit_energy(int node, uint64_t start_ns, uint64_t end_ns, double tx_dbm, uint8_t channel);
    // A frame announced to the medium, as a receiver near it could know it (for an attacker's
    // radio): false once the medium forgot it (20 ms after its end).
    struct FrameView {
        int src;
        uint8_t channel;
        uint64_t start_ns, end_ns;
        double tx_dbm;
        bool truncated;
        const std::vector<uint8_t>* bytes;   // the MPDU with its FCS (empty: energy only)
    };
    bool frame_view(uint64_t frame, FrameView& out) const;

    // Energy at `node` at time t (dBm), from every other frame on air on its channel plus noise.
    // With `steady_until`: the energy keeps this value for every t' in [t, *steady_until) while
    // version(channel) stays (no frame announced or cut short on it, no node moved) and the
    // node's channel stays.
    double energy_dbm(int node, uint64_t t_ns, uint64_t* steady_until = nullptr) const;
    uint64_t version(uint8_t channel) const { return version_[channel]; }
    double rx_power_dbm(int from, int to, double tx_dbm) const;
    double rx_power_at(int from, Position at, double tx_dbm) const;   // at a place (at least 0.1 m away)
    // The RSSI reading's fluctuation (uniform +-1.5 dB), seeded: the firmware's entropy source.
    double rssi_noise_db(int node, uint64_t t_ns) const { return 3.0 * draw(t_ns, node, 3) - 1.5; }
    // At the SFD: does `node` lock on the frame? At the end: did it survive (and with bit errors?).
    bool try_lock(uint64_t frame, int node, uint64_t t_ns);
    struct Reception {
        bool ok;             // false: the frame is lost (collision)
        bool bit_errors;     // received, CRC will fail
        double rssi_dbm;
        double sinr_db;
    };
    Reception finish(uint64_t frame, int node);
    const std::vector<uint8_t>* frame_bytes(uint64_t frame) const;
    // Whether the frame's FCS (its last two bytes) checks, worked out once per frame.
    bool fcs_ok(uint64_t frame);
    uint64_t frame_start_ns(uint64_t frame) const;   // its preamble's start (UINT64_MAX: unknown)

    // Drops frames that ended before t and writes the capture up to t (time order).
    void collect(uint64_t t_ns);
    void flush();

    const MediumCounters& counters(int node) const { return nodes_[size_t(node)].counters; }
    const MediumParams& params() const { return p_; }
    size_t size() const { return nodes_.size(); }
    uint64_t frames_on_air_total() const { return next_id_ - 1; }

    // IEEE 802.15.4-2006 annex E: O-QPSK with DSSS, BER from SINR (linear).
    static double oqpsk_ber(double sinr_linear);
    static double packet_error_rate(double sinr_db, size_t bytes);
    // The CC2420's correlation value (its footer's LQI) for a frame at this SINR: 50..110.
    static double correlation(double sinr_db);

private:
    struct Frame {
        int src;
        uint8_t channel;
        uint64_t start, end;
        double tx_dbm;
        bool truncated = false;
        std::vector<uint8_t> bytes;
        bool captured = false;
        int8_t fcs_ok = -1;   // -1: not worked out yet (fcs_ok())
        std::vector<bool> told;   // per node: its air events were posted
        std::vector<bool> lost;   // per node: a loss window drops it (empty: none)
    };
    struct Node {
        Cc2420Model* radio;   // nullptr: an antenna (attach_antenna)
        Position pos;
        MediumCounters counters;
        uint64_t first_frame = 0;   // frames before this one were dropped with its events (forget)
        uint8_t antenna_channel = 0;
        uint8_t tuned = 0;   // a radio's place in tuned_
    };
    // A frame that reaches a receiver this far below the noise (beyond 2.2 km from a 0 dBm
    // sender at the default path loss; alleys side by side on one channel stand 16 km apart)
    // is not on that receiver's air: it is not posted to it (it can be neither locked on nor
    // counted below sensitivity) and is in none of its sums (CCA, RSSI, SINR), which it would
    // move by under 0.0005 dB. The interaction range of the propagation model: the work of a
    // frame is local however many alleys share its channel.
    static constexpr double kFaintBelowNoiseDb = 40.0;
    // rx_mw(from, to, tx_dbm) >= faint_mw_: `to` hears the frame at all.
    bool audible(int from, int to, double tx_dbm) const;
    mutable double faint_tx_dbm_ = std::numeric_limits<double>::quiet_NaN();   // faint_d2_ is for this TX power
    mutable double faint_d2_ = 0;   // m^2: a pair further apart is faint (with a margin)
    uint8_t channel_of(size_t node) const;   // a model's channel, or an antenna's
    void retune_index(int node, uint8_t channel);   // moves a radio to its channel's tuned_
    uint64_t announce(Frame f);   // a new frame on air: posted to the receivers tuned to it
    void post(uint64_t id, Frame& f, int node, uint64_t after_ns);
    double draw(uint64_t frame, int node, uint64_t salt) const;
    double interference_mw(uint64_t frame, int node) const;
    // The frames of one channel by id (channel_air.hpp): every sum over the frames on air
    // (energy, interference, SINR at the SFD) looks at its channel's alone.
    const ChannelAir& on_channel(uint8_t channel) const;
    double link_loss(int from, int to) const;
    // mw(rx_power_dbm(from, to, tx_dbm)), the same value, remembered per receiver for the
    // senders it hears (the nodes stand still between set_position calls): the sums over the
    // frames on air ask it for the same pairs again and again.
    double rx_mw(int from, int to, double tx_dbm) const;
    struct HeardFrom {
        int from = -1;
        double tx_dbm = 0, mw = 0;
    };
    static constexpr size_t kHeardSlots = 128;   // per receiver, slot `from % kHeardSlots`
    mutable std::vector<HeardFrom> heard_;
    void decide_window_losses(uint64_t id, Frame& f);
    void capture(uint64_t id, const Frame& f);
    Position sniffer_position() const;

    MediumParams p_;
    double noise_mw_;   // the noise floor, mW
    double faint_mw_;   // kFaintBelowNoiseDb under the noise, mW
    std::vector<Node> nodes_;
    std::vector<Position> pos_;   // nodes_[i].pos, side by side (audible's distance test)
    std::map<uint64_t, Frame> frames_;
    std::map<uint8_t, ChannelAir> by_channel_;
    // The radios tuned to each channel (as their channel() says; retuned() keeps it), in node
    // order: a frame is posted to its channel's alone.
    std::array<std::vector<int>, 256> tuned_;
    // collect()'s work lists, so that it touches only the frames it captures or forgets:
    std::set<std::pair<uint64_t, uint64_t>> uncaptured_;   // (start, id) of the frames not captured yet
    std::set<std::pair<uint64_t, uint64_t>> by_end_;       // (end, id) of every frame
    std::map<std::pair<int, int>, double> link_loss_;
    std::vector<LossWindow> windows_;
    std::map<std::tuple<size_t, int, int>, bool> bad_;   // Gilbert-Elliott: (window, from, to) in the bad state
    uint64_t next_id_ = 1;
    // Per channel: changes whenever its frames on air do (energy_dbm's caches); a frame on
    // another channel leaves a receiver's energy as it was.
    std::array<uint64_t, 256> version_{};
    struct Pcap;
    std::unique_ptr<Pcap> pcap_;
    std::function<void(const RadioEvent&)> log_;
};

double pa_level_dbm(uint8_t pa_level);   // CC2420 datasheet table 9, interpolated

}  // namespace sim
