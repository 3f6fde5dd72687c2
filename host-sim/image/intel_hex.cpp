#include "image/intel_hex.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

namespace ihex {

namespace {

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    c = char(std::toupper(static_cast<unsigned char>(c)));
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

const char* kHex = "0123456789ABCDEF";

void put_byte(std::string& out, uint8_t b, uint8_t& sum) {
    out.push_back(kHex[b >> 4]);
    out.push_back(kHex[b & 15]);
    sum = uint8_t(sum + b);
}

void put_record(std::string& out, uint8_t type, uint16_t addr, const uint8_t* data, size_t n) {
    uint8_t sum = 0;
    out.push_back(':');
    put_byte(out, uint8_t(n), sum);
    put_byte(out, uint8_t(addr >> 8), sum);
    put_byte(out, uint8_t(addr), sum);
    put_byte(out, type, sum);
    for (size_t i = 0; i < n; ++i) put_byte(out, data[i], sum);
    uint8_t dummy = 0;
    put_byte(out, uint8_t(-sum), dummy);
    out.push_back('\n');
}

}  // namespace

Image parse(const std::string& text) {
    Image image;
    std::istringstream in(text);
    std::string line;
    unsigned lineno = 0;
    uint32_t base = 0;
    bool eof = false;
    while (std::getline(in, line)) {
        ++lineno;
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
        if (line.empty()) continue;
        auto fail = [&](const std::string& why) {
            throw Error("Intel HEX line " + std::to_string(lineno) + ": " + why);
        };
        if (eof) fail("data after the end-of-file record");
        if (line[0] != ':') fail("does not start with ':'");
        if (line.size() < 11 || (line.size() - 1) % 2 != 0) fail("wrong length");
        std::vector<uint8_t> bytes;
        for (size_t i = 1; i + 1 < line.size(); i += 2) {
            const int hi = hex_digit(line[i]), lo = hex_digit(line[i + 1]);
            if (hi < 0 || lo < 0) fail("not a hex digit");
            bytes.push_back(uint8_t(hi << 4 | lo));
        }
        const uint8_t n = bytes[0];
        if (bytes.size() != size_t(n) + 5) fail("byte count does not match the record length");
        uint8_t sum = 0;
        for (uint8_t b : bytes) sum = uint8_t(sum + b);
        if (sum != 0) fail("checksum error");
        const uint16_t addr = uint16_t(bytes[1] << 8 | bytes[2]);
        const uint8_t type = bytes[3];
        const uint8_t* data = bytes.data() + 4;
        switch (type) {
            case 0x00:
                for (uint8_t i = 0; i < n; ++i) image[base + addr + i] = data[i];
                break;
            case 0x01: eof = true; break;
            case 0x02:
                if (n != 2) fail("extended segment address record needs 2 bytes");
                base = uint32_t(data[0] << 8 | data[1]) << 4;
                break;
            case 0x04:
                if (n != 2) fail("extended linear address record needs 2 bytes");
                base = uint32_t(data[0] << 8 | data[1]) << 16;
                break;
            case 0x03:
            case 0x05: break;  // start address: irrelevant for an AVR image
            default: fail("unknown record type " + std::to_string(type));
        }
    }
    if (!eof) throw Error("Intel HEX: no end-of-file record (truncated file?)");
    return image;
}

Image read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error("cannot open '" + path + "'");
    std::ostringstream ss;
    ss << f.rdbuf();
    try {
        return parse(ss.str());
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
}

std::string format(const Image& image, unsigned bytes_per_record) {
    std::string out;
    uint32_t upper = 0;
    auto it = image.begin();
    while (it != image.end()) {
        const uint32_t start = it->first;
        if ((start >> 16) != upper) {
            upper = start >> 16;
            const uint8_t ext[2] = {uint8_t(upper >> 8), uint8_t(upper)};
            put_record(out, 0x04, 0, ext, 2);
        }
        std::vector<uint8_t> data;
        uint32_t next = start;
        // A record holds consecutive bytes, never crossing a 64 KiB boundary.
        while (it != image.end() && it->first == next && data.size() < bytes_per_record &&
               (next >> 16) == upper) {
            data.push_back(it->second);
            ++next;
            ++it;
        }
        put_record(out, 0x00, uint16_t(start), data.data(), data.size());
    }
    put_record(out, 0x01, 0, nullptr, 0);
    return out;
}

}  // namespace ihex
