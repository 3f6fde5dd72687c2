#include "programmer/stk500_boot.hpp"

#include <cstdlib>
#include <cstring>

extern "C" {
#include <sim_elf.h>
}

namespace sim::stk500 {

std::shared_ptr<const Firmware> firmware_from_part(const Atmega128Part& part) {
    // Same ownership as Firmware::load: the deleter frees flash and eeprom.
    auto elf = std::shared_ptr<elf_firmware_t>(new elf_firmware_t{}, [](elf_firmware_t* f) {
        std::free(f->flash);
        std::free(f->eeprom);
        delete f;
    });
    std::strncpy(elf->mmcu, "atmega128", sizeof elf->mmcu - 1);
    elf->frequency = kRobotCrystalHz;
    elf->vcc = elf->avcc = elf->aref = 3000;  // the robot's two AA cells
    elf->flash = static_cast<uint8_t*>(std::malloc(part.flash.size()));
    std::memcpy(elf->flash, part.flash.data(), part.flash.size());
    elf->flashsize = uint32_t(part.flash.size());
    elf->eeprom = static_cast<uint8_t*>(std::malloc(part.eeprom.size()));
    std::memcpy(elf->eeprom, part.eeprom.data(), part.eeprom.size());
    elf->eesize = uint32_t(part.eeprom.size());

    auto fw = std::make_shared<Firmware>();
    fw->path = "(flashed through the emulated programmer)";
    fw->mmcu = elf->mmcu;
    fw->frequency = elf->frequency;
    fw->vcc = elf->vcc;
    fw->avcc = elf->avcc;
    fw->aref = elf->aref;
    fw->elf = elf;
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
