// The fleet key file (host-sim/provision/key_file.*) and the key block it puts into every
// alley node's EEPROM (provision/node_eeprom.*, the scenario's keys = "FILE"): every bad file
// names its file, line and key, and no message ever holds the key's digits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "provision/key_file.hpp"
#include "provision/node_eeprom.hpp"
#include "scenario/scenario.hpp"

namespace {

const char* const kDigits = "00112233445566778899aabbccddeeff";

std::string file_with(const std::string& fleet_lines) { return "# a fleet\n[fleet]\n" + fleet_lines; }

// The message parse_key_file throws for `text` (empty when it does not throw).
std::string error_of(const std::string& text) {
    try {
        sim::parse_key_file(text, "fleet.toml");
    } catch (const sim::ScenarioError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(KeyFile, ReadsKeyIndexAndLevel) {
    const sim::FleetKey k =
        sim::parse_key_file(file_with(std::string("key = \"") + kDigits + "\"\nkey_index = 7\nlevel = 1\n"), "f.toml");
    EXPECT_EQ(k.store.key_index, 7);
    EXPECT_EQ(k.store.level, 1);
    EXPECT_EQ(k.store.key[0], 0x00);
    EXPECT_EQ(k.store.key[1], 0x11);
    EXPECT_EQ(k.store.key[15], 0xFF);
    EXPECT_FALSE(k.demo);
    const sim::FleetKey d = sim::parse_key_file(file_with(std::string("key = \"") + kDigits + "\"\n"), "f.toml");
    EXPECT_EQ(d.store.key_index, 1);   // the defaults
    EXPECT_EQ(d.store.level, 5);
    const sim::FleetKey u = sim::parse_key_file(file_with("key = \"00112233445566778899AABBCCDDEEFF\"\n"), "f.toml");
    EXPECT_EQ(u.store.key[10], 0xAA);   // either case
}

TEST(KeyFile, TheDemoFileIsMarkedAndValid) {
    const sim::FleetKey k = sim::load_key_file(std::string(ALLEY_SOURCE_DIR) + "/scenarios/keys/demo.toml");
    EXPECT_TRUE(k.demo);
    EXPECT_EQ(k.store.key_index, 1);
    EXPECT_EQ(k.store.level, 5);
    EXPECT_EQ(k.store.key[0], 0xC0);
}

TEST(KeyFile, BadFilesNameFileLineAndKeyButNeverTheDigits) {
    struct Case {
        std::string text, want;
    };
    const std::string key = std::string("key = \"") + kDigits + "\"\n";
    const Case cases[] = {
        {file_with("key = \"0011\"\n"), "fleet.toml:3: fleet.key: must be 32 hex digits (16 bytes), not 4 characters"},
        {file_with("key = \"00112233445566778899aabbccddeegg\"\n"), "fleet.toml:3: fleet.key: character 31 is not a hex digit"},
        {file_with("key = 12\n"), "fleet.toml:3: fleet.key: must be a string of 32 hex digits"},
        {file_with("key = \"00000000000000000000000000000000\"\n"), "fleet.toml:3: fleet.key: is all zero"},
        {file_with("key_index = 1\n"), "fleet.toml: fleet.key: missing"},
        {file_with(key + "key_index = 0\n"), "fleet.toml:4: fleet.key_index: 0 is out of range [1, 255]"},
        {file_with(key + "key_index = 256\n"), "fleet.toml:4: fleet.key_index: 256 is out of range [1, 255]"},
        {file_with(key + "level = 4\n"), "fleet.toml:4: fleet.level: 4 is ENC without a MIC"},
        {file_with(key + "level = 0\n"), "fleet.toml:4: fleet.level: 0 is out of range [1, 7]"},
        {file_with(key + "level = 8\n"), "fleet.toml:4: fleet.level: 8 is out of range [1, 7]"},
        {file_with(key + "levle = 5\n"), "fleet.toml:4: fleet.levle: unknown key"},
        {file_with(key + "demo = 1\n"), "fleet.toml:4: fleet.demo: must be true or false"},
        {"[fleet]\n" + key + "[other]\nx = 1\n", "fleet.toml:3: other: unknown key"},
        {"key = \"" + std::string(kDigits) + "\"\n", "fleet.toml:1: key: unknown key"},
        {"", "fleet.toml: fleet: missing"},
        {file_with("key = \"" + std::string(kDigits) + "\n"), "fleet.toml:3: not valid TOML"},   // toml11 would quote the line
        {file_with(key + "# caf\xc3\xa9\n"), "fleet.toml:4: not a key file"},
    };
    for (const Case& c : cases) {
        const std::string got = error_of(c.text);
        EXPECT_NE(got.find(c.want), std::string::npos) << "got: " << got << "\nwant: " << c.want;
        EXPECT_EQ(got.find(kDigits), std::string::npos) << got;
        EXPECT_EQ(got.find("00112233"), std::string::npos) << got;
    }
}

TEST(KeyFile, AMissingFileIsNamed) {
    try {
        sim::load_key_file("/nonexistent/fleet.toml");
        FAIL() << "no error";
    } catch (const sim::ScenarioError& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/fleet.toml: cannot read the key file");
    }
}

TEST(KeyFile, TheScenarioKeysPathIsRelativeToTheScenario) {
    const std::string base = "name = \"k\"\n[[robot]]\nid = 1\ngroup = \"E\"\n";
    EXPECT_EQ(sim::parse_scenario(base, "dir/game.toml").keys, "");
    EXPECT_EQ(sim::parse_scenario("keys = \"keys/demo.toml\"\n" + base, "dir/game.toml").keys, "dir/keys/demo.toml");
    EXPECT_EQ(sim::parse_scenario("keys = \"/abs/k.toml\"\n" + base, "dir/game.toml").keys, "/abs/k.toml");
    try {
        sim::parse_scenario("keys = \"\"\n" + base, "dir/game.toml");
        FAIL() << "no error";
    } catch (const sim::ScenarioError& e) {
        EXPECT_STREQ(e.what(), "dir/game.toml:1: keys: an empty path");
    }
}

TEST(KeyFile, EveryAlleyNodeGetsTheKeyBlock) {
    sim::Scenario sc = sim::parse_scenario("name = \"k\"\n[[robot]]\nid = 1\ngroup = \"E\"\n[[robot]]\nid = 2\ngroup = \"W\"\n",
                                           "game.toml");
    for (const auto& n : sim::scenario_eeproms(sc, {})) {
        EXPECT_FALSE(n.key) << n.id;
        for (const auto& b : n.blocks()) EXPECT_NE(b.first, core::kKeyStoreAddress) << n.id;
    }
    sc.keys = std::string(ALLEY_SOURCE_DIR) + "/scenarios/keys/demo.toml";
    const auto nodes = sim::scenario_eeproms(sc, {});
    ASSERT_EQ(nodes.size(), 3u);   // two robots and the assistance node
    for (const auto& n : nodes) {
        const auto blocks = n.blocks();
        const auto it = std::find_if(blocks.begin(), blocks.end(), [](const auto& b) { return b.first == core::kKeyStoreAddress; });
        ASSERT_NE(it, blocks.end()) << n.id;
        ASSERT_EQ(it->second.size(), core::kKeyStoreSize);
        uint8_t raw[core::kKeyStoreSize];
        std::copy(it->second.begin(), it->second.end(), raw);
        core::KeyStore ks{};
        ASSERT_EQ(core::decode_key_store(raw, ks), core::KeyStatus::Ok) << n.id;
        EXPECT_EQ(ks.key[15], 0xCF);
        EXPECT_EQ(ks.level, 5);
    }
    sim::ProvisionOptions po;   // an explicit key (alley-eeprom fleet --keys) wins over the scenario's
    po.key = core::KeyStore{};
    po.key->key_index = 9;
    po.key->level = 1;
    EXPECT_EQ(sim::scenario_eeproms(sc, po).front().key->key_index, 9);
}
