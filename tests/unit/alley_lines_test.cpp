// host-sim's reading of the nodes' UART lines (run/alley_lines.cpp): every boot banner's reset
// cause with its time, for robots and the assistance node, and the game slots a robot skipped
// or repeated in its slot records before its escape; and how summary.json/summary.txt say it.
#include <gtest/gtest.h>

#include <string>

#include "report/summary.hpp"
#include "run/alley.hpp"

namespace {

constexpr double kHz = sim::Timeline::kTimelineHz;

struct Lines {
    sim::Scenario sc;
    sim::Alley a;
    sim::AlleyRunOptions o;
    bool stop = false;
    Lines() {
        sc.name = "t";
        sc.robots.resize(1);
        sc.robots[0].id = 1;
        a.sc = &sc;
        a.n_robots = 1;
        a.res.robots.resize(1);
        a.res.robots[0].id = 1;
        a.last_x.assign(1, -1);
    }
    void robot(double t, const std::string& text) { sim::on_alley_line(a, line(t, 1, text), o, 0, stop); }
    void beacon(double t, const std::string& text) { sim::on_alley_line(a, line(t, 254, text), o, 1, stop); }
    static sim::LogLine line(double t, uint16_t id, const std::string& text) {
        return sim::LogLine{uint64_t(t * kHz), 0, id, text};
    }
    static std::string banner(const char* role, int id, const char* cause) {
        return std::string("alley ") + role + " fw 0.9 id=" + std::to_string(id) +
               " group=E role=" + role + " ch=26 pan=0xA11E level=STATE reset=" + cause + " cfg=ok";
    }
    void record(double t, int slot, int x) {
        robot(t, "slot " + std::to_string(slot) + " x=" + std::to_string(x) + " d=0 a=1 res=ok te=" + std::to_string(slot));
    }
};

TEST(AlleyLines, EveryBootWithItsCauseAndTime) {
    Lines l;
    l.robot(0.002, Lines::banner("robot", 1, "power-on"));
    l.beacon(0.003, Lines::banner("beacon", 254, "power-on"));
    l.robot(42.1, Lines::banner("robot", 1, "watchdog"));
    l.beacon(44.0, Lines::banner("beacon", 254, "external"));
    l.robot(50.0, "cfg: node block ok");   // not a banner
    const auto& r = l.a.res.robots[0].resets;
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].cause, "power-on");
    EXPECT_EQ(r[1].cause, "watchdog");
    EXPECT_NEAR(r[1].at_s, 42.1, 1e-6);
    ASSERT_EQ(l.a.res.beacon_resets.size(), 2u);
    EXPECT_EQ(l.a.res.beacon_resets[1].cause, "external");
    EXPECT_NEAR(l.a.res.beacon_resets[1].at_s, 44.0, 1e-6);
}

TEST(AlleyLines, SlotsSkippedOrRepeatedBeforeTheEscape) {
    Lines l;
    l.record(8, 1, 0);
    l.record(12, 2, 1);
    EXPECT_EQ(l.a.res.robots[0].slots_lost, 0);
    l.record(20, 4, 2);   // slot 3 skipped
    EXPECT_EQ(l.a.res.robots[0].slots_lost, 1);
    l.record(24, 4, 3);   // slot 4 again
    EXPECT_EQ(l.a.res.robots[0].slots_lost, 2);
    l.record(28, 5, 20);  // escapes (x = L)
    ASSERT_TRUE(l.a.res.robots[0].escaped);
    l.record(32, 5, 20);  // after the escape: not counted
    EXPECT_EQ(l.a.res.robots[0].slots_lost, 2);
}

TEST(AlleyLines, SummarySaysIt) {
    Lines l;
    l.robot(0.002, Lines::banner("robot", 1, "power-on"));
    l.beacon(0.003, Lines::banner("beacon", 254, "power-on"));
    l.beacon(41.9, Lines::banner("beacon", 254, "watchdog"));
    l.record(8, 1, 0);
    l.record(16, 3, 1);
    const sim::Json json = sim::summary_json(l.sc, 0, l.a.res, {sim::Json::object()});
    const sim::Json power_on = {{"at_s", 0.002}, {"cause", "power-on"}};
    EXPECT_EQ(json["robots"][0]["resets"], sim::Json::array({power_on})) << json;
    EXPECT_EQ(json["robots"][0]["slots_lost"], 1) << json;
    const sim::Json& assistance = json["assistance"];
    EXPECT_EQ(assistance["id"], 254) << json;
    EXPECT_EQ(assistance["resets"], sim::Json::array({{{"at_s", 0.003}, {"cause", "power-on"}},
                                                      {{"at_s", 41.9}, {"cause", "watchdog"}}}))
        << json;
    EXPECT_EQ(assistance["security"]["on"], false) << json;
    const std::string txt = sim::format_table(l.sc, l.a.res);
    EXPECT_NE(txt.find("assistance node 254 reset: watchdog at 41.9 s"), std::string::npos) << txt;
    EXPECT_NE(txt.find("robot 1 lost 1 game slot(s) to re-sync"), std::string::npos) << txt;
    EXPECT_EQ(txt.find("robot 1 reset:"), std::string::npos) << txt;   // only its power-on
}

// A node's security lines: the boot verdict and its last counters line go into summary.json.
TEST(AlleyLines, SecurityLinesGiveTheNodesCounters) {
    sim::SecurityCounts c;
    EXPECT_FALSE(sim::parse_security_line("slot 3", c));
    EXPECT_TRUE(sim::parse_security_line("security: on level 5 key 1", c));
    EXPECT_TRUE(c.on);
    EXPECT_TRUE(sim::parse_security_line(
        "sec on mic_fail=3 replay=1 unsecured=2 bad_key=5 bad_sec=6 bad_origin=4 exhausted=0 late=7", c));
    EXPECT_TRUE(c.on);   // kept from the boot line
    EXPECT_EQ(c.mic_fail, 3u);
    EXPECT_EQ(c.replay, 1u);
    EXPECT_EQ(c.unsecured, 2u);
    EXPECT_EQ(c.bad_key, 5u);
    EXPECT_EQ(c.bad_sec, 6u);
    EXPECT_EQ(c.bad_origin, 4u);
    EXPECT_EQ(c.late, 7u);
    const sim::Json counts = sim::security_json(c);
    EXPECT_EQ(counts["on"], true);
    EXPECT_EQ(counts["mic_fail"], 3);
    EXPECT_EQ(counts["replay"], 1);
    EXPECT_EQ(counts["stamp_late"], 7);
    EXPECT_TRUE(sim::parse_security_line("security: OFF (no key in EEPROM)", c));
    EXPECT_FALSE(c.on);
}

}  // namespace
