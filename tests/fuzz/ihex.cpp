// Fuzz harness ihex: the Intel HEX reader (host-sim/image, ihex::parse), which reads the
// firmware and EEPROM images of alley-eeprom, ./alley flash and the emulated programmer.
// An ihex::Error is its answer to a bad file; any other exception, a crash or a sanitizer
// report is the failure. A file it accepts must format and parse back to the same image.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "image/intel_hex.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    ihex::Image image;
    try {
        image = ihex::parse(text);
    } catch (const ihex::Error& e) {
        if (std::string(e.what()).rfind("Intel HEX", 0) != 0) std::abort();
        return 0;
    }
    if (ihex::parse(ihex::format(image)) != image) std::abort();
    return 0;
}
