// The experiment block in EEPROM (core/experiment_config): round trip, CRC, defaults, bounds.
#include <gtest/gtest.h>

#include "core/experiment_config.hpp"

namespace {
core::ExperimentConfig sample() {
    core::ExperimentConfig c = core::default_experiment();
    c.L = 12;
    c.k = 5;
    c.D = 2;
    c.tau2 = 70;
    c.w2 = 48;
    c.run_seed = 0x0123456789ABCDEFULL;
    c.n_east = 2;
    c.n_west = 1;
    c.game_index = 2;
    c.queue_order = 0;
    c.start_slot = 7;
    c.state_hops = 1;
    return c;
}
}  // namespace

TEST(ExperimentConfig, RoundTrip) {
    uint8_t b[core::kExperimentSize];
    core::encode_experiment(sample(), b);
    core::ExperimentConfig out;
    ASSERT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::Ok);
    EXPECT_EQ(out.L, 12);
    EXPECT_EQ(out.k, 5);
    EXPECT_EQ(out.tau2, 70);
    EXPECT_EQ(out.w2, 48);
    EXPECT_EQ(out.run_seed, 0x0123456789ABCDEFULL);
    EXPECT_EQ(out.game_index, 2);
    EXPECT_EQ(out.start_slot, 7);
    EXPECT_EQ(out.state_hops, 1);
}

TEST(ExperimentConfig, BrokenBlocksGiveThePapersDefaults) {
    uint8_t b[core::kExperimentSize];
    core::ExperimentConfig out;
    for (auto& x : b) x = 0xFF;
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::Blank);
    EXPECT_EQ(out.L, 20);
    EXPECT_EQ(out.k, 10);
    EXPECT_EQ(out.tau2, 120);
    EXPECT_EQ(out.w2, 80);
    core::encode_experiment(sample(), b);
    b[12] ^= 1;  // a seed bit
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadCrc);
    EXPECT_EQ(out.run_seed, 0u);
    core::encode_experiment(sample(), b);
    b[1] = 9;
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadVersion);
    core::ExperimentConfig c = sample();
    c.game_index = 3;  // only 3 vehicles: 0..2
    core::encode_experiment(c, b);
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadField);
    c = sample();
    c.state_hops = 0;
    core::encode_experiment(c, b);
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadField);
    c = sample();
    c.w2 = 0;
    core::encode_experiment(c, b);
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadField);
}

TEST(ExperimentConfig, AGameNumbersUpToKMaxGameRobots) {
    // 10 vs 10 and more: one place for the limit, which the game and the robot's peer table follow.
    core::ExperimentConfig c = sample();
    c.n_east = core::kMaxGameRobots / 2;
    c.n_west = core::kMaxGameRobots - c.n_east;
    c.game_index = uint8_t(core::kMaxGameRobots - 1);
    EXPECT_TRUE(core::experiment_fields_valid(c));
    c.n_west = uint8_t(c.n_west + 1);
    EXPECT_FALSE(core::experiment_fields_valid(c));
    EXPECT_GE(core::kMaxGameRobots, 20);
}

TEST(ExperimentConfig, TheRobotCountDoesNotWrapAt256) {
    // 134 + 140 = 274 robots: as uint8_t it was 18 and the block was accepted.
    core::ExperimentConfig c = sample();
    c.n_east = 134;
    c.n_west = 140;
    c.game_index = 5;
    c.queue_order = 5;
    EXPECT_FALSE(core::experiment_fields_valid(c));
    uint8_t b[core::kExperimentSize];
    core::encode_experiment(c, b);
    core::ExperimentConfig out;
    EXPECT_EQ(core::decode_experiment(b, out), core::ExperimentStatus::BadField);
}
