// The node firmware built for the host HAL, on host-sim's timeline beside the
// AVR images: the same application, its own state per node.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "native/native_node.hpp"
#include "fleet/simulation.hpp"
#include "world/alley_world.hpp"
#include "world/world_binding.hpp"

namespace {

constexpr double kHz = 7372800.0;

sim::NodeSetup robot(uint16_t id, const std::string& runner) {
    sim::NodeSetup s;
    s.runner = runner;
    s.elf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-robot.elf";
    s.node_id = id;
    core::NodeConfig c = core::default_config(core::Role::Robot);
    c.node_id = id;
    uint8_t block[core::kConfigSize];
    core::encode_config(c, block);
    s.eeprom_block.assign(block, block + core::kConfigSize);
    return s;
}

std::map<uint16_t, std::vector<sim::LogLine>> run(const std::vector<sim::NodeSetup>& nodes, double seconds) {
    sim::Simulation s(nodes, 1000);
    std::map<uint16_t, std::vector<sim::LogLine>> out;
    s.on_line = [&](const sim::LogLine& l) { out[l.node_id].push_back(l); };
    s.run(seconds);
    return out;
}

std::string without_id(std::string text, uint16_t id) {
    const std::string key = "id=" + std::to_string(id) + " ";
    const auto p = text.find(key);
    if (p != std::string::npos) text.replace(p, key.size(), "id=* ");
    return text;
}

}  // namespace

TEST(NativeNodes, RunTheSameApplicationAsTheAvrImage) {
    auto a = robot(1, "simavr"), n = robot(2, "native");
    a.uart_input.emplace_back(2.5, "reboot\n");
    n.uart_input.emplace_back(2.5, "reboot\n");
    const auto logs = run({a, n}, 5.0);
    const auto& la = logs.at(1);
    const auto& ln = logs.at(2);
    ASSERT_EQ(la.size(), ln.size());
    for (size_t i = 0; i < la.size(); ++i) {
        EXPECT_EQ(without_id(la[i].text, 1), without_id(ln[i].text, 2)) << i;
        // The AVR spends time booting (the radio's power-up and MANFID check) and in the 15 ms
        // watchdog reset; the native code takes no simulated time of its own.
        EXPECT_NEAR(la[i].cycle / kHz, ln[i].cycle / kHz, 0.05) << la[i].text;
    }
    EXPECT_NE(ln.back().text.find("hb 2"), std::string::npos);  // two heartbeats after the reboot at 2.5 s
}

TEST(NativeNodes, SeveralInOneProcessDoNotShareState) {
    // Node 2 reboots and node 3 hangs (its watchdog resets it); node 1 must not notice either.
    auto n1 = robot(1, "native"), n2 = robot(2, "native"), n3 = robot(3, "native");
    n2.uart_input.emplace_back(1.5, "reboot\n");
    n3.uart_input.emplace_back(1.5, "hang\n");
    sim::Simulation s({n1, n2, n3}, 1000);
    std::map<uint16_t, std::vector<std::string>> t;
    s.on_line = [&](const sim::LogLine& l) {
        // no radio attached: its error line; the robot application's boot lines (exp:, robot game)
        if (l.text.rfind("radio ", 0) != 0 && l.text.rfind("exp: ", 0) != 0 && l.text.rfind("robot game ", 0) != 0)
            t[l.node_id].push_back(l.text);
    };
    s.run(4.2);
    EXPECT_EQ(t[1], (std::vector<std::string>{
                        "alley robot fw 0.1.0 id=1 group=E role=robot ch=26 pan=0xa11e level=NOCOMM reset=power-on cfg=ok",
                        "hb 1", "hb 2", "hb 3", "hb 4"}));
    ASSERT_GE(t[2].size(), 4u);
    EXPECT_EQ(t[2][2], "rebooting");
    EXPECT_NE(t[2][3].find("id=2 ") , std::string::npos);
    EXPECT_NE(t[2][3].find("reset=watchdog"), std::string::npos);
    EXPECT_EQ(t[2].back(), "hb 2");  // counting again from the reboot at 1.5 s
    ASSERT_GE(t[3].size(), 4u);
    EXPECT_EQ(t[3][2], "hanging");
    EXPECT_NE(t[3][3].find("id=3 "), std::string::npos);
    EXPECT_NE(t[3][3].find("reset=watchdog"), std::string::npos);
    auto& native3 = dynamic_cast<sim::NativeNode&>(s.base(2));
    EXPECT_EQ(native3.boots(), 2u);
    EXPECT_EQ(dynamic_cast<sim::NativeNode&>(s.base(0)).boots(), 1u);
    EXPECT_THROW(s.node(0), sim::SimError);  // not a simavr node
}

TEST(NativeNodes, ACorruptBlockGivesTheSafeDefaultToo) {
    auto n = robot(1, "native");
    n.eeprom_block[5] ^= 0x80;
    const auto logs = run({n}, 0.5);
    ASSERT_GE(logs.at(1).size(), 2u);
    EXPECT_EQ(logs.at(1)[0].text, "cfg: bad-crc block at 0x0020, using safe defaults (unconfigured, no motion)");
}

TEST(NativeNodes, UnknownRunnerIsAClearError) {
    auto n = robot(1, "qemu");
    EXPECT_THROW(sim::Simulation({n}, 1000), sim::SimError);
}

TEST(NativeNodes, SkippedWhileAsleepTheyKeepTheTimelineAndWakeForInput) {
    // A native node asleep through a quantum is not run for it; between runs it still shows the
    // time reached, and UART input given later wakes it on time (not at its next timer).
    sim::Simulation s({robot(1, "native")}, 160);
    std::vector<sim::LogLine> lines;
    s.on_line = [&](const sim::LogLine& l) { lines.push_back(l); };
    s.run(1.3);
    auto& n = s.base(0);
    const uint64_t reached = uint64_t(1.3 * kHz);
    EXPECT_LE(n.global_cycle(), reached);
    EXPECT_GT(n.global_cycle() + sim::NativeNode::kCyclesPerTick, reached);
    n.inject_uart(uint64_t(1.5 * kHz), "reboot\n");
    s.run(2.0);
    const sim::LogLine* rebooting = nullptr;
    for (const auto& l : lines)
        if (l.text == "rebooting") rebooting = &l;
    ASSERT_NE(rebooting, nullptr);
    EXPECT_NEAR(rebooting->cycle / kHz, 1.5, 0.001);
}

TEST(NativeNodes, TheirRangerIsReadFromTheWorldWhenTheFirmwareSamples) {
    // Noise-free, a native robot's ADC0 follows the bodies without a binding tick in between.
    sim::Simulation s({robot(1, "native")}, 160);
    world::AlleyWorld w(world::WorldParams{});
    const int me = w.add_robot(1, world::Heading::East), other = w.add_robot(2, world::Heading::West);
    w.robot(me).place = w.robot(other).place = world::Place::InAlley;
    w.robot(me).x_mm = 2 * 450 + 225;
    w.robot(other).x_mm = 9 * 450 + 225;   // out of the ranger's reach
    world::WorldBinding binding(w);
    binding.attach(me, s.base(0));
    auto& device = dynamic_cast<sim::NativeNode&>(s.base(0)).device();
    const uint16_t far = device.adc_input(0);
    EXPECT_EQ(far, w.ir_millivolts(me));
    w.robot(other).x_mm = w.robot(me).x_mm + 300 + 200;   // 20 cm ahead
    const uint16_t near = device.adc_input(0);
    EXPECT_EQ(near, w.ir_millivolts(me));
    EXPECT_GT(near, far + 500);
}
