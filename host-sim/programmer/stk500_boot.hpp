#pragma once
// Turns what the emulated programmer wrote into the simulated part (flash,
// EEPROM, fuses) into a bootable simavr image. A HEX/flash image carries no
// .mmcu section, so the board supplies it: an atmega128 on the robot's
// 7.3728 MHz crystal.
#include <memory>
#include <string>
#include <vector>

#include "avr/avr_node.hpp"
#include "programmer/stk500_part.hpp"

namespace sim::stk500 {

constexpr uint32_t kRobotCrystalHz = 7372800;

// `log_images`: the ELFs whose log text the image may have (the first whose flash it is).
std::shared_ptr<const Firmware> firmware_from_part(const Atmega128Part& part,
                                                   const std::vector<std::string>& log_images = {});

// What a real robot with these fuses would do differently from the
// simulation (which always runs at the crystal frequency): one line each.
std::vector<std::string> fuse_warnings(const Atmega128Part& part);

}  // namespace sim::stk500
