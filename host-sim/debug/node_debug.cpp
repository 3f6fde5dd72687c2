#include "debug/node_debug.hpp"

#include <fmt/format.h>

#include <cctype>

#include "avr/avr_node.hpp"
#include "avr/micaz_leds.hpp"
#include "debug/gdb_bind.hpp"

extern "C" {
#include <avr_ioport.h>
#include <sim_avr.h>
#include <sim_gdb.h>
#include <sim_io.h>
#include <sim_vcd_file.h>
}

namespace sim {

int open_gdb_server(AvrNode& node, const std::string& address, int port) {
    node.simulate_timer1_waveform(true);   // TCNT1 counts as on the chip
    node.own_flash();   // gdb's memory writes (load) go into the flash
    avr_t* avr = node.avr();
    const std::set<int> before = tcp_listeners();
    avr->gdb_port = port;
    if (avr_gdb_init(avr) != 0) throw SimError(fmt::format("cannot open the gdb server on port {}", port));
    const int fd = find_new_listener(before, port);   // simavr's, on 0.0.0.0
    const int bound = address == "0.0.0.0" ? bound_port(fd) : rebind_listener(fd, address);
    avr->state = cpu_Stopped;  // wait for gdb before running the first instruction
    return bound;
}

PinTrace::PinTrace(AvrNode& node, const std::string& path, const std::vector<std::string>& pins) {
    node.simulate_timer1_waveform(true);   // the PWM pins (PB5, PB6) toggle in the trace
    auto vcd = std::shared_ptr<avr_vcd_t>(new avr_vcd_t{}, [](avr_vcd_t* v) {
        avr_vcd_close(v);   // stops a started trace; frees the signals and the file name (also unstarted)
        delete v;
    });
    if (avr_vcd_init(node.avr(), path.c_str(), vcd.get(), 1000) != 0)
        throw OutputError(fmt::format("cannot create VCD file '{}'", path));
    for (const std::string& pin : pins) {
        std::string p;
        for (char c : pin) p.push_back(char(std::toupper(static_cast<unsigned char>(c))));
        if (p.size() == 5 && p.compare(0, 4, "PORT") == 0 && p[4] >= 'A' && p[4] <= 'G') {
            avr_vcd_add_signal(vcd.get(), avr_io_getirq(node.avr(), AVR_IOCTL_IOPORT_GETIRQ(p[4]), IOPORT_IRQ_PIN_ALL),
                               8, p.c_str());
        } else if (p.size() == 3 && p[0] == 'P' && p[1] >= 'A' && p[1] <= 'G' && p[2] >= '0' && p[2] <= '7') {
            avr_vcd_add_signal(vcd.get(), avr_io_getirq(node.avr(), AVR_IOCTL_IOPORT_GETIRQ(p[1]), p[2] - '0'), 1,
                               p.c_str());
        } else {
            throw SimError(fmt::format("'{}' is not a pin (PB4) or a port (PORTB)", pin));
        }
    }
    // The MicaZ LEDs, always (1 = lit: PA0-PA2 outputs driven low).
    for (int i = 0; i < MicazLeds::kCount; ++i)
        avr_vcd_add_signal(vcd.get(), node.leds().irq(i), 1, fmt::format("led_{}", MicazLeds::name(i)).c_str());
    avr_vcd_start(vcd.get());
    vcd_ = vcd;
}

PinTrace::~PinTrace() = default;

}  // namespace sim
