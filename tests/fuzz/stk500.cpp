// Fuzz harness stk500: the emulated programmer's STK500v1 parser (host-sim/programmer,
// Protocol::feed), the byte stream avrdude sends over TCP, cut into reads of any size.
// Input: byte 0: bit 0 a target on the ISP header, bit 1 the trace on, bits 2-7 the read
// size - 1 (1..64 bytes per feed); the stream follows. Only the public feed() API is used.
// A crash, a hang or a sanitizer report is the failure; the part keeps its sizes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "programmer/stk500_part.hpp"
#include "programmer/stk500_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    sim::stk500::Atmega128Part part;
    sim::stk500::Protocol p(part);
    p.target_connected = data[0] & 1;
    p.trace_enabled = data[0] & 2;
    const size_t chunk = size_t(data[0] >> 2) + 1;
    for (size_t at = 1; at < size; at += chunk) p.feed(data + at, size - at < chunk ? size - at : chunk);
    if (part.flash.size() != part.kFlashSize || part.eeprom.size() != part.kEepromSize) std::abort();
    return 0;
}
