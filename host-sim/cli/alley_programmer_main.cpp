// alley-programmer: a simulated robot behind an emulated STK500v1 programmer
// (or, --mib510, Crossbow's MIB510). avrdude talks to it over loopback TCP
// (-c stk500v1 -P net:127.0.0.1:PORT) or, --pty, a pseudo-terminal as a USB
// serial adapter appears (-P /dev/pts/N); after the sessions the simulated
// robot boots what was flashed and its UART log is printed, stamped with
// simulated time (and, --pty, its UART0 is on the pty, as on a MIB510).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>

#include "cli/cli_common.hpp"
#include "cli/version_flag.hpp"
#include "core/node_config.hpp"
#include "fleet/simulation.hpp"
#include "programmer/stk500_boot.hpp"
#include "programmer/stk500_pty.hpp"
#include "programmer/stk500_server.hpp"

namespace {
std::atomic<bool> g_stop{false};  // SIGINT/SIGTERM: end without booting, or end the booted run
std::atomic<bool> g_boot{false};  // SIGUSR1: stop serving and boot now
std::atomic<bool> g_any{false};
void on_signal(int sig) {
    (sig == SIGUSR1 ? g_boot : g_stop) = true;
    g_any = true;
}

uint32_t parse_number(const std::string& s) { return uint32_t(std::stoul(s, nullptr, 0)); }

struct Options {
    uint16_t port = 0;
    std::string port_file, signature = "0x1E9702", fuses, corrupt_at, corrupt_ee_at;
    unsigned sessions = 1;
    double boot_seconds = 3.0;
    bool no_boot = false, no_target = false, trace = false;
    bool pty = false, mib510 = false, realtime = false;
    std::string pty_link;
};

void add_options(CLI::App& cli, Options& o) {
    auto* port = cli.add_option("-p,--port", o.port, "TCP port on 127.0.0.1 (0: chosen by the OS, printed)")
                     ->capture_default_str();
    cli.add_option("--port-file", o.port_file, "also write the port number (--pty: the pty's path) to this file");
    auto* pty = cli.add_flag("--pty", o.pty, "serve avrdude on a new pseudo-terminal instead (its /dev/pts/N printed); "
                                             "the booted robot's UART0 is on it too")->excludes(port);
    cli.add_option("--pty-link", o.pty_link, "with --pty: make this path a symlink to the pty (e.g. /tmp/ttyMIB0)")
        ->needs(pty);
    cli.add_flag("--mib510", o.mib510, "be a Crossbow MIB510 (avrdude -c mib510) instead of an STK500");
    cli.add_option("--sessions", o.sessions,
                   "boot after this many avrdude sessions (0: serve until SIGUSR1 boots, SIGINT ends)")
        ->capture_default_str();
    cli.add_option("--boot-seconds", o.boot_seconds,
                   "simulated seconds to run the robot after booting (0: until SIGINT/SIGTERM)")
        ->check(cli::non_negative_number())->capture_default_str();
    cli.add_flag("--no-boot", o.no_boot, "do not boot after the sessions, just report the part's state");
    cli.add_option("--signature", o.signature, "signature bytes the part reports (test a wrong part)")->capture_default_str();
    cli.add_option("--fuses", o.fuses, "initial fuses LFUSE:HFUSE:EFUSE (default: factory 0xE1:0x99:0xFD)");
    cli.add_option("--corrupt-flash-at", o.corrupt_at, "fault: this flash byte address keeps bit 0 flipped after writes");
    cli.add_option("--corrupt-eeprom-at", o.corrupt_ee_at, "fault: this EEPROM byte keeps bit 0 flipped after writes");
    cli.add_flag("--no-target", o.no_target, "fault: nothing on the ISP header (ENTER_PROGMODE answers NODEVICE)");
    cli.add_flag("--trace", o.trace, "print every STK500 command on stderr");
    cli.add_flag("--realtime", o.realtime, "run the booted robot at wall-clock pace (always with --pty)");
}

// The part as the options set it up; false on a malformed value.
bool set_up_part(const Options& o, sim::stk500::Atmega128Part& part) {
    try {
        const uint32_t sig = parse_number(o.signature);
        part.signature[0] = uint8_t(sig >> 16);
        part.signature[1] = uint8_t(sig >> 8);
        part.signature[2] = uint8_t(sig);
        if (!o.fuses.empty()) {
            const auto c1 = o.fuses.find(':'), c2 = o.fuses.rfind(':');
            if (c1 == std::string::npos || c1 == c2) throw std::invalid_argument("fuses");
            part.lfuse = uint8_t(parse_number(o.fuses.substr(0, c1)));
            part.hfuse = uint8_t(parse_number(o.fuses.substr(c1 + 1, c2 - c1 - 1)));
            part.efuse = uint8_t(parse_number(o.fuses.substr(c2 + 1)) | 0xFC);
        }
        if (!o.corrupt_at.empty()) part.corrupt_flash_at = parse_number(o.corrupt_at);
        if (!o.corrupt_ee_at.empty()) part.corrupt_eeprom_at = parse_number(o.corrupt_ee_at);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

void write_port_file(const std::string& path, const std::string& port) {
    std::ofstream f(path + ".tmp");
    f << port << '\n';
    f.close();
    std::rename((path + ".tmp").c_str(), path.c_str());  // readers never see half a number
}

// Serves avrdude sessions until the count, a signal or an error ends them.
void serve(sim::stk500::Port& port, sim::stk500::Atmega128Part& part, unsigned sessions) {
    while (sessions == 0 || port.sessions() < sessions) {
        if (!port.serve_session(g_any)) break;
        std::printf("alley-programmer: session %u ended%s: %s\n", port.sessions(),
                    port.last_session_cut_off() ? " (cut off in programming mode)" : "", part.fuse_summary().c_str());
    }
}

// The port avrdude reaches, named on the first line of output (and in --port-file).
std::unique_ptr<sim::stk500::Port> open_port(const Options& o, sim::stk500::Atmega128Part& part) {
    std::unique_ptr<sim::stk500::Port> port;
    std::string where;
    if (o.pty) {
        auto pty = std::make_unique<sim::stk500::PtyPort>(part, o.pty_link);
        where = pty->path();
        port = std::move(pty);
    } else {
        auto server = std::make_unique<sim::stk500::Server>(part, o.port);
        where = fmt::format("127.0.0.1:{}", server->port());
        port = std::move(server);
    }
    port->target_connected = !o.no_target;
    port->mib510 = o.mib510;
    if (o.trace) port->on_trace = [](const std::string& l) { std::fprintf(stderr, "stk500: %s\n", l.c_str()); };
    if (!o.port_file.empty()) write_port_file(o.port_file, o.pty ? where : where.substr(where.find(':') + 1));
    std::printf("alley-programmer: %s with an ATmega128 (signature %02X %02X %02X) on %s\n",
                o.mib510 ? "MIB510" : "STK500v1", part.signature[0], part.signature[1], part.signature[2],
                where.c_str());
    return port;
}

// Runs the booted robot for --boot-seconds (0: until SIGINT/SIGTERM), at wall-clock pace with
// --realtime or --pty; its UART0 also on the pty, if any.
void run_robot(const Options& o, sim::Simulation& simulation, sim::stk500::PtyPort* pty) {
    auto& node = simulation.node(0);
    if (pty) {
        pty->attach(node);
        std::printf("alley-programmer: robot UART0 on %s\n", pty->path().c_str());
    }
    const bool realtime = o.realtime || pty;
    const auto t0 = std::chrono::steady_clock::now();
    double next_poll = 0;
    simulation.on_quantum = [&](double now_s, double) {
        if (now_s < next_poll) return;
        next_poll = now_s + 0.01;  // every 10 simulated ms: typed input, wall-clock pace
        if (pty) pty->poll_input();
        if (realtime) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(now_s));
    };
    const double end = o.boot_seconds > 0 ? o.boot_seconds : INFINITY;
    while (!g_stop && node.state() == sim::AvrNode::State::Running && simulation.now_seconds() < end)
        simulation.run(std::min(end, simulation.now_seconds() + 0.1));  // a signal ends it within 0.1 s
    if (g_stop) std::printf("alley-programmer: stopped after %.1f simulated s\n", simulation.now_seconds());
}

// Boots what was flashed and runs it; 3 if it did not keep running.
int boot_flashed(const Options& o, const sim::stk500::Atmega128Part& part, sim::stk500::PtyPort* pty) {
    uint8_t block[core::kConfigSize];
    std::copy_n(part.eeprom.begin() + core::kConfigAddress, core::kConfigSize, block);
    core::NodeConfig cfg;
    const core::ConfigStatus st = core::decode_config(block, core::Role::Robot, cfg);
    const std::string how_long =
        o.boot_seconds > 0 ? fmt::format("for {:.1f} simulated s", o.boot_seconds) : "until SIGINT/SIGTERM";
    std::printf("alley-programmer: booting the flashed robot (EEPROM config %s) %s\n", core::status_name(st).p,
                how_long.c_str());
    sim::NodeSetup setup;
    // The log tokens of our images expand to their text (avr/log_text.hpp) when one was flashed.
    setup.firmware = sim::stk500::firmware_from_part(
        part, {ALLEY_FIRMWARE_DIR "/alley-robot.elf", ALLEY_FIRMWARE_DIR "/alley-beacon.elf"});
    setup.node_id = cfg.node_id;
    sim::Simulation simulation({setup}, 1000);
    simulation.on_line = [&](const sim::LogLine& l) { std::printf("%s\n", simulation.format_line(l).c_str()); };
    run_robot(o, simulation, pty);
    auto& node = simulation.node(0);
    if (node.state() != sim::AvrNode::State::Running) {
        std::printf("alley-programmer: robot %s\n", node.stop_reason().c_str());
        return 3;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"alley-programmer: an emulated STK500v1 programmer wired to a simulated ATmega128 robot",
                 "alley-programmer"};
    cli.footer(cli::exit_status_footer("  3  the flash is erased, or the booted robot stopped or crashed\n"));
    Options o;
    add_options(cli, o);
    cli::add_version_flag(cli);
    if (const int rc = cli::parse(cli, argc, argv); rc >= 0) return rc;
    std::setvbuf(stdout, nullptr, _IOLBF, 0);

    sim::stk500::Atmega128Part part;
    if (!set_up_part(o, part))
        return cli::usage_error(cli, "bad --signature, --fuses (L:H:E) or --corrupt-*-at value");
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGUSR1, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    try {
        const std::unique_ptr<sim::stk500::Port> port = open_port(o, part);
        serve(*port, part, o.sessions);
        if (g_stop) {
            std::printf("alley-programmer: stopped\n");
            return 0;
        }
        if (part.unknown_isp) std::printf("alley-programmer: %u unknown ISP instructions\n", part.unknown_isp);
        if (o.no_boot) return 0;
        for (const auto& w : sim::stk500::fuse_warnings(part)) std::printf("alley-programmer: warning: %s\n", w.c_str());
        if (std::all_of(part.flash.begin(), part.flash.end(), [](uint8_t b) { return b == 0xFF; })) {
            std::printf("alley-programmer: not booting: the flash is erased\n");
            return 3;
        }
        return boot_flashed(o, part, dynamic_cast<sim::stk500::PtyPort*>(port.get()));
    } catch (const std::exception& e) {   // the port cannot be opened, a pty cannot be made
        std::fprintf(stderr, "alley-programmer: %s\n", e.what());
        return cli::kExitFailure;
    }
}
