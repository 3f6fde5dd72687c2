#pragma once
// The CC2420's in-line security (datasheet SWRS041 section 21) for 802.15.4-2006 CCM*
// frames, as drivers/cc2420.hpp uses it: the key in KEY0, the nonce of each frame in
// TXNONCE / RXNONCE, then STXENC (the frame in the TX FIFO encrypted and its MIC written
// in place) or SRXDEC (the frame at the RX FIFO head decrypted and its MIC checked: the
// last MIC byte becomes 0x00 when it matched). No AES in software.
// Byte order: the chip keeps keys and nonces little endian in RAM (the lowest address holds
// the last octet of the standard's octet string), so both are written reversed.
// The mode is set in SECCTRL0 only for the operation and cleared after it: a strobe that
// transmits then sends the FIFO as it is, and a CSMA retry never encrypts twice.
// Templated over the bus (cc2420_bus.hpp) and the board's Clock and Power.
#include <stdint.h>

#include "drivers/cc2420_bus.hpp"
#include "drivers/cc2420_definitions.hpp"

namespace cc2420 {
namespace sec {

// RAM (datasheet figure 17): security blocks, 16 bytes each.
constexpr uint16_t kRamKey0 = 0x100;
constexpr uint16_t kRamRxNonce = 0x110;
constexpr uint16_t kRamTxNonce = 0x140;
// SECCTRL0 fields (datasheet 37): SEC_MODE 1:0 (3 = CCM), SEC_M 4:2 (M = 2 SEC_M + 2),
// key selects 5-7 (0: KEY0), SEC_CBC_HEAD 8, RXFIFO_PROTECTION 9 (kept off).
constexpr uint16_t kModeCcm = 3;
constexpr uint8_t kSecMShift = 2;
constexpr uint16_t kCbcHead = 1u << 8;
// SECCTRL1: SEC_TXL 14:8, SEC_RXL 6:0 (bytes after the length byte left in the clear).
constexpr uint8_t kTxlShift = 8;
// The nonce block (standard order): flags, the 13-byte CCM* nonce, the block counter (1).
// Flags: Adata (bit 3: there is a header to authenticate) | L - 1 = 1 (two length bytes).
constexpr uint8_t kNonceFlags = 0x09;
constexpr uint8_t kMicOk = 0x00;
// The longest in-line operation (a 127-byte frame, CCM: 17 blocks at 14 us, CTR setup) is
// well under a millisecond; give up after 2 ms (a chip that never clears ENC_BUSY).
constexpr uint32_t kBusyTimeoutUs = 2000;

inline uint16_t secctrl0_for(uint8_t mic_len) {
    const uint16_t m = mic_len >= 2 ? uint16_t((mic_len - 2) / 2) : 0;
    return uint16_t((kResetSecctrl0 & ~SECCTRL0_RXFIFO_PROTECTION & ~0x00FFu) | kCbcHead | (m << kSecMShift) | kModeCcm);
}
inline uint16_t secctrl0_off(uint8_t mic_len) { return uint16_t(secctrl0_for(mic_len) & ~0x0003u); }

}  // namespace sec

template <class Io, class Clock, class Power>
class InlineSecurity {
public:
    // Loads the key (standard order) into KEY0 and remembers the MIC length. The caller
    // wipes its copy; the chip's RAM keeps it while the oscillator is off.
    // True when KEY0 reads back as written.
    bool load_key(const uint8_t (&key)[16], uint8_t mic_len) {
        uint8_t r[16];
        for (uint8_t i = 0; i < 16; ++i) r[i] = key[15 - i];
        Io::write_ram(sec::kRamKey0, r, 16);
        Io::read_ram(sec::kRamKey0, r, 16);
        bool same = true;
        for (uint8_t i = 0; i < 16; ++i) same = same && r[i] == key[15 - i];
        volatile uint8_t* v = r;
        for (uint8_t i = 0; i < 16; ++i) v[i] = 0;
        mic_ = mic_len;
        Io::write_reg(SECCTRL0, sec::secctrl0_off(mic_));
        return same;
    }
    uint8_t mic_len() const { return mic_; }

    // Encrypts and authenticates the frame in the TX FIFO: `clear` bytes after the length byte
    // stay in the clear (and are authenticated), the rest up to the MIC is encrypted.
    // False if the engine stayed busy (the frame must not go out).
    bool encrypt_tx(const uint8_t (&nonce)[13], uint8_t clear) {
        write_nonce(sec::kRamTxNonce, nonce);
        return run(STXENC, clear);
    }
    // Decrypts and checks the first frame in the RX FIFO (none of whose encrypted bytes may
    // have been read yet). The MIC result is the frame's last MIC byte, read afterwards.
    bool decrypt_rx(const uint8_t (&nonce)[13], uint8_t clear) {
        write_nonce(sec::kRamRxNonce, nonce);
        return run(SRXDEC, clear);
    }
    uint16_t busy_timeouts() const { return timeouts_; }

private:
    static void write_nonce(uint16_t addr, const uint8_t (&nonce)[13]) {
        uint8_t b[16];
        b[15] = sec::kNonceFlags;
        for (uint8_t i = 0; i < 13; ++i) b[14 - i] = nonce[i];
        b[1] = 0;   // block counter 1, big endian in the standard's order
        b[0] = 1;
        Io::write_ram(addr, b, 16);
    }
    bool run(uint8_t strobe, uint8_t clear) {
        Io::write_reg(SECCTRL1, uint16_t((uint16_t(clear) << sec::kTxlShift) | clear));
        Io::write_reg(SECCTRL0, sec::secctrl0_for(mic_));
        Io::strobe(strobe);
        const bool ok = wait_idle();
        Io::write_reg(SECCTRL0, sec::secctrl0_off(mic_));
        if (!ok) ++timeouts_;
        return ok;
    }
    static bool wait_idle() {
        const uint32_t t0 = Clock::now();
        const uint32_t n = (sec::kBusyTimeoutUs * uint32_t(Clock::kTicksPerSecond / 100) + 9999u) / 10000u;
        while (Io::status() & ENC_BUSY) {
            if (uint32_t(Clock::now() - t0) > n) return false;
            Power::spin();
        }
        return true;
    }

    uint8_t mic_ = 0;
    uint16_t timeouts_ = 0;
};

}  // namespace cc2420
