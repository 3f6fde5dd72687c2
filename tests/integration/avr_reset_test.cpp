// The ATmega128's reset flags under AvrNode (avr/watchdog_fix.hpp): each reset adds its MCUCSR
// flag to those the firmware has not cleared, a power-on leaves PORF alone (doc2467, "MCU
// Control and Status Register"). simavr 1.6 alone clears MCUCSR on every reset.
#include <gtest/gtest.h>

#include <vector>

#include "avr/avr_node.hpp"

extern "C" {
#include <sim_avr.h>
}

namespace {

constexpr uint16_t kMcucsr = 0x54;
constexpr uint64_t kMs = 7373;   // cycles of 7.3728 MHz

// Runs the node to `ms` in 1 ms quanta, as the fleet does.
void run_to(sim::AvrNode& n, uint64_t ms) {
    while (n.global_cycle() < ms * kMs) n.run_until(n.global_cycle() / kMs * kMs + kMs);
}

}  // namespace

TEST(ResetFlags, EachResetAddsItsFlagAndAPowerOnClearsTheOthers) {
    // rjmp . : nothing ever writes MCUCSR
    sim::AvrNode n(0, sim::Firmware::from_bytes("loop", {0xFF, 0xCF}, {}), 0, 0x01);
    run_to(n, 2);
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x01);
    n.reset(0x02);   // the reset pin
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x03);
    run_to(n, 4);
    n.reset(0x04);   // brown-out
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x07);
    n.set_powered(false, 0);
    run_to(n, 6);
    n.set_powered(true, 0x01);
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x01);
}

TEST(ResetFlags, AWatchdogResetKeepsTheFlagsNotCleared) {
    // ldi r16, 1 << WDE; out WDTCR, r16; rjmp . : the watchdog at ~16 ms, PORF never cleared
    sim::AvrNode n(0, sim::Firmware::from_bytes("wdt", {0x08, 0xE0, 0x01, 0xBD, 0xFF, 0xCF}, {}), 0, 0x01);
    run_to(n, 10);
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x01);
    run_to(n, 25);   // reset once (the program enables it again: the next one is ~16 ms later)
    EXPECT_EQ(n.avr()->data[kMcucsr], 0x09);
}

TEST(ResetPins, APinTheWorldDrivesReadsItsLevelAfterAReset) {
    constexpr uint16_t kPind = 0x30;   // PD0: the front bumper (pressed: low), PD1: the rear one
    sim::AvrNode n(0, sim::Firmware::from_bytes("loop", {0xFF, 0xCF}, {}), 0, 0x01);
    n.drive_pin('D', 0, true);    // released
    n.drive_pin('D', 1, false);   // pressed
    run_to(n, 2);
    EXPECT_EQ(n.avr()->data[kPind] & 0x03, 0x01);
    n.reset(0x02);   // simavr's reset clears PIND: a released bumper would read pressed
    run_to(n, 4);
    EXPECT_EQ(n.avr()->data[kPind] & 0x03, 0x01);
    n.set_powered(false, 0);
    run_to(n, 6);
    n.set_powered(true, 0x01);
    EXPECT_EQ(n.avr()->data[kPind] & 0x03, 0x01);
}
