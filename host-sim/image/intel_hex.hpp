#pragma once
// Intel HEX reading and writing for the host tools (EEPROM images, the
// emulated programmer's boot image). Record types 00 data, 01 EOF,
// 02 extended segment address, 04 extended linear address; 03/05 (start
// addresses) are accepted and ignored. Every malformed line is an error
// naming the line, never silently skipped.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace ihex {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Sparse memory image: address -> byte.
using Image = std::map<uint32_t, uint8_t>;

Image parse(const std::string& text);          // throws Error
Image read_file(const std::string& path);       // throws Error
std::string format(const Image& image, unsigned bytes_per_record = 16);

}  // namespace ihex
