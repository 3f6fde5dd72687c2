#pragma once
// The CC2420 security engine's arithmetic (datasheet SWRS041 section 21, "MAC Security
// Operations"): AES-128 from OpenSSL libcrypto as the block primitive, and on it the chip's
// CTR, CBC-MAC and CCM over one frame as it sits in a FIFO (length byte first), with the
// operation times. Pure functions of their inputs: the chip model (cc2420_security_ops.cpp)
// reads the inputs from its registers and RAM, and writes the results back when ENC_BUSY ends.
//
// Byte order: the chip keeps keys and nonces little endian in RAM (the byte at the lowest
// address is the least significant, i.e. the last octet of the standard's octet string).
// Key and Nonce below hold them in the standard's order (reversed from RAM).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sim::cc2420_sec {

// AES-128 encryption of one block (EVP AES-128-ECB, no padding), key in the standard's order.
void aes128_encrypt(const uint8_t key[16], const uint8_t in[16], uint8_t out[16]);

enum class Mode : uint8_t { Off = 0, CbcMac = 1, Ctr = 2, Ccm = 3 };   // SECCTRL0.SEC_MODE

// What an in-line operation needs, read from the chip.
struct Setup {
    Mode mode = Mode::Off;
    uint8_t mic_len = 4;      // M = 2 * SEC_M + 2 (SEC_M = 0 is reserved: M = 2)
    uint8_t clear_len = 0;    // SEC_TXL / SEC_RXL: bytes after the length byte left in clear
    bool cbc_head = true;     // SEC_CBC_HEAD (plain CBC-MAC only)
    uint8_t key[16] = {};     // standard order
    // The 16-byte nonce block in the standard's order: [0] the flags byte, [1..13] the
    // CCM* nonce, [14..15] the block counter of the first data block (big endian).
    uint8_t nonce[16] = {};
};

// The flag bytes the chip derives from the nonce's flags byte (datasheet figure 26):
// bits 6:5 -> CTR flags 7:6, bits 4:3 -> CBC-MAC flags 7:6 (bit 3 is Adata), bits 2:0 -> L.
uint8_t ctr_flags(uint8_t nonce_flags);
uint8_t cbc_flags(uint8_t nonce_flags, uint8_t mic_len);

// The frame's parts: frame[0] is the length byte, the MPDU follows; the last two MPDU bytes
// are the FCS (TX) or the RSSI/CRC footer (RX) and take no part. clear = [1, 1+clear_len),
// body = what is encrypted / authenticated after it, mic = the M bytes before the FCS.
struct Layout {
    size_t body_begin = 0, body_end = 0, mic_begin = 0, fcs_begin = 0;
    bool fits = false;   // the length byte leaves room for the clear part and the MIC
};
Layout layout(const Setup& s, const std::vector<uint8_t>& frame);

// TX: encrypts / authenticates the frame in place (the MIC is written before the FCS).
// Returns false, with the frame untouched, when it does not fit (a misuse: too short).
bool protect(const Setup& s, std::vector<uint8_t>& frame);
// TX with the plaintext loaded only up to `end` (an underflow): the loaded body bytes are
// encrypted (CTR, CCM), so what goes on air is never plaintext; no MIC.
void encrypt_loaded(const Setup& s, std::vector<uint8_t>& frame, size_t end);
// RX: decrypts / verifies in place. For CBC-MAC and CCM the last MIC byte is replaced by the
// result as the chip reports it: 0x00 the MIC matched, 0xFF it did not (also when the frame is
// too short to hold one). Returns whether the MIC matched (true for CTR).
bool unprotect(const Setup& s, std::vector<uint8_t>& frame);
constexpr uint8_t kMicOk = 0x00, kMicFailed = 0xFF;

// Operation times (datasheet table 8): AES blocks at 14 us each; CTR adds 85 us of setup.
constexpr uint64_t kBlockNs = 14000, kCtrSetupNs = 85000;
uint64_t saes_ns();
uint64_t inline_ns(const Setup& s, const std::vector<uint8_t>& frame);
uint64_t inline_ns(Mode mode, size_t clear_len, size_t body_len, bool cbc_head);

}  // namespace sim::cc2420_sec
