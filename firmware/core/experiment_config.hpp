#pragma once
// The experiment block in EEPROM (second block, after the node block): the game
// parameters and the robot's identity in the game, so its decisions and its PCG32
// stream are the model runner's (tools/model) for the same run.
//   0 magic 0xE5   1 version
//   2 L            3 D             4 k (u16)       6 tau2 (u16, half-slots)   8 w2 (u16)
//  10 run seed (u64: the model's run seed, splitmix64(seed + run))
//  18 n_east      19 n_west       20 game index (east 0..n_east-1, then west)
//  21 queue order 22 start slot (u16: the beacon slot that is the game's slot 1)
//  24 state hops (how far a robot's state message is flooded; 1 when every robot is in range)
//  25 crc16-ccitt over bytes 0..24 (LE)
// A blank or broken block gives the contract's defaults (L=20, k=10, D=2, tau=3L, w=2L,
// one against one, seed 0) and the caller logs it. Plain logic, no HAL.
#include <stdint.h>

#include "hal/flash_string.hpp"

namespace core {

constexpr uint16_t kExperimentAddress = 0x0040;
// The most robots one game numbers: game::kMaxVehicles and the robot application's
// per-peer table (app/robot_behavior.hpp kMaxRobots) hold this many.
constexpr uint8_t kMaxGameRobots = 32;
constexpr uint8_t kExperimentSize = 27;
constexpr uint8_t kExperimentMagic = 0xE5;
constexpr uint8_t kExperimentVersion = 1;

struct ExperimentConfig {
    uint8_t L;
    uint8_t D;
    uint16_t k;
    uint16_t tau2;
    uint16_t w2;
    uint64_t run_seed;
    uint8_t n_east;
    uint8_t n_west;
    uint8_t game_index;
    uint8_t queue_order;
    uint16_t start_slot;
    uint8_t state_hops;
};

enum class ExperimentStatus : uint8_t { Ok = 0, Blank, BadMagic, BadVersion, BadCrc, BadField };

ExperimentConfig default_experiment();
bool experiment_fields_valid(const ExperimentConfig& c);
void encode_experiment(const ExperimentConfig& c, uint8_t (&out)[kExperimentSize]);
ExperimentStatus decode_experiment(const uint8_t (&in)[kExperimentSize], ExperimentConfig& out);
hal::FlashStr experiment_status_name(ExperimentStatus s);

}  // namespace core
