#include <gtest/gtest.h>

#include "scenario/scenario.hpp"

using sim::parse_scenario;
using sim::ScenarioError;

namespace {
// The error message parse_scenario gives for `text`, or "" if it parses.
std::string error_of(const std::string& text) {
    try {
        parse_scenario(text, "t.toml");
        return "";
    } catch (const ScenarioError& e) {
        return e.what();
    }
}
const char* kTwo = "[[robot]]\nid = 1\ngroup = \"E\"\n[[robot]]\nid = 2\ngroup = \"W\"\n";
}  // namespace

TEST(Scenario, ShippedExamplesLoad) {
    for (const char* name : {"testbed-3", "1v1", "3v3", "10v10"}) {
        const auto s = sim::load_scenario(std::string(ALLEY_SOURCE_DIR) + "/scenarios/" + name + ".toml");
        EXPECT_EQ(s.name, name);
        EXPECT_GE(s.robots.size(), 2u);
    }
    const auto t = sim::load_scenario(std::string(ALLEY_SOURCE_DIR) + "/scenarios/testbed-3.toml");
    ASSERT_EQ(t.robots.size(), 3u);
    EXPECT_EQ(t.robots[1].order, 1);  // the second eastbound robot queues behind the first
    EXPECT_EQ(t.robots[2].group, game::Group::kWest);
    EXPECT_EQ(t.robots[2].order, 0);
    EXPECT_EQ(t.robots[0].level, core::InfoLevel::State);
    EXPECT_EQ(t.tau_or_default(), 60);  // the contract's 3L
    EXPECT_EQ(t.w_or_default(), 40);
}

TEST(Scenario, Defaults) {
    const auto s = parse_scenario(kTwo, "t.toml");
    EXPECT_EQ(s.cells, 20);
    EXPECT_EQ(s.k, 10);
    EXPECT_EQ(s.sense_cells, 2);
    EXPECT_TRUE(s.radio.ideal);
    EXPECT_EQ(s.robots[0].runner, "simavr");
    EXPECT_EQ(s.robots[0].level, core::InfoLevel::NoComm);
}

// A [sweep] table is the grid of ./alley sweep (docs/sweep.md): one run reads the scenario without it.
TEST(Scenario, ASweepTableIsIgnoredByOneRun) {
    const auto with = parse_scenario(std::string("[sweep]\nseeds = \"1-20\"\n\"game.k\" = [2, 5]\ngame.D = [1]\n") + kTwo,
                                     "t.toml");
    const auto without = parse_scenario(kTwo, "t.toml");
    EXPECT_EQ(with.k, without.k);
    EXPECT_EQ(with.seed, without.seed);
    EXPECT_EQ(with.robots.size(), 2u);
    EXPECT_EQ(error_of(std::string("sweep = 3\n") + kTwo), "t.toml:1: sweep: must be a table ([sweep])");
}

TEST(Scenario, ErrorsNameTheLineAndTheKey) {
    EXPECT_EQ(error_of(std::string("seed = 3\n[alley]\ncels = 20\n") + kTwo), "t.toml:3: alley.cels: unknown key");
    EXPECT_EQ(error_of(std::string("[alley]\ncells = \"twenty\"\n") + kTwo), "t.toml:2: alley.cells: must be a number");
    EXPECT_EQ(error_of(std::string("[alley]\ncells = 1\n") + kTwo), "t.toml:2: alley.cells: 1 is out of range [2, 200]");
    EXPECT_EQ(error_of(std::string("[game]\nk = 2.5\n") + kTwo), "t.toml:2: game.k: must be a whole number");
    EXPECT_EQ(error_of("[[robot]]\nid = 1\ngroup = \"N\"\n"), "t.toml:3: robot[0].group: must be \"E\" or \"W\"");
    EXPECT_EQ(error_of("[[robot]]\nid = 1\ngroup = \"E\"\n[[robot]]\nid = 1\ngroup = \"W\"\n"),
              "t.toml:5: robot[1].id: id 1 is used twice");
    EXPECT_EQ(error_of("[[robot]]\nid = 1\ngroup = \"E\"\nlevel = \"SMART\"\n"),
              "t.toml:4: robot[0].level: 'SMART' is not one of RANDOM, RANDOM-C, NOCOMM, TYPES, STATE");
    EXPECT_EQ(error_of("[[robot]]\ngroup = \"E\"\n"), "t.toml:1: robot[0].id: missing");
    EXPECT_EQ(error_of("seed = 1\n"), "t.toml: robot: no robots: add [[robot]] tables");
    EXPECT_EQ(error_of(std::string("[alley]\nbody_mm = 500\n") + kTwo), "t.toml:2: alley.body_mm: a robot must be shorter than a cell");
    EXPECT_EQ(error_of(std::string("[radio]\ntx_power_dbm = 5\n") + kTwo),
              "t.toml:2: radio.tx_power_dbm: 5 is out of range [-25, 0]");
    EXPECT_EQ(error_of("[[robot]]\nid = 1\ngroup = \"E\"\norder = 1\n"),
              "t.toml:4: robot[0].order: group E has fewer robots than order 1 needs (orders run 0..n-1)");
    EXPECT_EQ(error_of(std::string("[network]\nbeacon_id = 2\n") + kTwo), "t.toml:1: network.beacon_id: collides with a robot id");
}

TEST(Scenario, BrokenTomlAndMissingFile) {
    const std::string e = error_of("seed = [1,\n");
    EXPECT_EQ(e.rfind("t.toml:", 0), 0u) << e;
    EXPECT_NE(e.find("not valid TOML"), std::string::npos) << e;
    EXPECT_THROW(sim::load_scenario("/nonexistent/x.toml"), ScenarioError);
}

// --set KEY=VALUE (alley-sim, ./alley sweep): dotted keys, array elements, every element.
TEST(Scenario, OverridesChangeKeysBeforeTheChecks) {
    const auto s = parse_scenario(kTwo, "t.toml",
                                  {"game.k=5", "radio.ideal=false", "robot.*.level=STATE", "robot.1.runner=native",
                                   "network.beacon_runner=native", "name=\"x\""});
    EXPECT_EQ(s.k, 5);
    EXPECT_FALSE(s.radio.ideal);
    EXPECT_EQ(s.robots[0].level, core::InfoLevel::State);
    EXPECT_EQ(s.robots[1].level, core::InfoLevel::State);
    EXPECT_EQ(s.robots[0].runner, "simavr");
    EXPECT_EQ(s.robots[1].runner, "native");
    EXPECT_EQ(s.beacon_runner, "native");
    EXPECT_EQ(s.name, "x");
    auto error = [](const std::vector<std::string>& sets) {
        try {
            parse_scenario(kTwo, "t.toml", sets);
            return std::string();
        } catch (const ScenarioError& e) {
            return std::string(e.what());
        }
    };
    EXPECT_EQ(error({"game.k=2000"}), "t.toml: game.k: 2000 is out of range [0, 1000] (a --set value)");
    EXPECT_EQ(error({"game.kk=1"}), "t.toml: game.kk: unknown key (a --set value)");
    EXPECT_EQ(error({"robot.2.level=STATE"}), "--set robot.2.level=STATE: '2': no such element (the array has 2)");
    EXPECT_EQ(error({"k"}), "--set k: expected KEY=VALUE");
    EXPECT_EQ(error({"network.beacon_runner=qemu"}),
              "t.toml: network.beacon_runner: must be \"simavr\" or \"native\" (a --set value)");
}

// TOML's nan and inf are floats like any other: every number field refuses them by name and line
// (they passed the range check before: NaN compares false with both bounds).
TEST(Scenario, NanAndInfAreRefusedInEveryNumberField) {
    const std::pair<const char*, const char*> fields[] = {
        {"", "time_limit_s"},        {"alley", "cell_mm"},         {"alley", "body_mm"},
        {"sensors", "ir_noise_mv"},  {"radio", "path_loss_exponent"}, {"radio", "reference_loss_db"},
        {"radio", "tx_power_dbm"},   {"radio", "extra_loss"},      {"game", "k"},
        {"", "seed"},                {"network", "channel"},       {"alley", "cells"}};
    for (const auto& [table, key] : fields) {
        for (const char* v : {"nan", "+inf", "-inf", "-nan"}) {
            const std::string head = *table ? std::string("[") + table + "]\n" : "";
            const std::string name = *table ? std::string(table) + "." + key : key;
            const std::string text = head + key + " = " + v + "\n" + kTwo;
            const std::string shown = std::string(v) == "+inf" ? "inf" : v;
            EXPECT_EQ(error_of(text), "t.toml:" + std::to_string(*table ? 2 : 1) + ": " + name +
                                          ": must be a finite number, not " + shown) << text;
        }
    }
}

// Inputs that crashed the previous TOML parser (toml++ 3.3.0: an assertion in parse_key, and
// __builtin_unreachable in its Unicode whitespace table for U+00A1..U+0499 after a blank):
// now a parse error with the line.
TEST(Scenario, InputsThatBrokeTheOldParserAreParseErrors) {
    EXPECT_EQ(error_of("[[[a]]\n"), "t.toml:1: not valid TOML: an invalid key appeared.");
    EXPECT_EQ(error_of("name = \"x\"\na = \xcf\xbd\n"), "t.toml:2: not valid TOML: bad format: unknown value appeared");
    EXPECT_EQ(error_of("a = 1 \xc3\xa9\n"), "t.toml:1: not valid TOML: invalid line format");
    const auto s = parse_scenario(std::string("name = \"\xcf\xbd \xc3\xa9\"\n") + kTwo, "t.toml");   // in a string: fine
    EXPECT_EQ(s.name, "\xcf\xbd \xc3\xa9");
}
