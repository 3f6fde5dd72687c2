#include "avr/firmware.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "avr/elf_check.hpp"
#include "image/intel_hex.hpp"

extern "C" {
#include <sim_avr.h>
#include <sim_elf.h>
}

namespace sim {

namespace {

constexpr uint32_t kElfEepromBase = 0x810000;   // where avr-gcc places .eeprom in an ELF
constexpr uint64_t kMaxFileBytes = 64ull << 20;  // an ELF with debug information is well under 1 MiB

void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
    if (level > LOG_ERROR) return;  // simavr's chatter would break byte-identical logs
    std::vfprintf(stderr, format, ap);
}

// Everything elf_read_firmware may have malloc'ed: flash, EEPROM, fuses, lock bits, symbols.
void free_elf(elf_firmware_t* f) {
    std::free(f->flash);
    std::free(f->eeprom);
    std::free(f->fuse);
    std::free(f->lockbits);
#if ELF_SYMBOLS
    for (uint32_t i = 0; i < f->symbolcount; ++i) std::free(f->symbol[i]);
    std::free(f->symbol);
#endif
    delete f;
}

std::shared_ptr<elf_firmware_t> new_elf() { return std::shared_ptr<elf_firmware_t>(new elf_firmware_t{}, free_elf); }

std::vector<uint8_t> read_bytes(const std::string& path, const char* what) {
    struct stat st;
    if (stat(path.c_str(), &st) != 0) {
        const char* hint = std::strcmp(what, "firmware image") == 0 ? " (./alley build makes the default images)" : "";
        throw SimError(fmt::format("{} '{}' not found{}", what, path, hint));
    }
    if (!S_ISREG(st.st_mode)) throw SimError(fmt::format("{}: not a regular file", path));
    if (uint64_t(st.st_size) > kMaxFileBytes)
        throw SimError(fmt::format("{}: {} bytes, too large for an ATmega128 image (at most {} MiB read)", path,
                                   uint64_t(st.st_size), kMaxFileBytes >> 20));
    std::ifstream f(path, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!f.good() && !f.eof()) throw SimError(fmt::format("{}: cannot read it", path));
    if (bytes.empty()) throw SimError(fmt::format("{}: the file is empty", path));
    return bytes;
}

bool looks_like_intel_hex(const std::vector<uint8_t>& bytes) {
    for (uint8_t b : bytes)
        if (b != ' ' && b != '\t' && b != '\r' && b != '\n') return b == ':';
    return false;
}

ihex::Image parse_hex(const std::string& path, const std::vector<uint8_t>& bytes) {
    try {
        return ihex::parse(std::string(bytes.begin(), bytes.end()));
    } catch (const ihex::Error& e) {
        throw SimError(fmt::format("{}: {}", path, e.what()));
    }
}

// The MicaZ defaults for what an image does not say (no .mmcu section, or a HEX).
void micaz_defaults(elf_firmware_t& elf) {
    if (!elf.mmcu[0]) std::strncpy(elf.mmcu, kMicazMcu, sizeof elf.mmcu - 1);
    if (!elf.frequency) elf.frequency = kMicazCrystalHz;
    if (!elf.vcc) elf.vcc = kMicazVccMv;
    if (!elf.avcc) elf.avcc = elf.vcc;
    if (!elf.aref) elf.aref = elf.vcc;
}

std::shared_ptr<const Firmware> finish(const std::string& path, std::shared_ptr<elf_firmware_t> elf,
                                       std::shared_ptr<const LogText> log_text = nullptr) {
    micaz_defaults(*elf);
    auto fw = std::make_shared<Firmware>();
    fw->log_text = std::move(log_text);
    fw->path = path;
    fw->mmcu = elf->mmcu;
    fw->frequency = elf->frequency;
    fw->vcc = elf->vcc;
    fw->avcc = elf->avcc;
    fw->aref = elf->aref;
    if (fw->mmcu != kMicazMcu)
        throw SimError(fmt::format("{}: built for the {}, the robot is an {}", path, fw->mmcu, kMicazMcu));
    fw->elf = std::move(elf);
    return fw;
}

std::shared_ptr<const Firmware> load_elf(const std::string& path, const std::vector<uint8_t>& bytes) {
    const elf::AvrElf checked = elf::check_avr_elf(path, bytes);
    if (!checked.find(".text")) throw SimError(path + ": has no .text section: not a program image");
    auto elf = new_elf();
    avr_global_logger_set(quiet_logger);
    if (elf_read_firmware(path.c_str(), elf.get()) != 0) throw SimError(path + ": simavr cannot read this ELF file");
    std::shared_ptr<const LogText> log_text;
    if (const elf::Section* s = checked.find(core::log_token::kSection))
        log_text = std::make_shared<LogText>(elf::section_bytes(bytes, *s));
    return finish(path, std::move(elf), std::move(log_text));
}

std::shared_ptr<const Firmware> load_hex(const std::string& path, const std::vector<uint8_t>& bytes) {
    const ihex::Image image = parse_hex(path, bytes);
    if (image.empty()) throw SimError(path + ": an Intel HEX file without data: no program");
    const uint32_t last = image.rbegin()->first;
    if (last >= kFlashBytes)
        throw SimError(fmt::format("{}: Intel HEX data at 0x{:x}, beyond the ATmega128's {}-byte flash "
                                   "(0x0-0x{:x})", path, last, kFlashBytes, kFlashBytes - 1));
    std::vector<uint8_t> flash(last + 1, 0xFF);   // gaps read as erased flash
    for (const auto& [addr, b] : image) flash[addr] = b;
    // The log text of the ELF built with it (alley-robot.hex beside alley-robot.elf).
    std::filesystem::path elf_path(path);
    std::shared_ptr<const LogText> log_text;
    if (elf_path.extension() == ".hex")
        log_text = Firmware::log_text_if_same(elf_path.replace_extension(".elf").string(), flash);
    return Firmware::from_bytes(path, flash, {}, std::move(log_text));
}

uint8_t* malloc_copy(const std::vector<uint8_t>& bytes) {
    auto* p = static_cast<uint8_t*>(std::malloc(std::max<size_t>(bytes.size(), 1)));
    if (!p) throw std::bad_alloc();
    if (!bytes.empty()) std::memcpy(p, bytes.data(), bytes.size());
    return p;
}

}  // namespace

std::shared_ptr<const Firmware> Firmware::load(const std::string& path) {
    const std::vector<uint8_t> bytes = read_bytes(path, "firmware image");
    if (elf::is_elf(bytes)) return load_elf(path, bytes);
    if (looks_like_intel_hex(bytes)) return load_hex(path, bytes);
    throw SimError(path + ": neither an ELF file (no 0x7F 'ELF' magic) nor Intel HEX (no ':' at the start)");
}

std::shared_ptr<const Firmware> Firmware::from_bytes(const std::string& label, const std::vector<uint8_t>& flash,
                                                     const std::vector<uint8_t>& eeprom,
                                                     std::shared_ptr<const LogText> log_text) {
    if (flash.empty()) throw SimError(label + ": no program (an empty flash image)");
    if (flash.size() > kFlashBytes)
        throw SimError(fmt::format("{}: {} bytes of program: more than the ATmega128's {}-byte flash", label,
                                   flash.size(), kFlashBytes));
    if (eeprom.size() > kEepromBytes)
        throw SimError(fmt::format("{}: {} bytes of EEPROM: more than the ATmega128's {}", label, eeprom.size(),
                                   kEepromBytes));
    auto elf = new_elf();
    avr_global_logger_set(quiet_logger);
    elf->flash = malloc_copy(flash);
    elf->flashsize = uint32_t(flash.size());
    if (!eeprom.empty()) {
        elf->eeprom = malloc_copy(eeprom);
        elf->eesize = uint32_t(eeprom.size());
    }
    return finish(label, std::move(elf), std::move(log_text));
}

std::shared_ptr<const LogText> Firmware::log_text_if_same(const std::string& elf_path,
                                                          const std::vector<uint8_t>& flash) {
    std::error_code missing;
    if (!std::filesystem::is_regular_file(elf_path, missing)) return nullptr;
    try {
        const auto fw = Firmware::load(elf_path);
        const auto* elf = static_cast<const elf_firmware_t*>(fw->elf.get());
        // The same bytes, and only erased flash past the shorter (a programmer's part is all of
        // the flash; a read-back leaves out the erased end).
        const std::vector<uint8_t> image(elf->flash, elf->flash + elf->flashsize);
        const auto n = static_cast<std::ptrdiff_t>(std::min(image.size(), flash.size()));
        const auto erased = [](uint8_t b) { return b == 0xFF; };
        const bool same = std::equal(image.begin(), image.begin() + n, flash.begin()) &&
                          std::all_of(image.begin() + n, image.end(), erased) &&
                          std::all_of(flash.begin() + n, flash.end(), erased);
        return same ? fw->log_text : nullptr;
    } catch (const SimError&) {   // not an image: nothing to expand with
        return nullptr;
    }
}

std::shared_ptr<const Firmware> Firmware::with_frequency(const std::shared_ptr<const Firmware>& fw, uint32_t hz) {
    auto copy = std::make_shared<Firmware>(*fw);
    copy->frequency = hz;
    // A shallow copy of simavr's struct: its buffers stay fw's, kept alive by the deleter.
    auto* elf = new elf_firmware_t(*static_cast<const elf_firmware_t*>(fw->elf.get()));
    elf->frequency = hz;
    copy->elf = std::shared_ptr<void>(elf, [keep = fw->elf](void* p) { delete static_cast<elf_firmware_t*>(p); });
    return copy;
}

std::vector<uint8_t> load_eeprom_image(const std::string& path) {
    const std::vector<uint8_t> bytes = read_bytes(path, "EEPROM image");
    std::vector<uint8_t> eeprom(kEepromBytes, 0xFF);
    if (elf::is_elf(bytes)) {
        const elf::AvrElf checked = elf::check_avr_elf(path, bytes);
        const elf::Section* ee = checked.find(".eeprom");
        if (!ee) throw SimError(path + ": an ELF without an .eeprom section: no EEPROM contents in it");
        // At its address: avr-gcc links .eeprom at 0x810000 + the EEPROM address.
        const uint32_t at = ee->addr >= kElfEepromBase ? ee->addr - kElfEepromBase : ee->addr;
        if (uint64_t(at) + ee->size > kEepromBytes)
            throw SimError(fmt::format("{}: its .eeprom section ({} bytes at EEPROM address 0x{:x}) does not fit the "
                                       "ATmega128's {}-byte EEPROM", path, ee->size, at, kEepromBytes));
        const std::vector<uint8_t> section = elf::section_bytes(bytes, *ee);
        std::copy(section.begin(), section.end(), eeprom.begin() + at);
    } else if (looks_like_intel_hex(bytes)) {
        for (const auto& [addr, b] : parse_hex(path, bytes)) {
            if (addr >= kEepromBytes) {
                const char* hint = addr >= kElfEepromBase && addr < kElfEepromBase + kEepromBytes
                                       ? " (0x810000 is where an ELF puts .eeprom: convert it with avr-objcopy "
                                         "-j .eeprom --change-section-lma .eeprom=0 -O ihex)"
                                       : "";
                throw SimError(fmt::format("{}: Intel HEX data at 0x{:x}, beyond the ATmega128's {}-byte EEPROM{}",
                                           path, addr, kEepromBytes, hint));
            }
            eeprom[addr] = b;
        }
    } else {
        if (bytes.size() > kEepromBytes)
            throw SimError(fmt::format("{}: a raw EEPROM image of {} bytes: more than the ATmega128's {}-byte EEPROM",
                                       path, bytes.size(), kEepromBytes));
        std::copy(bytes.begin(), bytes.end(), eeprom.begin());
    }
    return eeprom;
}

std::string eeprom_intel_hex(const std::vector<uint8_t>& eeprom) {
    ihex::Image image;
    for (size_t i = 0; i < eeprom.size(); ++i)
        if (eeprom[i] != 0xFF) image[uint32_t(i)] = eeprom[i];
    return ihex::format(image);
}

}  // namespace sim
