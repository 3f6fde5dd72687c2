// The AVR firmware images booting under simavr: ids from EEPROM, the safe
// default on a bad block, watchdog resets reported, deterministic logs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/node_config.hpp"
#include "fleet/simulation.hpp"
#include "world/alley_world.hpp"
#include "world/world_binding.hpp"

extern "C" {
#include <sim_avr.h>
#include <sim_io.h>
#include <avr_adc.h>
}

namespace {

const std::string kRobotElf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-robot.elf";
const std::string kBeaconElf = std::string(ALLEY_FIRMWARE_DIR) + "/alley-beacon.elf";
constexpr uint64_t kHz = 7372800;

sim::NodeSetup robot(uint16_t id, game::Group group = game::Group::kEast, uint64_t boot_delay = 0) {
    sim::NodeSetup s;
    s.elf = kRobotElf;
    s.node_id = id;
    core::NodeConfig c = core::default_config(core::Role::Robot);
    c.node_id = id;
    c.group = group;
    uint8_t block[core::kConfigSize];
    core::encode_config(c, block);
    s.eeprom_block.assign(block, block + core::kConfigSize);
    s.boot_delay_cycles = boot_delay;
    return s;
}

std::vector<sim::LogLine> run(const std::vector<sim::NodeSetup>& nodes, double seconds) {
    sim::Simulation s(nodes, 1000);
    std::vector<sim::LogLine> lines;
    s.on_line = [&](const sim::LogLine& l) { lines.push_back(l); };
    s.run(seconds);
    return lines;
}

std::vector<std::string> texts_of(const std::vector<sim::LogLine>& lines, uint16_t id) {
    std::vector<std::string> out;
    for (const auto& l : lines)
        if (l.node_id == id) out.push_back(l.text);
    return out;
}

bool has(const std::vector<std::string>& v, const std::string& needle) {
    for (const auto& s : v)
        if (s.find(needle) != std::string::npos) return true;
    return false;
}

// The HAL probe image (firmware/probes/hal_probe.cpp) as node 1.
sim::NodeSetup hal_probe() {
    sim::NodeSetup n;
    n.elf = std::string(ALLEY_FIRMWARE_DIR) + "/hal-probe.elf";
    n.node_id = 1;
    return n;
}
}  // namespace

TEST(Boot, ThreeNodesBootWithTheirOwnIds) {
    const auto lines = run({robot(1), robot(2, game::Group::kEast, 1000), robot(3, game::Group::kWest, 5000)}, 1.5);
    for (uint16_t id : {1, 2, 3}) {
        const auto t = texts_of(lines, id);
        ASSERT_FALSE(t.empty()) << "node " << id << " printed nothing";
        const std::string want = "alley robot fw 0.1.0 id=" + std::to_string(id) + " group=" + (id == 3 ? "W" : "E") +
                                 " role=robot ch=26 pan=0xa11e level=NOCOMM reset=power-on cfg=ok";
        EXPECT_EQ(t.front(), want);
        EXPECT_TRUE(has(t, "hb 1")) << "node " << id << " has no heartbeat";
    }
}

TEST(Boot, CorruptedEepromGivesTheSafeDefaultAndSaysSo) {
    auto bad = robot(2);
    bad.eeprom_block[9] ^= 0x01;  // one bit of the PAN id: the CRC no longer matches
    auto blank = robot(3);
    blank.eeprom_block.assign(core::kConfigSize, 0xFF);
    const auto lines = run({robot(1), bad, blank}, 0.5);
    const auto t2 = texts_of(lines, 2);
    ASSERT_GE(t2.size(), 2u);
    EXPECT_EQ(t2[0], "cfg: bad-crc block at 0x0020, using safe defaults (unconfigured, no motion)");
    EXPECT_NE(t2[1].find("id=65533 "), std::string::npos) << t2[1];
    EXPECT_NE(t2[1].find("cfg=default"), std::string::npos) << t2[1];
    const auto t3 = texts_of(lines, 3);
    ASSERT_GE(t3.size(), 1u);
    EXPECT_EQ(t3[0], "cfg: blank block at 0x0020, using safe defaults (unconfigured, no motion)");
    EXPECT_TRUE(has(texts_of(lines, 1), "cfg=ok"));
}

TEST(Boot, AHungNodeIsResetByTheWatchdogAndReportsIt) {
    auto n = robot(1);
    n.uart_input.emplace_back(1.0, "hang\n");
    const auto lines = run({n}, 4.5);
    std::vector<const sim::LogLine*> banners;
    uint64_t hang_at = 0;
    for (const auto& l : lines) {
        if (l.text.rfind("alley robot", 0) == 0) banners.push_back(&l);
        if (l.text == "hanging") hang_at = l.cycle;
    }
    ASSERT_EQ(banners.size(), 2u);
    EXPECT_NE(banners[0]->text.find("reset=power-on"), std::string::npos);
    EXPECT_NE(banners[1]->text.find("reset=watchdog"), std::string::npos);
    ASSERT_GT(hang_at, 0u);
    const double reset_after = double(banners[1]->cycle - hang_at) / kHz;
    EXPECT_GT(reset_after, 1.5);  // the watchdog is set to ~2 s, nothing kicks it while hung
    EXPECT_LT(reset_after, 2.5);
    // After the watchdog reset the node runs normally again (the watchdog was re-armed, not left at 16 ms).
    int heartbeats_after = 0;
    for (const auto& l : lines)
        if (l.cycle > banners[1]->cycle && l.text.rfind("hb ", 0) == 0) ++heartbeats_after;
    EXPECT_GE(heartbeats_after, 1);
}

// The watchdog is on after every kind of reset: a node hung after it is reset by the watchdog.
// After a watchdog reset the ATmega128 leaves the watchdog off (host-sim's WatchdogFix; simavr
// 1.6 alone keeps it at 16 ms): the image disables it in .init3 anyway and boot() enables it at
// ~2 s again, so a second hang is caught too.
TEST(Boot, WatchdogIsOnAfterEveryKindOfReset) {
    struct Cause {
        uint8_t flags;
        const char* name;
    };
    const Cause causes[] = {{0x01, "power-on"}, {0x02, "external"}, {0x04, "brown-out"}, {0x08, "watchdog"},
                            {0x10, "jtag"}};
    for (const Cause& c : causes) {
        auto n = robot(1);
        n.reset_flags = c.flags;
        n.uart_input.emplace_back(0.5, "hang\n");
        const auto t = texts_of(run({n}, 2.8), 1);
        std::vector<std::string> banners;
        for (const auto& l : t)
            if (l.rfind("alley robot", 0) == 0) banners.push_back(l);
        ASSERT_EQ(banners.size(), 2u) << c.name;
        EXPECT_NE(banners[0].find(std::string("reset=") + c.name + " "), std::string::npos) << banners[0];
        EXPECT_NE(banners[1].find("reset=watchdog "), std::string::npos) << banners[1];
    }
    // Twice in a row: the watchdog reset's own boot re-enables it.
    auto n = robot(1);
    n.uart_input.emplace_back(0.5, "hang\n");
    n.uart_input.emplace_back(3.0, "hang\n");
    const auto t = texts_of(run({n}, 5.3), 1);
    EXPECT_EQ(std::count_if(t.begin(), t.end(), [](const std::string& l) { return l.find("reset=watchdog ") != std::string::npos; }), 2);
}

TEST(Boot, RebootCommandIsAQuickWatchdogReset) {
    auto n = robot(1);
    n.uart_input.emplace_back(0.5, "reboot\n");
    const auto lines = run({n}, 1.0);
    const auto t = texts_of(lines, 1);
    const auto r = std::find(t.begin(), t.end(), "rebooting");   // after the banner and the radio line
    ASSERT_NE(r, t.end());
    ASSERT_NE(r + 1, t.end());
    EXPECT_NE(r[1].find("reset=watchdog"), std::string::npos);
}

TEST(Boot, ConsoleInputsGivenOutOfOrderArriveOnTime) {
    for (const char* runner : {"simavr", "native"}) {
        auto n = robot(1);
        n.runner = runner;
        n.uart_input.emplace_back(0.8, "info\n");
        n.uart_input.emplace_back(0.3, "info\n");   // earlier, given later
        const auto lines = run({n}, 1.0);
        std::vector<double> banners;
        for (const auto& l : lines)
            if (l.text.rfind("alley robot fw", 0) == 0) banners.push_back(double(l.cycle) / kHz);
        ASSERT_EQ(banners.size(), 3u) << runner;   // boot, 0.3 s, 0.8 s
        EXPECT_NEAR(banners[1], 0.3, 0.01) << runner;
        EXPECT_NEAR(banners[2], 0.8, 0.01) << runner;
    }
}

TEST(Boot, BeaconImageRunsTheSlots) {
    sim::NodeSetup b = robot(254);
    b.elf = kBeaconElf;
    core::NodeConfig c = core::default_config(core::Role::Beacon);
    c.node_id = 254;
    uint8_t block[core::kConfigSize];
    core::encode_config(c, block);
    b.eeprom_block.assign(block, block + core::kConfigSize);
    const auto t = texts_of(run({b}, 8.5), 254);
    ASSERT_FALSE(t.empty());
    EXPECT_EQ(t[0].rfind("alley beacon fw", 0), 0u) << t[0];
    EXPECT_TRUE(has(t, "role=beacon"));
    EXPECT_TRUE(has(t, "slot 0"));
    EXPECT_TRUE(has(t, "slot 2"));  // 4 s slots: 0 s, 4 s, 8 s
}

TEST(Boot, SameInputsSameLogs) {
    const std::vector<sim::NodeSetup> nodes = {robot(1, game::Group::kEast, 123), robot(2, game::Group::kWest, 4567)};
    const auto a = run(nodes, 3.0);
    const auto b = run(nodes, 3.0);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].cycle, b[i].cycle);
        EXPECT_EQ(a[i].text, b[i].text);
    }
}

// simavr's core runs on from one instruction to the next up to the next cycle timer or
// interrupt (AvrNode::set_run_on): the same run as one instruction a call, in far fewer calls.
TEST(Boot, InstructionsRunOnWithTheSameRunAsOneByOne) {
    struct Run {
        std::vector<sim::LogLine> lines;
        std::vector<uint64_t> sleep, cycle;
        uint64_t steps = 0;
    };
    auto run_with = [](bool run_on) {
        const std::vector<sim::NodeSetup> nodes = {robot(1, game::Group::kEast, 123), robot(2, game::Group::kWest, 4567)};
        sim::Simulation s(nodes, 1000);
        Run r;
        s.on_line = [&](const sim::LogLine& l) { r.lines.push_back(l); };
        for (size_t i = 0; i < nodes.size(); ++i) s.node(i).set_run_on(run_on);
        s.run(3.0);
        for (size_t i = 0; i < nodes.size(); ++i) {
            r.sleep.push_back(s.node(i).sleep_cycles());
            r.cycle.push_back(s.node(i).global_cycle());
            r.steps += s.node(i).steps();
        }
        return r;
    };
    const Run one = run_with(false), on = run_with(true);
    ASSERT_GE(one.lines.size(), 4u);
    ASSERT_EQ(one.lines.size(), on.lines.size());
    for (size_t i = 0; i < one.lines.size(); ++i) {
        EXPECT_EQ(one.lines[i].cycle, on.lines[i].cycle) << i;
        EXPECT_EQ(one.lines[i].text, on.lines[i].text) << i;
    }
    EXPECT_EQ(one.sleep, on.sleep);   // every cycle awake and asleep the same
    EXPECT_EQ(one.cycle, on.cycle);
    EXPECT_LT(on.steps * 2, one.steps) << "run-on: " << on.steps << " calls, one by one: " << one.steps;
}

TEST(Boot, LinesComeOutInTimeOrderAcrossNodes) {
    // A banner takes ~9 ms to send; a node that starts one just before another's
    // short line must still come first.
    const auto lines = run({robot(1, game::Group::kEast, 0), robot(2, game::Group::kEast, 7372), robot(3, game::Group::kWest, 36000)}, 2.5);
    ASSERT_GE(lines.size(), 9u);
    for (size_t i = 1; i < lines.size(); ++i) EXPECT_LE(lines[i - 1].cycle, lines[i].cycle) << i;
}

TEST(Boot, IdleFirmwareSleepsAlmostAllTheTime) {
    sim::Simulation s({robot(1)}, 1000);
    s.run(5.0);
    auto& n = s.node(0);
    const double awake = 1.0 - double(n.sleep_cycles()) / double(n.global_cycle());
    EXPECT_LT(awake, 0.02) << "a tickless idle node should be awake well under 2% of the time";
}

TEST(Boot, MissingOrForeignElfIsAClearError) {
    auto n = robot(1);
    n.elf = "/nonexistent/robot.elf";
    try {
        sim::Simulation s({n}, 1000);
        FAIL();
    } catch (const sim::SimError& e) {
        EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
    }
    const std::string junk = testing::TempDir() + "/junk.elf";
    std::ofstream(junk) << "this is not an ELF file";
    n.elf = junk;
    EXPECT_THROW(sim::Simulation({n}, 1000), sim::SimError);
}

TEST(SimavrWorkarounds, SpiBytesTakeSixteenCyclesNotOneHundredMicroseconds) {
    sim::NodeSetup n;
    n.elf = std::string(ALLEY_FIRMWARE_DIR) + "/spi-timing-probe.elf";
    n.node_id = 1;
    const auto lines = run({n}, 0.1);
    ASSERT_EQ(lines.size(), 1u);
    unsigned ticks = 0, hz = 0;
    ASSERT_EQ(std::sscanf(lines[0].text.c_str(), "spi 100 bytes in %u ticks of %u Hz", &ticks, &hz), 2) << lines[0].text;
    ASSERT_EQ(hz, 115200u);
    // 100 bytes at fosc/2 are 1600 cycles plus the loop: well under 1 ms (115 ticks).
    // Without the re-timing simavr 1.6 takes 100 us a byte: 10 ms (1152 ticks).
    EXPECT_LT(ticks, 60u) << lines[0].text;
    EXPECT_GE(ticks, 1600u * 115200 / kHz) << "faster than the SPI clock allows: " << lines[0].text;
}

TEST(SimavrWorkarounds, DrivenPinsHoldTheirLevel) {
    sim::Simulation s({robot(1)}, 1000);
    s.run(0.05);
    auto& n = s.node(0);
    constexpr uint16_t kPind = 0x30, kPortd = 0x32;
    n.drive_pin('D', 0, false);  // the bumper closes to ground
    s.run(0.1);
    EXPECT_EQ(n.avr()->data[kPind] & 1, 0);
    // A pull-up switched on later (PORTD bit set) must not lift a pin the world holds low.
    avr_t* avr = n.avr();
    auto& port_write = avr->io[AVR_DATA_TO_IO(kPortd)].w;  // as the firmware's OUT instruction does
    port_write.c(avr, kPortd, uint8_t(avr->data[kPortd] | 1), port_write.param);
    n.drive_pin('D', 1, true);
    s.run(0.15);
    EXPECT_EQ(n.avr()->data[kPind] & 1, 0);
    EXPECT_EQ(n.avr()->data[kPind] & 2, 2);
    EXPECT_THROW(n.drive_pin('H', 0, true), sim::SimError);
}

TEST(Boot, BrownOutResetIsReported) {
    auto n = robot(1);
    n.reset_flags = 0x04;  // BORF, as the brown-out detector leaves it
    const auto t = texts_of(run({n}, 0.2), 1);
    ASSERT_FALSE(t.empty());
    EXPECT_NE(t[0].find("reset=brown-out"), std::string::npos) << t[0];
}

TEST(AvrHal, AdcPwmEepromAndAlarmOnTheChip) {
    sim::Simulation s({hal_probe()}, 1000);
    std::vector<std::string> t;
    s.on_line = [&](const sim::LogLine& l) { t.push_back(l.text); };
    // 1234 mV on ADC0 before the firmware samples it (simavr samples when ADCL is read).
    avr_raise_irq(avr_io_getirq(s.node(0).avr(), AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0), 1234);
    s.run(0.005);  // the first lines are out, the 10 ms alarm is pending
    ASSERT_EQ(t.size(), 3u);
    const uint8_t* d = s.node(0).avr()->data;
    // Fast PWM on Timer1 (mode 5, non-inverting), duties in OCR1A/OCR1B, as the motor model will read them.
    constexpr uint16_t kTccr1a = 0x4F, kTccr1b = 0x4E, kOcr1al = 0x4A, kOcr1bl = 0x48, kPortc = 0x35;
    EXPECT_EQ(d[kTccr1a] & 0xF3, 0xA1);  // COM1A1 | COM1B1 | WGM10
    EXPECT_EQ(d[kTccr1b] & 0x18, 0x08);  // WGM12
    EXPECT_EQ(d[kTccr1b] & 0x07, 0x02);  // clk/8 while an output is connected (stopped otherwise)
    EXPECT_EQ(d[kOcr1al], 64);
    EXPECT_EQ(d[kOcr1bl], 200);
    // Now an object 30 cm ahead: the ranger reads 920 mV.
    avr_raise_irq(avr_io_getirq(s.node(0).avr(), AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0), 920);
    s.run(0.1);
    ASSERT_EQ(t.size(), 6u);
    unsigned mv = 0;
    ASSERT_EQ(std::sscanf(t[0].c_str(), "adc0 %u mV", &mv), 1) << t[0];
    EXPECT_NEAR(mv, 1234, 4);  // 10-bit steps of 3.2 mV at AVCC = 3.3 V
    EXPECT_EQ(t[1], "pwm 64 200");
    EXPECT_EQ(t[2], "eeprom 0x11 0x22 0x33");
    unsigned ticks = 0;
    ASSERT_EQ(std::sscanf(t[3].c_str(), "alarm after %u ticks", &ticks), 1) << t[3];
    EXPECT_GE(ticks, 1152u);  // 10 ms at 115200 ticks/s, never early
    EXPECT_LE(ticks, 1160u);
    unsigned status = 9, mm = 0;
    ASSERT_EQ(std::sscanf(t[4].c_str(), "range %u %u mm", &status, &mm), 2) << t[4];
    EXPECT_EQ(status, 0u);  // RangeStatus::Ok
    EXPECT_NEAR(mm, 300, 5);
    EXPECT_EQ(t[5], "motors forward 150");
    EXPECT_EQ(d[kPortc] & 0x0F, 0x05);  // IN1 high, IN2 low on both sides
    EXPECT_EQ(d[kOcr1al], 150);
    EXPECT_EQ(d[kOcr1bl], 150);
    EXPECT_EQ(s.node(0).read_eeprom(0x100, 3), (std::vector<uint8_t>{0x11, 0x22, 0x33}));
}

TEST(AvrHal, AnAdcSourceIsAskedWhenTheFirmwareReadsAdcl) {
    // sample_adc_from: no IRQ feeds ADC0; each conversion the firmware reads asks the source.
    sim::Simulation s({hal_probe()}, 1000);
    std::vector<std::string> t;
    s.on_line = [&](const sim::LogLine& l) { t.push_back(l.text); };
    uint16_t mv = 1234;
    int asked = 0;
    ASSERT_TRUE(s.node(0).sample_adc_from(0, [&] {
        ++asked;
        return mv;
    }));
    s.run(0.005);
    const int first = asked;
    EXPECT_GE(first, 1);
    mv = 920;   // an object 30 cm ahead, for the probe's second reading
    s.run(0.1);
    EXPECT_GT(asked, first);
    ASSERT_GE(t.size(), 5u);
    unsigned got = 0;
    ASSERT_EQ(std::sscanf(t[0].c_str(), "adc0 %u mV", &got), 1) << t[0];
    EXPECT_NEAR(got, 1234, 4);
    unsigned status = 9, mm = 0;
    ASSERT_EQ(std::sscanf(t[4].c_str(), "range %u %u mm", &status, &mm), 2) << t[4];
    EXPECT_EQ(status, 0u);
    EXPECT_NEAR(mm, 300, 5);
}

TEST(WorldInTheLoop, TheFirmwaresMotorDriveMovesTheRobotAndItsRangerSeesTheOpponent) {
    // hal-probe drives both motors forward at duty 150 after ~15 ms and keeps going.
    sim::Simulation s({hal_probe()}, 1000);
    world::AlleyWorld w(world::WorldParams{});
    const int me = w.add_robot(1, world::Heading::East);
    const int other = w.add_robot(2, world::Heading::West);
    w.robot(me).place = w.robot(other).place = world::Place::InAlley;
    w.robot(me).x_mm = 5 * 450 + 225;
    w.robot(other).x_mm = 8 * 450 + 225;  // parked three cells ahead, facing
    world::WorldBinding binding(w);
    binding.attach(me, s.node(0));
    s.on_quantum = [&](double, double dt) { binding.tick(dt); };
    s.run(1.0);
    const auto drive = world::WorldBinding::read_drive(s.node(0));
    EXPECT_EQ(drive.duty_left, 150);
    EXPECT_EQ(drive.dir_left, 1);
    EXPECT_EQ(drive.dir_right, 1);
    const double moved = w.robot(me).x_mm - (5 * 450 + 225);
    // ~0.98 s at the steady speed for duty 150, less the motor's time constant.
    const double expect = w.steady_speed_mm_s(150) * (1.0 - 0.016 - w.params().motor.time_constant_s);
    EXPECT_NEAR(moved, expect, 10);
    // The gap ahead shrank from 1050 mm into the ranger's reach; ADC0 carries its voltage.
    EXPECT_NEAR(w.gap_ahead_mm(me), 1050 - moved, 1e-6);
    s.run(6.5);  // 1050 mm at ~197 mm/s
    EXPECT_TRUE(w.robot(me).bumper || w.robot(me).contacts > 0) << "drove into the parked robot";
    // The bumper pin (PD0) reads low while touching.
    constexpr uint16_t kPind = 0x30;
    EXPECT_EQ(s.node(0).avr()->data[kPind] & 1, w.robot(me).bumper ? 0 : 1);
}
