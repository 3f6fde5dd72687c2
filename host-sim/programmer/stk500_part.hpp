#pragma once
// The ATmega128 as an ISP programmer sees it: flash, EEPROM, fuses, lock bits,
// signature and calibration bytes, changed only by ISP instructions (the
// 4-byte serial programming instruction set of the datasheet, "Serial
// Programming Instruction Set") and by page writes. Used by the emulated
// STK500v1 programmer; the robot then boots what was written here.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sim::stk500 {

struct Atmega128Part {
    static constexpr uint32_t kFlashSize = 128 * 1024;
    static constexpr uint32_t kFlashPageSize = 256;
    static constexpr uint32_t kEepromSize = 4 * 1024;
    // Factory state (datasheet "Fuse Bits"): internal RC 1 MHz, JTAG and SPI
    // enabled, boot size 4 kwords, ATmega103 compatibility mode programmed.
    static constexpr uint8_t kFactoryLfuse = 0xE1, kFactoryHfuse = 0x99, kFactoryEfuse = 0xFD;

    Atmega128Part();

    std::vector<uint8_t> flash;   // kFlashSize bytes, 0xFF when erased
    std::vector<uint8_t> eeprom;  // kEepromSize bytes
    uint8_t signature[3] = {0x1E, 0x97, 0x02};
    uint8_t calibration[4] = {0xA9, 0xAB, 0xAD, 0xAF};  // OSCCAL for 1/2/4/8 MHz
    uint8_t lfuse = kFactoryLfuse, hfuse = kFactoryHfuse, efuse = kFactoryEfuse;
    uint8_t lock = 0xFF;  // bits 7..6 unused (read 1), BLB12 BLB11 BLB02 BLB01 LB2 LB1

    // Fault injection for tests: the flash byte at this address keeps bit 0
    // flipped after every write (a stuck cell): avrdude's verify must catch it.
    std::optional<uint32_t> corrupt_flash_at;
    std::optional<uint32_t> corrupt_eeprom_at;  // the same for an EEPROM byte

    // Chip erase: flash and lock bits erased, EEPROM too unless EESAVE is programmed.
    void chip_erase();
    // Page writes as programmed through ISP. Flash cells can only go 1 -> 0
    // without an erase (as on the chip); EEPROM bytes are erased and written.
    void write_flash(uint32_t byte_addr, const uint8_t* data, size_t n);
    void write_eeprom(uint32_t byte_addr, const uint8_t* data, size_t n);
    uint8_t read_flash(uint32_t byte_addr) const;
    uint8_t read_eeprom(uint32_t byte_addr) const;

    // One 4-byte serial programming instruction; returns the byte the chip
    // shifts out during the 4th byte. Unknown instructions return 0x00 and
    // are counted, so a test can assert none happened.
    uint8_t isp(const uint8_t cmd[4]);
    unsigned unknown_isp = 0;

    bool eesave() const { return (hfuse & 0x08) == 0; }
    bool lb1_programmed() const { return (lock & 0x01) == 0; }  // further programming disabled
    std::string fuse_summary() const;  // "lfuse=0x.. hfuse=0x.. efuse=0x.. lock=0x.."
};

}  // namespace sim::stk500
