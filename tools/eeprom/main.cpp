// alley-eeprom: the EEPROM a node boots from, for avrdude and back. `make` writes one node
// block, `fleet` the blocks of every node of a scenario (with its roster), `dump` decodes an
// image (and says which scenario node it is), `diff` compares a read-back with the expected
// image. Uses the firmware's own encoders and decoders (firmware/core).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "alley_version.hpp"
#include "eeprom_fields.hpp"
#include "eeprom_image.hpp"
#include "fleet.hpp"
#include "provision/key_file.hpp"

namespace {

constexpr const char* kExitStatus =
    "Exit status: 0 ok; 1 the image does not hold what it should (a block blank, corrupt or different);\n"
    "2 usage error or bad input file (the message names the file, line and field).";

struct Options {
    eeprom::ConfigInput in;
    std::string out_path, format = "ihex", file, other, scenario, roster, level, keys;
    uint64_t run = 0;
    std::optional<uint32_t> counter_start;
    bool json = false;
};

int do_make(const Options& o) {
    const core::NodeConfig cfg = eeprom::parse_config(o.in);
    std::string bytes;
    if (o.format == "ihex") {
        bytes = eeprom::to_intel_hex(cfg);
    } else {
        const auto raw = eeprom::to_raw(cfg);
        bytes.assign(raw.begin(), raw.end());
    }
    if (o.out_path == "-") {
        std::fwrite(bytes.data(), 1, bytes.size(), stdout);
        return 0;
    }
    std::ofstream f(o.out_path, std::ios::binary);
    if (!f || !f.write(bytes.data(), std::streamsize(bytes.size())) || !f.flush()) {
        std::fprintf(stderr, "alley-eeprom: cannot write '%s'\n", o.out_path.c_str());
        return 1;
    }
    std::fprintf(stderr, "alley-eeprom: %s -> %s\n", eeprom::describe(cfg).c_str(), o.out_path.c_str());
    return 0;
}

sim::ProvisionOptions provision_options(const Options& o) {
    sim::ProvisionOptions po;
    po.run = o.run;
    if (!o.level.empty()) {
        eeprom::ConfigInput in;
        in.id = "1";
        in.level = o.level;
        po.level = eeprom::parse_config(in).level;
    }
    if (!o.keys.empty()) po.key = sim::load_key_file(o.keys).store;
    po.counter_start = o.counter_start;
    return po;
}

void print_blocks(const eeprom::Decoded& d) {
    std::string hex;
    for (uint8_t b : d.raw) hex += fmt::format("{:02x} ", b);
    std::printf("node block @0x%04x: %s\n", unsigned(core::kConfigAddress), hex.c_str());
    std::printf("  status: %s\n", core::status_name(d.status).p);
    if (d.status == core::ConfigStatus::Ok) std::printf("  config: %s\n", eeprom::describe(d.config).c_str());
    else std::printf("  the node would boot on safe defaults: %s\n", eeprom::describe(d.config).c_str());
    hex.clear();
    for (uint8_t b : d.experiment_raw) hex += fmt::format("{:02x} ", b);
    std::printf("experiment block @0x%04x: %s\n", unsigned(core::kExperimentAddress), hex.c_str());
    std::printf("  status: %s\n", core::experiment_status_name(d.experiment_status).p);
    if (d.experiment_status == core::ExperimentStatus::Ok)
        std::printf("  game: %s\n", eeprom::describe_experiment(d.experiment).c_str());
    std::printf("key: %s\n", eeprom::describe_key(d).c_str());   // block 0x0300: never its bytes
}

// Which node of the scenario the image belongs to, and whether it holds exactly that node's blocks.
int identify(const Options& o, const eeprom::Decoded& d, nlohmann::json& j) {
    const eeprom::Fleet f = eeprom::plan_fleet(o.scenario, "", provision_options(o));
    std::string what;
    int rc = 1;
    const eeprom::FleetNode* match = nullptr;
    for (const auto& n : f.nodes)
        if (d.status == core::ConfigStatus::Ok && n.eeprom.id == d.config.node_id) match = &n;
    if (!match) {
        what = d.status == core::ConfigStatus::Ok
                   ? fmt::format("node id {} is not a node of scenario '{}'", d.config.node_id, f.scenario.name)
                   : fmt::format("the node block is {}: no node of scenario '{}'", core::status_name(d.status).p,
                                 f.scenario.name);
        j["scenario_node"] = nullptr;
    } else {
        const auto want = eeprom::decode_image(eeprom::blocks_image(match->eeprom.blocks()));
        const auto diffs = eeprom::differences(d, want);
        const bool robot = match->eeprom.role == core::Role::Robot;
        const std::string who = robot ? fmt::format("robot {} (group {}, order {})", match->eeprom.id,
                                                    game::group_letter(match->eeprom.node.group),
                                                    f.scenario.robots[size_t(match->eeprom.robot)].order)
                                      : fmt::format("assistance node {}", match->eeprom.id);
        what = fmt::format("scenario '{}' run {}: {}", f.scenario.name, o.run, who);
        j["scenario_node"] = {{"id", match->eeprom.id}, {"role", robot ? "robot" : "beacon"}, {"matches", diffs.empty()}};
        for (const auto& df : diffs) {
            what += fmt::format("\n  {} is {}, the scenario's is {}", df.name, df.got, df.want);
            j["scenario_node"]["differences"].push_back({{"field", df.name}, {"got", df.got}, {"want", df.want}});
        }
        what += !diffs.empty() ? "" : match->eeprom.key ? ": both blocks and the key block match" : ": both blocks match";
        rc = diffs.empty() ? 0 : 1;
    }
    if (!o.json) std::printf("%s\n", what.c_str());
    return rc;
}

int do_dump(const Options& o) {
    const eeprom::Decoded d = eeprom::decode_file(o.file);
    nlohmann::json j = eeprom::to_json(d);
    if (!o.json) print_blocks(d);
    int rc = d.status == core::ConfigStatus::Ok ? 0 : 1;
    if (!o.scenario.empty()) rc = identify(o, d, j);
    if (o.json) std::cout << j.dump(2) << "\n";
    return rc;
}

int do_diff(const Options& o) {
    const eeprom::Decoded want = eeprom::decode_file(o.file), got = eeprom::decode_file(o.other);
    const auto diffs = eeprom::differences(got, want);
    nlohmann::json j = {{"expected", o.file}, {"actual", o.other}, {"same", diffs.empty()}, {"differences", nlohmann::json::array()}};
    for (const auto& df : diffs) {
        j["differences"].push_back({{"field", df.name}, {"got", df.got}, {"want", df.want}});
        if (!o.json) std::printf("%s: %s is %s, expected %s\n", o.other.c_str(), df.name.c_str(), df.got.c_str(), df.want.c_str());
    }
    if (o.json) std::cout << j.dump(2) << "\n";
    else if (diffs.empty()) std::printf("%s holds the same blocks as %s\n", o.other.c_str(), o.file.c_str());
    return diffs.empty() ? 0 : 1;
}

int do_fleet(const Options& o) {
    const eeprom::Fleet f = eeprom::plan_fleet(o.scenario, o.roster, provision_options(o));
    if (!f.nodes.front().eeprom.key)
        std::fprintf(stderr, "alley-eeprom: security OFF: no key file (--keys, or the scenario's keys); anyone in radio "
                             "range can steer the fleet\n");
    else if (!o.keys.empty() && !sim::load_key_file(o.keys).demo && sim::key_file_readable_by_others(o.keys))
        std::fprintf(stderr, "alley-eeprom: warning: the key file %s can be read by others (chmod 600 it)\n", o.keys.c_str());
    if (!o.out_path.empty()) eeprom::write_fleet_dir(f, o.out_path);
    if (o.json) {
        std::cout << eeprom::to_json(f).dump(2) << "\n";
    } else {
        for (const auto& n : f.nodes) {
            const auto d = eeprom::decode_image(eeprom::blocks_image(n.eeprom.blocks()));
            std::printf("node %u%s: %s%s%s; key: %s\n", unsigned(n.eeprom.id), n.roster && !n.roster->label.empty()
                        ? (" [" + n.roster->label + "]").c_str() : "", eeprom::describe(d.config).c_str(),
                        n.eeprom.experiment ? "; " : "",
                        n.eeprom.experiment ? eeprom::describe_experiment(*n.eeprom.experiment).c_str() : "",
                        eeprom::describe_key(d).c_str());
        }
        if (!o.out_path.empty())
            std::fprintf(stderr, "alley-eeprom: %zu EEPROM images and fleet.json in %s\n", f.nodes.size(), o.out_path.c_str());
    }
    return 0;
}

void add_options(CLI::App& cli, Options& o, CLI::App*& make, CLI::App*& dump, CLI::App*& diff, CLI::App*& fleet) {
    make = cli.add_subcommand("make", "write one node block (EEPROM 0x0020) as an image for avrdude");
    make->add_option("--id", o.in.id, "node id, 1..65532")->required();
    make->add_option("--group", o.in.group, "E or W")->capture_default_str();
    make->add_option("--role", o.in.role, "robot or beacon")->capture_default_str();
    make->add_option("--channel", o.in.channel, "radio channel 11..26")->capture_default_str();
    make->add_option("--pan", o.in.pan, "PAN id (0x-hex or decimal)")->capture_default_str();
    make->add_option("--level", o.in.level, "information level: RANDOM RANDOM-C NOCOMM TYPES STATE")->capture_default_str();
    make->add_option("--tx-power", o.in.tx_power, "CC2420 PA_LEVEL 0..31")->capture_default_str();
    make->add_option("-o,--out", o.out_path, "output file ('-' for stdout)")->required();
    make->add_option("-f,--format", o.format, "ihex (avrdude :i) or bin (avrdude :r, from address 0)")
        ->check(CLI::IsMember({"ihex", "bin"}))->capture_default_str();
    dump = cli.add_subcommand("dump", "decode both blocks of an EEPROM image (Intel HEX or raw), e.g. one read back "
                                      "from a robot; with --scenario, say which of its nodes it is");
    dump->add_option("file", o.file, "image file")->required();
    diff = cli.add_subcommand("diff", "compare an EEPROM read back from a robot with the expected image, field by field");
    diff->add_option("expected", o.file, "the image that was written")->required();
    diff->add_option("actual", o.other, "the image read back")->required();
    fleet = cli.add_subcommand("fleet", "the EEPROM of every node of a scenario (checked against a roster): "
                                        "node-ID.eeprom.hex and fleet.json in --out");
    fleet->add_option("-o,--out", o.out_path, "directory to write (all or nothing); without it, only check and print");
    fleet->add_option("--counter-start", o.counter_start,
                      "with a key: every node's frame counter starts at N (alley flash gives 16 per second since "
                      "2026, so that a node flashed again never repeats a counter); default 0")
        ->check(CLI::Range(uint32_t(0), uint32_t(0xFFFF0000u)));
    fleet->add_option("--roster", o.roster, "roster CSV: id[,port,label,group,level,role]")->check(CLI::ExistingFile);
    for (CLI::App* sub : {dump, fleet}) {
        sub->add_option("--scenario", o.scenario, "scenario TOML file, as alley-sim runs it")->check(CLI::ExistingFile);
        sub->add_option("--run", o.run, "run index (the run seed is derived from the scenario's seed and it)");
        sub->add_option("--level", o.level, "every robot at this information level (as alley-sim --level)");
        sub->add_option("--keys", o.keys, "the fleet key file (TOML [fleet] key, key_index, level): every node's key "
                                          "block; replaces the scenario's keys")
            ->check(CLI::ExistingFile);
    }
    fleet->get_option("--scenario")->required();
    for (CLI::App* sub : {dump, diff, fleet}) sub->add_flag("--json", o.json, "print JSON");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"alley-eeprom: the EEPROM blocks a node boots from (node block 0x0020, experiment block 0x0040, "
                 "key block 0x0300: its presence only, never the key)"};
    cli.footer(kExitStatus);
    cli.set_version_flag("--version", ALLEY_VERSION_LINE("alley-eeprom"), "print the version and git revision, and exit");
    cli.require_subcommand(1);
    Options o;
    CLI::App *make, *dump, *diff, *fleet;
    add_options(cli, o, make, dump, diff, fleet);
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return cli.exit(e);
        std::fprintf(stderr, "alley-eeprom: %s\nRun with --help for the options.\n", e.what());
        return 2;
    }
    try {
        if (*make) return do_make(o);
        if (*dump) return do_dump(o);
        if (*diff) return do_diff(o);
        return do_fleet(o);
    } catch (const eeprom::InputError& e) {
        std::fprintf(stderr, "alley-eeprom: %s\n", e.what());
        return 2;
    } catch (const sim::ScenarioError& e) {
        std::fprintf(stderr, "alley-eeprom: %s\n", e.what());
        return 2;
    }
}
