#include "programmer/stk500_boot.hpp"

namespace sim::stk500 {

std::shared_ptr<const Firmware> firmware_from_part(const Atmega128Part& part, const std::vector<std::string>& log_images) {
    // No .mmcu section in what was flashed: Firmware::from_bytes boots it on the MicaZ defaults.
    auto fw = std::const_pointer_cast<Firmware>(
        Firmware::from_bytes("(flashed through the emulated programmer)", part.flash, part.eeprom));
    for (const std::string& elf : log_images)
        if ((fw->log_text = Firmware::log_text_if_same(elf, part.flash))) break;
    return fw;
}

std::vector<std::string> fuse_warnings(const Atmega128Part& part) {
    std::vector<std::string> w;
    const uint8_t cksel = part.lfuse & 0x0F;
    if (cksel < 0x0A)
        w.push_back("lfuse CKSEL does not select the external crystal: a real robot would not run at 7.3728 MHz");
    if ((part.efuse & 0x02) == 0)
        w.push_back("efuse M103C is programmed: a real robot would run in ATmega103 compatibility mode");
    if ((part.hfuse & 0x40) == 0)
        w.push_back("hfuse JTAGEN is programmed: PF4-PF7 would be taken by JTAG on a real robot");
    return w;
}

}  // namespace sim::stk500
