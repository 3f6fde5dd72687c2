// Fuzz harness frame_rx: the whole receive path a robot runs, on the firmware built for the
// host HAL (a native node: app::NodeApp over board::Host with its CC2420 model on the SPI),
// fed frames over the air from a second radio on the same medium:
//   CC2420 model (address recognition, RX FIFO, footer) -> driver (FIFOP, SPI reads) ->
//   net::decode_frame -> Flooder::on_receive (dedup, forward queue) -> slot and state
//   messages -> NodeApp's slot sync -> RobotBehavior::on_state and the game's decision.
// The robot also transmits (forwards, its own state), so the TX path runs too.
//
// Input: byte 0 picks the node: information level (bits 0-2, modulo 5), beacon image
// (bit 7) and game index 0..3 (bits 3-4) in a 2-against-2 game. Then records, each
//   gap (1 byte: the frame goes on air gap * 8 ms after the previous one ended)
//   n   (1 byte: bits 0-6 the length; bit 7 clear: n bytes of MPDU, the FCS appended
//        (n <= 125); bit 7 set: the n bytes (<= 127) are the whole MPDU, FCS as given)
//   the bytes
// At most 48 records and 16 s of simulated time per input. A sanitizer report, an uncaught
// exception or a hang is the failure. With FRAME_RX_LOG set, the node's UART log goes to stderr.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/experiment_config.hpp"
#include "core/node_config.hpp"
#include "native/cc2420_native.hpp"
#include "native/native_node.hpp"
#include "net/fcs.hpp"
#include "radio/cc2420_model.hpp"
#include "radio/medium.hpp"

namespace {

constexpr uint64_t kHz = 7372800;
constexpr uint64_t kCyclesPerMs = kHz / 1000;
constexpr uint8_t kChannel = 26;

struct Rig {
    explicit Rig(uint8_t pick)
        : medium(sim::MediumParams{}),
          node(pick & 0x80 ? core::Role::Beacon : core::Role::Robot, 0),
          radio(node),
          sender(sim::Cc2420Model::Env{[this] { return now_ns(); }, [](uint64_t) {}, nullptr}) {
        const uint8_t index = (pick >> 3) & 3;
        core::NodeConfig c = core::default_config(pick & 0x80 ? core::Role::Beacon : core::Role::Robot);
        c.node_id = pick & 0x80 ? 254 : uint16_t(1 + index);
        c.group = index < 2 ? game::Group::kEast : game::Group::kWest;
        c.level = core::InfoLevel((pick & 7) % 5);
        uint8_t block[core::kConfigSize];
        core::encode_config(c, block);
        node.write_eeprom(core::kConfigAddress, std::vector<uint8_t>(block, block + sizeof block));
        core::ExperimentConfig e = core::default_experiment();
        e.L = 5;
        e.k = 2;
        e.tau2 = 30;
        e.w2 = 20;
        e.n_east = 2;
        e.n_west = 2;
        e.game_index = index;
        e.queue_order = index & 1;
        e.start_slot = 1;
        uint8_t exp[core::kExperimentSize];
        core::encode_experiment(e, exp);
        node.write_eeprom(core::kExperimentAddress, std::vector<uint8_t>(exp, exp + sizeof exp));
        medium.attach(&radio.model(), sim::Position{0, 0});
        sender_id = medium.attach(&sender, sim::Position{5, 0});
        if (std::getenv("FRAME_RX_LOG")) node.on_uart_byte = [](uint8_t b, uint64_t) { std::fputc(b, stderr); };
    }

    uint64_t now_ns() const { return uint64_t((unsigned __int128)node.global_cycle() * 1000000000u / kHz); }
    void run_ms(uint64_t ms) { node.run_until(node.global_cycle() + ms * kCyclesPerMs); }

    // On air from now + 1 ms; runs the node to 1 ms past the frame's end.
    void send(std::vector<uint8_t> mpdu) {
        const uint64_t start = now_ns() + 1000000;
        const uint64_t air_ns = (cc2420::kSyncHeaderBytes + 1 + mpdu.size()) * 32000;
        medium.transmit(sender_id, start, std::move(mpdu), 0.0, kChannel);
        node.run_until(uint64_t((unsigned __int128)(start + air_ns) * kHz / 1000000000u) + 2 * kCyclesPerMs);
    }

    sim::Medium medium;
    sim::NativeNode node;
    sim::NativeCc2420 radio;
    sim::Cc2420Model sender;   // never powered: only the frames' source on the medium
    int sender_id = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    Rig rig(data[0]);
    rig.run_ms(20);   // boot: the radio is up and listening (a robot searches for the beacon)
    size_t i = 1;
    uint64_t gaps_ms = 0;
    for (int frames = 0; i + 2 <= size && frames < 48 && gaps_ms <= 16000; ++frames) {
        const uint8_t gap = data[i], n = data[i + 1];
        i += 2;
        const bool raw = n & 0x80;
        size_t len = n & 0x7F;
        if (!raw && len > 125) len = 125;
        if (len > size - i) len = size - i;
        std::vector<uint8_t> mpdu(data + i, data + i + len);
        i += len;
        if (!raw) {
            const uint16_t fcs = net::fcs16(mpdu.data(), uint8_t(mpdu.size()));
            mpdu.push_back(uint8_t(fcs));
            mpdu.push_back(uint8_t(fcs >> 8));
        }
        rig.run_ms(uint64_t(gap) * 8);
        gaps_ms += uint64_t(gap) * 8 + 6;
        rig.send(std::move(mpdu));
    }
    rig.run_ms(50);   // forwards and replies still due
    return 0;
}
