// Fuzz harness elf: a firmware image as alley-sim loads it (host-sim/avr/firmware.cpp: the
// ELF checked before simavr 1.6's elf_read_firmware reads it, or Intel HEX), from a file as
// --image and --firmware give it. A SimError is its answer to a bad image; any other
// exception, a crash or a sanitizer report (inside libsimavr too) is the failure.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "avr/firmware.hpp"
#include "timeline/sim_error.hpp"

namespace {
// The input goes through a file (the loader reads one), in TMPDIR, removed when the run ends.
struct ImageFile {
    std::string path;
    ImageFile() {
        const char* dir = std::getenv("TMPDIR");
        path = std::string(dir && *dir ? dir : "/tmp") + "/alley-fuzz-elf-" + std::to_string(::getpid()) + ".img";
    }
    ~ImageFile() { std::remove(path.c_str()); }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const ImageFile image;
    const std::string& path = image.path;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        (void)sim::Firmware::load(path);
    } catch (const sim::SimError&) {
    }
    return 0;
}
