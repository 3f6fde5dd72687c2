// The radio in the loop: the real firmware images under simavr, each with a
// CC2420 model on one radio medium (host-sim RadioWorld).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "fleet/radio_world.hpp"
#include "fleet/simulation.hpp"

namespace {

const std::string kRobotElf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-robot.elf";
const std::string kBeaconElf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-beacon.elf";
constexpr uint64_t kHz = 7372800;
constexpr uint16_t kBeacon = 254;

sim::NodeSetup node(uint16_t id, uint64_t boot_delay_us = 0) {
    sim::NodeSetup s;
    const bool beacon = id == kBeacon;
    s.elf = beacon ? kBeaconElf : kRobotElf;
    s.node_id = id;
    core::NodeConfig c = core::default_config(beacon ? core::Role::Beacon : core::Role::Robot);
    c.node_id = id;
    uint8_t block[core::kConfigSize];
    core::encode_config(c, block);
    s.eeprom_block.assign(block, block + core::kConfigSize);
    s.boot_delay_cycles = boot_delay_us * kHz / 1000000;
    return s;
}

struct RadioRun {
    std::unique_ptr<sim::Simulation> sim;
    std::unique_ptr<sim::RadioWorld> radio;
    std::vector<sim::LogLine> lines;

    RadioRun(std::vector<sim::NodeSetup> nodes, std::vector<sim::Position> pos, uint64_t seed = 1) {
        sim = std::make_unique<sim::Simulation>(nodes, 160);
        sim->on_line = [this](const sim::LogLine& l) { lines.push_back(l); };
        sim::RadioSetup rs;
        rs.medium.seed = seed;
        rs.positions = std::move(pos);
        radio = std::make_unique<sim::RadioWorld>(*sim, rs);
    }
    void run(double s) { sim->run(s); }

    std::vector<const sim::LogLine*> find(uint16_t id, const std::string& needle) const {
        std::vector<const sim::LogLine*> out;
        for (const auto& l : lines)
            if (l.node_id == id && l.text.find(needle) != std::string::npos) out.push_back(&l);
        return out;
    }
    static double t(const sim::LogLine* l) { return double(l->cycle) / kHz; }
};

TEST(Radio, TwoNodesExchangeFrames) {
    RadioRun r({node(1), node(kBeacon, 3000)}, sim::RadioWorld::line(2, 20));
    r.sim->node(0).inject_uart(uint64_t(4.3 * kHz), "probe\n");
    r.run(4.6);
    EXPECT_EQ(r.find(1, "radio ok cc2420").size(), 1u);
    EXPECT_EQ(r.find(kBeacon, "radio ok cc2420").size(), 1u);
    EXPECT_EQ(r.find(1, "flood rx o=254 s=0 h=1").size(), 1u);   // the beacon's slot message
    EXPECT_EQ(r.find(kBeacon, "clock ").size(), 0u);   // powered on: it leads at once, as ever
    EXPECT_EQ(r.find(1, "sync slot 0 acquired").size(), 1u);
    EXPECT_EQ(r.find(1, "flood tx probe seq=0").size(), 1u);
    EXPECT_EQ(r.find(kBeacon, "flood rx o=1 s=0 h=1").size(), 1u);   // and back
    EXPECT_GE(r.radio->radio(0).counters().tx_frames, 1u);
    EXPECT_GE(r.radio->radio(1).counters().rx_ok, 1u);
}

// Ten nodes 40 m apart (a neighbour at -88 dBm, the next one at -97 dBm,
// below the -95 dBm sensitivity): the beacon at one end floods its slot
// message; every robot delivers each one exactly once, after as many hops as
// it is away, inside the communication window.
TEST(Radio, LineOfTenFloodsEachMessageOnceWithinTheWindow) {
    std::vector<sim::NodeSetup> nodes;
    for (uint16_t id = 1; id <= 9; ++id) nodes.push_back(node(id, id * 1000));
    nodes.push_back(node(kBeacon));
    RadioRun r(nodes, sim::RadioWorld::line(10, 40));
    EXPECT_LT(r.radio->medium().rx_power_dbm(0, 2, 0), r.radio->medium().params().sensitivity_dbm);
    EXPECT_GT(r.radio->medium().rx_power_dbm(0, 1, 0), r.radio->medium().params().sensitivity_dbm);
    r.run(12.5);
    for (uint16_t seq = 0; seq <= 3; ++seq) {
        const auto tx = r.find(kBeacon, "flood tx slot=" + std::to_string(seq) + " seq=" + std::to_string(seq));
        ASSERT_EQ(tx.size(), 1u) << seq;
        const auto slot = r.find(kBeacon, "slot " + std::to_string(seq));
        ASSERT_FALSE(slot.empty());
        const double window_end = RadioRun::t(slot[0]) + 1.0;
        for (uint16_t id = 1; id <= 9; ++id) {
            const auto rx = r.find(id, "flood rx o=254 s=" + std::to_string(seq) + " ");
            ASSERT_EQ(rx.size(), 1u) << "node " << id << " seq " << seq;
            const unsigned hops = 10u - id;   // node 9 is the beacon's neighbour
            EXPECT_NE(rx[0]->text.find(" h=" + std::to_string(hops) + " "), std::string::npos) << rx[0]->text;
            EXPECT_LT(RadioRun::t(rx[0]), window_end) << rx[0]->text;
            EXPECT_GT(RadioRun::t(rx[0]), RadioRun::t(tx[0]));
        }
    }
    // Every robot synchronised and is in step with the beacon.
    for (uint16_t id = 1; id <= 9; ++id) EXPECT_EQ(r.find(id, "sync lost").size(), 0u) << id;
    // The slot clocks agree along the line: slot 3 starts within 0.8 ms on all
    // robots (each hop adds ~45 us; it was ~250 us when the time stamp was
    // taken before the AVR's divisions instead of at the strobe).
    double first = 1e9, last = 0;
    for (uint16_t id = 1; id <= 9; ++id)
        for (auto* l : r.find(id, "slot 3"))
            if (l->text == "slot 3") {
                first = std::min(first, RadioRun::t(l));
                last = std::max(last, RadioRun::t(l));
            }
    ASSERT_LT(first, 1e9);
    EXPECT_LT(last - first, 0.0008);
    // Lock-step held: no node ran past a quantum's end by more than an instruction.
    // (A one-shot stop timer used to let a SLEEP at the quantum's end jump to the
    // node's next timer, 0.4 s ahead, and frames were delivered that late.)
    for (size_t i = 0; i < r.sim->size(); ++i) EXPECT_LE(r.sim->node(i).max_overshoot(), 8u) << i;
}

// A -- B -- C with A and C out of each other's range: they cannot defer to
// each other, so frames sent at the same moment collide at B; the flood's repeats
// (net/flood.hpp: A and C hear no forward from B) deliver them anyway. Neighbours
// that hear each other defer (CCA busy) and their frames get through.
TEST(Radio, HiddenTerminalsCollideAndCsmaSeparatesNeighbours) {
    RadioRun r({node(1), node(2), node(3)}, sim::RadioWorld::line(3, 40));
    for (int round = 0; round < 6; ++round) {
        const uint64_t at = uint64_t((1.0 + 0.25 * round) * kHz);
        r.sim->node(0).inject_uart(at, "probe\n");
        r.sim->node(2).inject_uart(at, "probe\n");
    }
    r.run(3.0);
    const auto& mid = r.radio->medium().counters(1);
    EXPECT_GE(mid.collisions, 1u) << "hidden terminals never collided";
    const size_t hidden_ok = r.find(2, "flood rx o=1 ").size() + r.find(2, "flood rx o=3 ").size();
    EXPECT_GE(hidden_ok, 11u) << "the repeats did not repair the collisions";
    std::printf("hidden pair: %zu of 12 probes reached the middle, %llu collisions there\n", hidden_ok,
                (unsigned long long)mid.collisions);
    // Now 1 and 2, neighbours, at the same moments.
    for (int round = 0; round < 6; ++round) {
        const uint64_t at = uint64_t((3.5 + 0.25 * round) * kHz);
        r.sim->node(0).inject_uart(at, "probe\n");
        r.sim->node(1).inject_uart(at, "probe\n");
    }
    r.sim->node(0).inject_uart(uint64_t(5.4 * kHz), "radio\n");
    r.sim->node(1).inject_uart(uint64_t(5.4 * kHz), "radio\n");
    r.run(5.6);
    // Each of 1's six later probes (seq 6..11 after the six hidden ones) and 2's six (seq 0..5).
    size_t one_to_two = 0, two_to_one = 0;
    for (int s = 6; s < 12; ++s) one_to_two += r.find(2, "flood rx o=1 s=" + std::to_string(s) + " ").size();
    for (int s = 0; s < 6; ++s) two_to_one += r.find(1, "flood rx o=2 s=" + std::to_string(s) + " ").size();
    std::printf("neighbours: %zu of 12 probes delivered\n", one_to_two + two_to_one);
    // CSMA separates them unless both draw the same first backoff (1 in 8), and the repeats
    // cover most of those.
    EXPECT_GE(one_to_two + two_to_one, 10u) << one_to_two << " + " << two_to_one;
    const auto rep1 = r.find(1, "radio tx=");
    const auto rep2 = r.find(2, "radio tx=");
    ASSERT_EQ(rep1.size(), 1u);
    ASSERT_EQ(rep2.size(), 1u);
    auto cca = [](const std::string& s) { return std::stoi(s.substr(s.find("cca=") + 4)); };
    EXPECT_GE(cca(rep1[0]->text) + cca(rep2[0]->text), 1) << rep1[0]->text << " / " << rep2[0]->text;
}

// The beacon goes silent for three slots: the robot (id 1: it takes over after one window
// without a slot message) keeps its slots on its own clock, in step with the beacon's, leads
// the clock (stand-in slot messages) while the beacon is not heard, and steps down when it is.
TEST(Radio, RobotKeepsSlotSyncThroughLostBeacons) {
    RadioRun r({node(1), node(kBeacon, 7000)}, sim::RadioWorld::line(2, 20));
    r.run(5.0);
    r.radio->medium().set_link_loss(1, 0, 1.0);   // beacon -> robot cut
    r.run(17.0);
    r.radio->medium().set_link_loss(1, 0, 0.0);
    r.run(21.5);
    for (int s : {1, 2, 3, 4, 5}) {
        const auto b = r.find(kBeacon, "slot " + std::to_string(s));
        const auto m = r.find(1, "slot " + std::to_string(s));
        ASSERT_FALSE(b.empty());
        ASSERT_FALSE(m.empty()) << "robot lost slot " << s;
        const double tb = RadioRun::t(b[0]);
        double tm = -1;
        for (auto* l : m)
            if (l->text == "slot " + std::to_string(s)) tm = RadioRun::t(l);
        EXPECT_NEAR(tm, tb, 0.002) << "slot " << s;
    }
    EXPECT_EQ(r.find(1, "clock holdover slot 2").size(), 1u);
    EXPECT_EQ(r.find(1, "sync lost slot 2: own clock, 1 missed").size(), 1u);
    EXPECT_EQ(r.find(1, "clock take-over slot 3").size(), 1u);
    EXPECT_EQ(r.find(1, "flood tx slot=3 ").size(), 1u);
    EXPECT_EQ(r.find(1, "flood tx slot=4 ").size(), 1u);
    EXPECT_EQ(r.find(1, "sync lost").size(), 1u);   // leading, it misses nothing
    // The beacon hears the stand-in's messages (its link to the robot was never cut) and
    // keeps leading: the assistance node outranks a robot.
    EXPECT_EQ(r.find(kBeacon, "flood rx o=1 ").size(), 2u);
    EXPECT_EQ(r.find(kBeacon, "clock ").size(), 0u);   // no step-down, no rejoin
    // Heard again in slot 5: the robot steps down (no slot message of its own) and follows.
    EXPECT_EQ(r.find(1, "clock from 254 slot 5").size(), 1u);
    EXPECT_EQ(r.find(1, "sync slot 5 corr=").size(), 1u);
    EXPECT_EQ(r.find(1, "flood tx slot=5 ").size(), 0u);
}

// The radio is on in the communication window and off in the movement phase, on
// the beacon and on a robot that waits or moves on its own; only a robot that
// follows the robot of the cell ahead into its cell, or whose move failed, listens
// there (a failed move is said by radio: app/robot/messages.hpp, and
// robots.match-model-move-failed.native). (Its first 8.5 s after power-on the beacon
// listens on for a running clock: from slot 3 on it is off in the movement phase.)
TEST(Radio, RadioIsOffOutsideTheCommunicationWindow) {
    RadioRun r({node(1), node(2, 2000), node(kBeacon, 5000)}, sim::RadioWorld::grid(3, 20));
    r.run(4.5);   // slot 1's window: 4.0x .. 5.0x s
    for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(r.radio->radio(i).rf_on()) << i;
    for (double t : {5.5, 6.5, 7.5}) {   // its movement phase
        r.run(t);
        for (size_t i = 0; i < 2; ++i) EXPECT_FALSE(r.radio->radio(i).rf_on()) << i << " at " << t;
        EXPECT_TRUE(r.radio->radio(2).rf_on()) << "the beacon, listening on after power-on, at " << t;
    }
    r.run(8.5);
    for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(r.radio->radio(i).rf_on()) << i;
    bool moved = false;
    for (double t : {13.5, 14.5, 15.5}) {   // slot 3's movement phase
        r.run(t);
        for (size_t i = 0; i < 2; ++i)   // driving half a second in
            if (t == 13.5 && r.sim->node(i).motor_outputs().duty[0] > 0) moved = true;
        for (size_t i = 0; i < 3; ++i) EXPECT_FALSE(r.radio->radio(i).rf_on()) << i << " at " << t;
    }
    EXPECT_TRUE(moved) << "no robot moved in slot 3";
    r.run(16.5);   // the next window: every radio on
    for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(r.radio->radio(i).rf_on()) << i;
}

// Native nodes (the firmware built for the host HAL) get the same CC2420
// model: a line of ten native robots with a simavr beacon floods as the
// simavr line does.
TEST(Radio, NativeRobotsFloodLikeSimavrOnes) {
    std::vector<sim::NodeSetup> nodes;
    for (uint16_t id = 1; id <= 9; ++id) {
        nodes.push_back(node(id, id * 1000));
        nodes.back().runner = "native";
    }
    nodes.push_back(node(kBeacon));
    RadioRun r(nodes, sim::RadioWorld::line(10, 40));
    r.run(8.5);
    for (uint16_t seq = 0; seq <= 2; ++seq)
        for (uint16_t id = 1; id <= 9; ++id) {
            const auto rx = r.find(id, "flood rx o=254 s=" + std::to_string(seq) + " ");
            ASSERT_EQ(rx.size(), 1u) << "node " << id << " seq " << seq;
            EXPECT_NE(rx[0]->text.find(" h=" + std::to_string(10 - id) + " "), std::string::npos) << rx[0]->text;
        }
    for (uint16_t id = 1; id <= 9; ++id) EXPECT_EQ(r.find(id, "sync lost").size(), 0u) << id;
}

TEST(Radio, SameSeedSameRun) {
    auto go = [] {
        RadioRun r({node(1), node(2, 1500), node(kBeacon, 400)}, sim::RadioWorld::grid(3, 30), 42);
        r.run(4.5);
        std::string all;
        for (const auto& l : r.lines) all += std::to_string(l.cycle) + " " + l.text + "\n";
        return all;
    };
    EXPECT_EQ(go(), go());
}

}  // namespace
