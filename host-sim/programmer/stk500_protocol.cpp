#include "programmer/stk500_protocol.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace sim::stk500 {

namespace {
// STK500 parameter ids (AVR061 "Parameters").
constexpr uint8_t kParmHwVer = 0x80, kParmSwMajor = 0x81, kParmSwMinor = 0x82, kParmVtarget = 0x84,
                  kParmVadjust = 0x85, kParmOscPscale = 0x86, kParmOscCmatch = 0x87, kParmSckDuration = 0x89,
                  kParmTopcardDetect = 0x98;
}  // namespace

Protocol::Protocol(Atmega128Part& part) : part_(part) {
    parameters_[kParmVtarget] = 30;  // 3.0 V: the robot's two AA cells
    parameters_[kParmVadjust] = 30;
    parameters_[kParmOscPscale] = 0;
    parameters_[kParmOscCmatch] = 1;
    parameters_[kParmSckDuration] = 2;
    parameters_[kParmTopcardDetect] = 0xFF;  // no top card
}

uint8_t Protocol::parameter(uint8_t id) const {
    switch (id) {
        case kParmHwVer: return kHwVersion;
        case kParmSwMajor: return kSwMajor;
        case kParmSwMinor: return kSwMinor;
    }
    auto it = parameters_.find(id);
    return it == parameters_.end() ? 0 : it->second;
}

void Protocol::note(const std::string& line) {
    if (trace_enabled) trace_.push_back(line);
}

size_t Protocol::command_length() const {
    if (in_.empty()) return 0;
    size_t need = 2;  // command + EOP
    switch (in_[0]) {
        case cmd::kGetParameter: need = 3; break;
        case cmd::kSetParameter:
        case cmd::kLoadAddress:
        case cmd::kProgFlash:
        case cmd::kProgFuse: need = 4; break;
        case cmd::kProgData:
        case cmd::kProgLock:
        case cmd::kReadOsccalExt: need = 3; break;
        case cmd::kProgFuseExt:
        case cmd::kReadPage: need = 5; break;
        case cmd::kUniversal: need = 6; break;
        case cmd::kSetDevice: need = 22; break;
        case cmd::kSetDeviceExt:
            // 0x45, commandsize (counts itself), commandsize-1 parameters, EOP
            if (in_.size() < 2) return 0;
            need = size_t(in_[1]) + 2;
            break;
        case cmd::kProgPage:
            if (in_.size() < 3) return 0;
            need = 4 + size_t(in_[1] << 8 | in_[2]) + 1;
            break;
    }
    return in_.size() >= need ? need : 0;
}

std::vector<uint8_t> Protocol::feed(const uint8_t* data, size_t n) {
    std::vector<uint8_t> out;
    in_.insert(in_.end(), data, data + n);
    for (;;) {
        if (mib510 && !mib510_switch(out)) break;
        const size_t len = command_length();
        if (len == 0) break;
        if (in_[len - 1] != kCrcEop) {
            // Framing lost: say so and drop everything; avrdude re-syncs.
            note(fmt::format("0x{:02x}: no CRC_EOP, NOSYNC", in_[0]));
            out.push_back(resp::kNoSync);
            in_.clear();
            break;
        }
        execute(in_.data(), len, out);
        in_.erase(in_.begin(), in_.begin() + long(len));
    }
    return out;
}

bool Protocol::mib510_switch(std::vector<uint8_t>& out) {
    constexpr size_t kPrefix = sizeof kMib510Isp;
    for (;;) {
        if (!isp_) {  // the mote's UART line, up to the next switch
            const auto at = std::find(in_.begin(), in_.end(), kMib510Isp[0]);
            if (at != in_.begin()) note(fmt::format("MIB510 not in ISP mode: {} bytes to the mote's UART", at - in_.begin()));
            in_.erase(in_.begin(), at);
            if (in_.empty()) return false;
        } else if (in_.empty() || in_[0] != kMib510Isp[0]) {
            return true;
        }
        const size_t have = std::min(in_.size(), kPrefix);
        if (!std::equal(in_.begin(), in_.begin() + long(have), kMib510Isp)) {
            if (isp_) return true;  // not a switch: an STK500 command (or noise, NOSYNC)
            in_.erase(in_.begin());
            continue;
        }
        if (in_.size() < kPrefix + 1) return false;  // the rest is still on its way
        const uint8_t c = in_[kPrefix];
        in_.erase(in_.begin(), in_.begin() + long(kPrefix + 1));
        out.push_back(resp::kInSync);
        if (c > 1) {
            note(fmt::format("MIB510 ISP switch {}: FAILED", c));
            out.push_back(resp::kFailed);
            continue;
        }
        isp_ = c == 1;
        if (!isp_) progmode_ = false;
        note(isp_ ? "MIB510 ISP on: the mote held in reset" : "MIB510 ISP off: the mote released");
        out.push_back(resp::kOk);
    }
}

void Protocol::execute(const uint8_t* c, size_t n, std::vector<uint8_t>& out) {
    auto ok = [&](std::initializer_list<uint8_t> result = {}) {
        out.push_back(resp::kInSync);
        out.insert(out.end(), result);
        out.push_back(resp::kOk);
    };
    // LOAD_ADDRESS holds a word address for flash and a byte address for
    // EEPROM (AVR061; what Debian's avrdude 7.1 sends: measured with --trace.
    // avrdude after 7.1 switched EEPROM to word addresses, as optiboot uses).
    const uint32_t byte_addr = address_ * 2;
    const uint32_t eeprom_addr = address_;
    switch (c[0]) {
        case cmd::kGetSync: ok(); break;
        case cmd::kGetSignOn:
            out.push_back(resp::kInSync);
            for (char ch : std::string("AVR STK")) out.push_back(uint8_t(ch));
            out.push_back(resp::kOk);
            break;
        case cmd::kGetParameter:
            note(fmt::format("GET_PARAMETER 0x{:02x}", c[1]));
            ok({parameter(c[1])});
            break;
        case cmd::kSetParameter:
            note(fmt::format("SET_PARAMETER 0x{:02x}=0x{:02x}", c[1], c[2]));
            parameters_[c[1]] = c[2];
            ok();
            break;
        case cmd::kSetDevice:
            note(fmt::format("SET_DEVICE devicecode=0x{:02x} pagesize={} flash={}", c[1], c[13] << 8 | c[14],
                             uint32_t(c[17]) << 24 | uint32_t(c[18]) << 16 | uint32_t(c[19]) << 8 | c[20]));
            ok();
            break;
        case cmd::kSetDeviceExt: note("SET_DEVICE_EXT"); ok(); break;
        case cmd::kEnterProgmode:
            note("ENTER_PROGMODE");
            if (!target_connected) {
                out.push_back(resp::kInSync);
                out.push_back(resp::kNoDevice);
                break;
            }
            progmode_ = true;
            ok();
            break;
        case cmd::kLeaveProgmode:
            note("LEAVE_PROGMODE");
            progmode_ = false;
            ok();
            break;
        case cmd::kChipErase:
            note("CHIP_ERASE");
            part_.chip_erase();
            ok();
            break;
        case cmd::kCheckAutoinc: ok(); break;
        case cmd::kLoadAddress:
            address_ = uint32_t(c[1] | c[2] << 8);
            ok();
            break;
        case cmd::kUniversal: {
            const uint8_t isp[4] = {c[1], c[2], c[3], c[4]};
            const uint8_t r = part_.isp(isp);
            note(fmt::format("UNIVERSAL {:02x} {:02x} {:02x} {:02x} -> {:02x}", c[1], c[2], c[3], c[4], r));
            ok({r});
            break;
        }
        case cmd::kProgFlash: {
            const uint8_t w[2] = {c[1], c[2]};
            part_.write_flash(byte_addr, w, 2);
            ++address_;
            ok();
            break;
        }
        case cmd::kProgData:
            part_.write_eeprom(address_, &c[1], 1);  // byte-wise command: byte address
            ++address_;
            ok();
            break;
        case cmd::kProgFuse:
            part_.lfuse = c[1];
            part_.hfuse = c[2];
            ok();
            break;
        case cmd::kProgFuseExt:
            part_.lfuse = c[1];
            part_.hfuse = c[2];
            part_.efuse = uint8_t(c[3] | 0xFC);
            ok();
            break;
        case cmd::kProgLock:
            part_.lock = uint8_t(c[1] | 0xC0);
            ok();
            break;
        case cmd::kProgPage: {
            const size_t len = size_t(c[1] << 8 | c[2]);
            const char mem = char(c[3]);
            note(fmt::format("PROG_PAGE {} @0x{:05x} {} bytes", mem, mem == 'E' ? eeprom_addr : byte_addr, len));
            if (mem == 'F') {
                part_.write_flash(byte_addr, c + 4, len);
            } else if (mem == 'E') {
                part_.write_eeprom(eeprom_addr, c + 4, len);
            } else {
                out.push_back(resp::kInSync);
                out.push_back(resp::kFailed);
                break;
            }
            ++pages_written_;
            ok();
            break;
        }
        case cmd::kReadFlash:
            ok({part_.read_flash(byte_addr), part_.read_flash(byte_addr + 1)});
            ++address_;
            break;
        case cmd::kReadData:
            ok({part_.read_eeprom(address_)});
            ++address_;
            break;
        case cmd::kReadFuse: ok({part_.lfuse, part_.hfuse}); break;
        case cmd::kReadFuseExt: ok({part_.lfuse, part_.hfuse, part_.efuse}); break;
        case cmd::kReadLock: ok({part_.lock}); break;
        case cmd::kReadSign: ok({part_.signature[0], part_.signature[1], part_.signature[2]}); break;
        case cmd::kReadOsccal: ok({part_.calibration[0]}); break;
        case cmd::kReadOsccalExt: ok({part_.calibration[c[1] & 3]}); break;
        case cmd::kReadPage: {
            const size_t len = size_t(c[1] << 8 | c[2]);
            const char mem = char(c[3]);
            note(fmt::format("READ_PAGE {} @0x{:05x} {} bytes", mem, mem == 'E' ? eeprom_addr : byte_addr, len));
            if (mem != 'F' && mem != 'E') {
                out.push_back(resp::kInSync);
                out.push_back(resp::kFailed);
                break;
            }
            out.push_back(resp::kInSync);
            for (size_t i = 0; i < len; ++i)
                out.push_back(mem == 'F' ? part_.read_flash(byte_addr + uint32_t(i))
                                         : part_.read_eeprom(eeprom_addr + uint32_t(i)));
            out.push_back(mib510 ? resp::kInSync : resp::kOk);  // the MIB510 ends it so
            break;
        }
        default:
            note(fmt::format("unknown command 0x{:02x}", c[0]));
            out.push_back(resp::kUnknown);
            (void)n;
    }
}

}  // namespace sim::stk500
