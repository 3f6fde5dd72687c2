#pragma once
// What an ELF file must be before simavr 1.6's elf_read_firmware reads it: that function
// trusts the file (an x86 ELF, a truncated one or a bad .mmcu record makes it read or write
// out of bounds, or divide by zero), so every offset, size and record it will follow is
// checked here first, on the bytes of the file.
#include <cstdint>
#include <string>
#include <vector>

namespace sim::elf {

struct Section {
    std::string name;
    uint32_t type = 0, addr = 0, offset = 0, size = 0, link = 0, entsize = 0;
};

struct AvrElf {
    std::vector<Section> sections;
    uint32_t flash_bytes = 0;   // .text + .data: what simavr loads into flash
    uint32_t eeprom_bytes = 0;  // .eeprom
    const Section* find(const std::string& name) const;
};

// True if the bytes start with the ELF magic (0x7F 'E' 'L' 'F').
bool is_elf(const std::vector<uint8_t>& bytes);

// Checks an ELF for an ATmega128 (ELFCLASS32, little endian, EM_AVR; headers, sections,
// string and symbol tables and the .mmcu records within the file; program within 128 KB of
// flash and 4 KB of EEPROM). Throws SimError "<path>: <reason>". Whether it has a program
// (.text) is the caller's question: an EEPROM image may come from an ELF with only .eeprom.
AvrElf check_avr_elf(const std::string& path, const std::vector<uint8_t>& bytes);

// The bytes of a checked section.
std::vector<uint8_t> section_bytes(const std::vector<uint8_t>& file, const Section& s);

}  // namespace sim::elf
