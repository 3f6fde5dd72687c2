// Fuzz harness eeprom_blocks: the two EEPROM blocks every node reads at boot,
// core::decode_config (16 bytes at 0x0020) and core::decode_experiment (27 bytes at 0x0040).
// Input: byte 0 picks the block (bit 0: node block, else experiment block), whether the
// harness fixes the CRC (bit 1: so the fuzzer reaches the field checks) and the default role
// (bit 2); the block follows (short inputs are padded with 0xFF, as erased EEPROM reads).
// Properties, each an abort when broken:
//   - a block that decodes Ok has valid fields, and encoding what was decoded gives the same
//     bytes (the node block's reserved bytes 11-13 excepted: encode writes them as 0), which
//     decode to the same configuration again;
//   - a block that does not decode leaves the defaults in `out` (the node runs on them).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "core/crc16.hpp"
#include "core/experiment_config.hpp"
#include "core/node_config.hpp"

namespace {

void check(bool ok) {
    if (!ok) std::abort();
}

bool same(const core::NodeConfig& a, const core::NodeConfig& b) {
    return a.node_id == b.node_id && a.group == b.group && a.role == b.role && a.channel == b.channel &&
           a.level == b.level && a.pan_id == b.pan_id && a.tx_power == b.tx_power;
}

bool same(const core::ExperimentConfig& a, const core::ExperimentConfig& b) {
    return a.L == b.L && a.D == b.D && a.k == b.k && a.tau2 == b.tau2 && a.w2 == b.w2 && a.run_seed == b.run_seed &&
           a.n_east == b.n_east && a.n_west == b.n_west && a.game_index == b.game_index &&
           a.queue_order == b.queue_order && a.start_slot == b.start_slot && a.state_hops == b.state_hops;
}

void node_block(uint8_t (&in)[core::kConfigSize], bool fix_crc, core::Role role) {
    if (fix_crc) {
        const uint16_t crc = core::crc16_ccitt(in, 14);
        in[14] = uint8_t(crc);
        in[15] = uint8_t(crc >> 8);
    }
    core::NodeConfig c;
    const core::ConfigStatus st = core::decode_config(in, role, c);
    if (st != core::ConfigStatus::Ok) {
        check(same(c, core::default_config(role)));
        return;
    }
    check(core::config_fields_valid(c));
    uint8_t out[core::kConfigSize];
    core::encode_config(c, out);
    for (size_t i = 0; i < 11; ++i) check(out[i] == in[i]);   // the CRC differs when a reserved byte is not 0
    if (in[11] == 0 && in[12] == 0 && in[13] == 0) check(std::memcmp(out, in, sizeof out) == 0);
    core::NodeConfig again;
    check(core::decode_config(out, role, again) == core::ConfigStatus::Ok && same(again, c));
}

void experiment_block(uint8_t (&in)[core::kExperimentSize], bool fix_crc) {
    if (fix_crc) {
        const uint16_t crc = core::crc16_ccitt(in, 25);
        in[25] = uint8_t(crc);
        in[26] = uint8_t(crc >> 8);
    }
    core::ExperimentConfig c;
    const core::ExperimentStatus st = core::decode_experiment(in, c);
    if (st != core::ExperimentStatus::Ok) {
        check(same(c, core::default_experiment()));
        return;
    }
    check(core::experiment_fields_valid(c));
    uint8_t out[core::kExperimentSize];
    core::encode_experiment(c, out);
    check(std::memcmp(out, in, sizeof out) == 0);
    core::ExperimentConfig again;
    check(core::decode_experiment(out, again) == core::ExperimentStatus::Ok && same(again, c));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const uint8_t pick = data[0];
    ++data;
    --size;
    const core::Role role = pick & 4 ? core::Role::Beacon : core::Role::Robot;
    if (pick & 1) {
        uint8_t in[core::kConfigSize];
        std::memset(in, 0xFF, sizeof in);
        std::memcpy(in, data, size < sizeof in ? size : sizeof in);
        node_block(in, pick & 2, role);
    } else {
        uint8_t in[core::kExperimentSize];
        std::memset(in, 0xFF, sizeof in);
        std::memcpy(in, data, size < sizeof in ? size : sizeof in);
        experiment_block(in, pick & 2);
    }
    return 0;
}
