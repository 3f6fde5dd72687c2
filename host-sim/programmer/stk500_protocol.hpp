#pragma once
// The STK500 protocol, version 1 (Atmel application note AVR061), programmer
// side: byte stream in, responses out. No I/O here, so it is unit-testable;
// stk500_server.* puts it on a loopback TCP socket for avrdude's
// `-c stk500v1 -P net:127.0.0.1:PORT`, stk500_pty.* on a pseudo-terminal.
//
// Each command is one command byte, its arguments and Sync_CRC_EOP (0x20).
// The answer is Resp_STK_INSYNC (0x14), any result bytes, Resp_STK_OK (0x10).
// A command not ending in CRC_EOP gets Resp_STK_NOSYNC (0x15) and the
// input is dropped until the host re-synchronises with GET_SYNC.
//
// Crossbow's MIB510 (the MicaZ's programming board, avrdude's `-c mib510`)
// speaks the same with three differences: the host enters and leaves ISP
// mode with the 9 bytes AA 55 55 AA 17 51 31 13 <1|0> (answered INSYNC OK;
// 1 takes the mote's reset and connects the ISP, 0 lets the mote go); outside
// ISP mode the port is the mote's UART, so nothing is answered; a READ_PAGE
// answer ends in INSYNC instead of OK. (avrdude also sends no SET_DEVICE_EXT
// and fixed 256-byte blocks to it.)
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "programmer/stk500_part.hpp"

namespace sim::stk500 {

namespace cmd {
constexpr uint8_t kGetSync = 0x30, kGetSignOn = 0x31, kSetParameter = 0x40, kGetParameter = 0x41,
                  kSetDevice = 0x42, kSetDeviceExt = 0x45, kEnterProgmode = 0x50, kLeaveProgmode = 0x51,
                  kChipErase = 0x52, kCheckAutoinc = 0x53, kLoadAddress = 0x55, kUniversal = 0x56,
                  kProgFlash = 0x60, kProgData = 0x61, kProgFuse = 0x62, kProgLock = 0x63, kProgPage = 0x64,
                  kProgFuseExt = 0x65, kReadFlash = 0x70, kReadData = 0x71, kReadFuse = 0x72, kReadLock = 0x73,
                  kReadPage = 0x74, kReadSign = 0x75, kReadOsccal = 0x76, kReadFuseExt = 0x77,
                  kReadOsccalExt = 0x78;
}
namespace resp {
constexpr uint8_t kOk = 0x10, kFailed = 0x11, kUnknown = 0x12, kNoDevice = 0x13, kInSync = 0x14, kNoSync = 0x15;
}
constexpr uint8_t kCrcEop = 0x20;
// The MIB510's ISP mode switch, followed by 1 (enter) or 0 (leave).
constexpr uint8_t kMib510Isp[8] = {0xAA, 0x55, 0x55, 0xAA, 0x17, 0x51, 0x31, 0x13};

// Firmware version reported to avrdude: 1.18 (> 1.10, so avrdude sends the
// 4-parameter SET_DEVICE_EXT).
constexpr uint8_t kHwVersion = 2, kSwMajor = 1, kSwMinor = 18;

class Protocol {
public:
    explicit Protocol(Atmega128Part& part);

    // Feeds bytes from the host; returns the bytes to send back.
    std::vector<uint8_t> feed(const uint8_t* data, size_t n);

    // No target on the programmer's ISP header: ENTER_PROGMODE answers NODEVICE.
    bool target_connected = true;
    // Behave as a MIB510 (see above) instead of an STK500.
    bool mib510 = false;

    bool in_progmode() const { return progmode_; }
    bool in_mib510_isp() const { return isp_; }  // MIB510: between the enter and leave sequences
    unsigned pages_written() const { return pages_written_; }
    const std::vector<std::string>& trace() const { return trace_; }  // one line per command
    bool trace_enabled = false;

private:
    // Length of the complete command at the front of `in_`, 0 if more bytes are needed.
    size_t command_length() const;
    // MIB510: handles an ISP switch at the front of `in_` (and, outside ISP mode, drops what
    // comes before one). false when more bytes are needed or no command follows.
    bool mib510_switch(std::vector<uint8_t>& out);
    void execute(const uint8_t* c, size_t n, std::vector<uint8_t>& out);
    uint8_t parameter(uint8_t id) const;
    void note(const std::string& line);

    Atmega128Part& part_;
    std::vector<uint8_t> in_;
    std::map<uint8_t, uint8_t> parameters_;
    uint32_t address_ = 0;  // the last LOAD_ADDRESS (word address)
    bool progmode_ = false;
    bool isp_ = false;
    unsigned pages_written_ = 0;
    std::vector<std::string> trace_;
};

}  // namespace sim::stk500
