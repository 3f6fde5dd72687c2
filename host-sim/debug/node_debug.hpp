#pragma once
// Debugging aids on one simulated node: simavr's gdb stub (avr-gdb from
// Debian's gdb-avr: `target remote :PORT`) and VCD traces of chosen pins
// for GTKWave (simavr's sim_vcd_file).
#include <memory>
#include <string>
#include <vector>

namespace sim {

class AvrNode;

// Opens simavr's gdb server on `address`:`port` (port 0: a free one) and halts the node until
// gdb says `continue`; returns the port. The rest of the simulation waits with it (one
// timeline). simavr 1.6 listens on all interfaces: its socket is moved to `address`
// (gdb_bind.hpp) unless that is 0.0.0.0.
int open_gdb_server(AvrNode& node, const std::string& address, int port);

// Records the given pins ("PB4", "PE5", or a whole port "PORTA") to a VCD file, and the
// node's three MicaZ LEDs as led_red, led_green, led_yellow (1 = lit).
class PinTrace {
public:
    PinTrace(AvrNode& node, const std::string& path, const std::vector<std::string>& pins);
    ~PinTrace();
    PinTrace(const PinTrace&) = delete;
    PinTrace& operator=(const PinTrace&) = delete;

private:
    std::shared_ptr<void> vcd_;  // avr_vcd_t
};

}  // namespace sim
