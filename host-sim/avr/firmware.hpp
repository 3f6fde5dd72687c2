#pragma once
// The images an AvrNode runs and the EEPROM contents it can be given, read from files:
// firmware as an AVR ELF or an Intel HEX flash image (told apart by content), EEPROM as
// Intel HEX, raw binary or an ELF's .eeprom section. Every file is checked before simavr
// sees it (simavr 1.6 trusts every offset and size of an ELF: elf_check.hpp); a bad one
// is a SimError that names the file and the reason.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "avr/log_text.hpp"
#include "timeline/sim_error.hpp"

namespace sim {

// The ATmega128 of the MicaZ, and what an image without a .mmcu section (a plain avr-gcc
// ELF, an Intel HEX) runs on: the robot's 7.3728 MHz crystal, and VCC = AVCC = AREF at the
// 3300 mV the firmware converts its ADC readings with (kVccMillivolts of
// firmware/boards/robot/board.hpp, and what the images' .mmcu section says), so that a HEX
// image runs exactly as its ELF.
constexpr uint32_t kFlashBytes = 128 * 1024;
constexpr uint32_t kEepromBytes = 4096;
constexpr const char* kMicazMcu = "atmega128";
constexpr uint32_t kMicazCrystalHz = 7372800;
constexpr uint32_t kMicazVccMv = 3300;
constexpr uint32_t kMinCpuHz = 1000000, kMaxCpuHz = 20000000;   // the CPU clocks a node may be given

// The loaded image, shared by every node that runs it (read once from disk).
struct Firmware {
    std::string path;
    std::string mmcu;
    uint32_t frequency = 0;
    uint32_t vcc = 0, avcc = 0, aref = 0;
    std::shared_ptr<void> elf;  // elf_firmware_t, opaque here; its deleter frees what it holds
    // The log text its tokens stand for (avr/log_text.hpp): an ELF's .alley_log section; for
    // an Intel HEX, that of the ELF beside it (X.elf for X.hex) when its flash is the same.
    std::shared_ptr<const LogText> log_text;

    // An ELF or Intel HEX file, by content (ELF magic, or ':' as the first non-blank
    // character). Throws SimError "<path>: <reason>" for anything an atmega128 cannot run.
    static std::shared_ptr<const Firmware> load(const std::string& path);
    // A flash image (from address 0) and EEPROM contents (empty: left erased) on the MicaZ
    // defaults; `label` stands for the file in messages; `log_text` expands its log tokens
    // (none: its UART bytes pass through). Throws SimError if either is larger than the
    // ATmega128's.
    static std::shared_ptr<const Firmware> from_bytes(const std::string& label, const std::vector<uint8_t>& flash,
                                                      const std::vector<uint8_t>& eeprom,
                                                      std::shared_ptr<const LogText> log_text = nullptr);
    // The log text of the ELF at `elf_path` if that image's flash is `flash` (what a HEX or a
    // programmer wrote), else none: a token of another image would expand to the wrong text.
    static std::shared_ptr<const LogText> log_text_if_same(const std::string& elf_path,
                                                           const std::vector<uint8_t>& flash);
    // The same image on another CPU clock (it shares fw's program and EEPROM contents).
    static std::shared_ptr<const Firmware> with_frequency(const std::shared_ptr<const Firmware>& fw, uint32_t hz);
};

// A whole EEPROM (kEepromBytes, 0xFF where the file has nothing) from an Intel HEX file
// (addresses = EEPROM addresses), an ELF's .eeprom section (at its address less 0x810000, as
// avr-gcc links it), or a raw binary (from address 0, at most kEepromBytes). Throws SimError "<path>: <reason>".
std::vector<uint8_t> load_eeprom_image(const std::string& path);

// The EEPROM's bytes other than 0xFF as Intel HEX (all erased: only the end-of-file record);
// load_eeprom_image reads it back to the same bytes.
std::string eeprom_intel_hex(const std::vector<uint8_t>& eeprom);

}  // namespace sim
