#include "programmer/stk500_part.hpp"

#include <fmt/format.h>

namespace sim::stk500 {

Atmega128Part::Atmega128Part() : flash(kFlashSize, 0xFF), eeprom(kEepromSize, 0xFF) {}

void Atmega128Part::chip_erase() {
    std::fill(flash.begin(), flash.end(), 0xFF);
    if (!eesave()) std::fill(eeprom.begin(), eeprom.end(), 0xFF);
    lock = 0xFF;
}

void Atmega128Part::write_flash(uint32_t addr, const uint8_t* data, size_t n) {
    if (lb1_programmed()) return;  // the chip ignores programming once LB1 is set
    for (size_t i = 0; i < n; ++i) {
        const uint32_t a = (addr + uint32_t(i)) % kFlashSize;
        flash[a] &= data[i];
        if (corrupt_flash_at && *corrupt_flash_at == a) flash[a] ^= 0x01;
    }
}

void Atmega128Part::write_eeprom(uint32_t addr, const uint8_t* data, size_t n) {
    if (lb1_programmed()) return;
    for (size_t i = 0; i < n; ++i) {
        const uint32_t a = (addr + uint32_t(i)) % kEepromSize;
        eeprom[a] = data[i];
        if (corrupt_eeprom_at && *corrupt_eeprom_at == a) eeprom[a] ^= 0x01;
    }
}

uint8_t Atmega128Part::read_flash(uint32_t addr) const { return flash[addr % kFlashSize]; }
uint8_t Atmega128Part::read_eeprom(uint32_t addr) const { return eeprom[addr % kEepromSize]; }

uint8_t Atmega128Part::isp(const uint8_t c[4]) {
    const uint16_t word_addr = uint16_t(c[1] << 8 | c[2]);
    switch (c[0]) {
        case 0xAC:
            switch (c[1] & 0xE0) {
                case 0x80: chip_erase(); return c[3];              // 1010 1100 100x xxxx
                case 0xE0: lock = uint8_t(c[3] | 0xC0); return c[3];  // write lock bits
                case 0xA0:
                    if (c[1] == 0xA0) lfuse = c[3];                 // write fuse (low)
                    else if (c[1] == 0xA8) hfuse = c[3];            // write fuse high
                    else if (c[1] == 0xA4) efuse = uint8_t(c[3] | 0xFC);  // extended: bits 7..2 unused
                    else break;
                    return c[3];
                case 0x40: return c[3];  // 0xAC 0x53: programming enable (echo)
            }
            break;
        case 0x30: return (c[2] & 3) < 3 ? signature[c[2] & 3] : 0xFF;  // read signature byte (addr 3 reads 0xFF on chip)
        case 0x38: return calibration[c[2] & 3];                  // read calibration byte
        case 0x50:
            if (c[1] == 0x00) return lfuse;                        // read fuse bits
            if (c[1] == 0x08) return efuse;                        // read extended fuse bits
            break;
        case 0x58:
            if (c[1] == 0x08) return hfuse;                        // read fuse high bits
            if (c[1] == 0x00) return lock;                         // read lock bits
            break;
        case 0x20: return read_flash(uint32_t(word_addr) * 2);     // read program memory, low byte
        case 0x28: return read_flash(uint32_t(word_addr) * 2 + 1); // high byte
        case 0xA0: return read_eeprom(word_addr & 0x0FFF);         // read EEPROM memory
        case 0xC0: write_eeprom(word_addr & 0x0FFF, &c[3], 1); return c[3];  // write EEPROM memory
        case 0xF0: return 0xFE;                                    // poll RDY/BSY: ready
    }
    ++unknown_isp;
    return 0x00;
}

std::string Atmega128Part::fuse_summary() const {
    return fmt::format("lfuse=0x{:02X} hfuse=0x{:02X} efuse=0x{:02X} lock=0x{:02X}", lfuse, hfuse, efuse, lock);
}

}  // namespace sim::stk500
