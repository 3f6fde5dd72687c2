#include "radio/cc2420_security.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

// CTR, CBC-MAC and CCM as the CC2420 runs them on a FIFO frame, built on AES-128 from
// OpenSSL (EVP AES-128-ECB as the block primitive, the way the chip has one AES core).

namespace sim::cc2420_sec {

namespace {

// One key's AES-128-ECB context for the blocks of one operation.
class Aes {
public:
    explicit Aes(const uint8_t key[16]) : ctx_(EVP_CIPHER_CTX_new()) {
        if (!ctx_ || EVP_EncryptInit_ex(ctx_, EVP_aes_128_ecb(), nullptr, key, nullptr) != 1)
            throw std::runtime_error("OpenSSL: AES-128-ECB unavailable");
        EVP_CIPHER_CTX_set_padding(ctx_, 0);
    }
    ~Aes() { EVP_CIPHER_CTX_free(ctx_); }
    Aes(const Aes&) = delete;
    Aes& operator=(const Aes&) = delete;
    void encrypt(const uint8_t in[16], uint8_t out[16]) const {
        int n = 0;
        if (EVP_EncryptUpdate(ctx_, out, &n, in, 16) != 1 || n != 16)
            throw std::runtime_error("OpenSSL: AES-128-ECB failed");
    }

private:
    EVP_CIPHER_CTX* ctx_;
};

// The counter block A_i: CTR flags, the nonce, the 2-byte counter.
void counter_block(const Setup& s, uint16_t i, uint8_t out[16]) {
    out[0] = ctr_flags(s.nonce[0]);
    std::memcpy(out + 1, s.nonce + 1, 13);
    out[14] = uint8_t(i >> 8);
    out[15] = uint8_t(i);
}

uint16_t first_counter(const Setup& s) { return uint16_t(s.nonce[14] << 8 | s.nonce[15]); }

// XORs the key stream from counter `first` on into bytes [begin, end) of `f`.
void ctr_xor(const Aes& aes, const Setup& s, uint16_t first, std::vector<uint8_t>& f, size_t begin, size_t end) {
    uint8_t a[16], k[16];
    uint16_t i = first;
    for (size_t p = begin; p < end; p += 16, ++i) {
        counter_block(s, i, a);
        aes.encrypt(a, k);
        for (size_t j = 0; j < 16 && p + j < end; ++j) f[p + j] ^= k[j];
    }
}

// CBC-MAC state: X = E(X xor block), fed byte by byte with zero padding at flush().
class CbcMac {
public:
    explicit CbcMac(const Aes& aes) : aes_(aes) {}
    void add(uint8_t b) {
        x_[n_++] ^= b;
        if (n_ == 16) step();
    }
    void add(const std::vector<uint8_t>& f, size_t begin, size_t end) {
        for (size_t p = begin; p < end; ++p) add(f[p]);
    }
    void flush() {   // pads the current block with zeros
        if (n_) step();
    }
    const uint8_t* tag() {
        flush();
        return x_;
    }

private:
    void step() {
        aes_.encrypt(x_, x_);
        n_ = 0;
    }
    const Aes& aes_;
    uint8_t x_[16] = {};
    size_t n_ = 0;
};

// The CCM* tag T over a = frame[1, body_begin) and m = frame[body_begin, body_end) (plaintext).
void ccm_tag(const Aes& aes, const Setup& s, const Layout& l, const std::vector<uint8_t>& f, uint8_t t[16]) {
    CbcMac mac(aes);
    const size_t la = l.body_begin - 1, lm = l.body_end - l.body_begin;
    mac.add(cbc_flags(s.nonce[0], s.mic_len));
    for (int i = 1; i <= 13; ++i) mac.add(s.nonce[i]);
    mac.add(uint8_t(lm >> 8));
    mac.add(uint8_t(lm));
    if (la > 0) {   // SEC_TXL / SEC_RXL is l(a): its bytes are always authenticated
        mac.add(uint8_t(la >> 8));
        mac.add(uint8_t(la));
        mac.add(f, 1, l.body_begin);
        mac.flush();
    }
    mac.add(f, l.body_begin, l.body_end);
    std::memcpy(t, mac.tag(), 16);
}

// Plain CBC-MAC (SEC_MODE 1): zero IV; with SEC_CBC_HEAD the body's length goes in first.
void cbc_tag(const Aes& aes, const Setup& s, const Layout& l, const std::vector<uint8_t>& f, uint8_t t[16]) {
    CbcMac mac(aes);
    if (s.cbc_head) mac.add(uint8_t(l.body_end - l.body_begin));
    mac.add(f, l.body_begin, l.body_end);
    std::memcpy(t, mac.tag(), 16);
}

// The CCM MIC block E(A_0) xor T, in place in t.
void ccm_encrypt_tag(const Aes& aes, const Setup& s, uint8_t t[16]) {
    uint8_t a[16], k[16];
    counter_block(s, 0, a);
    aes.encrypt(a, k);
    for (int j = 0; j < 16; ++j) t[j] ^= k[j];
}

size_t blocks(size_t bytes) { return (bytes + 15) / 16; }

}  // namespace

void aes128_encrypt(const uint8_t key[16], const uint8_t in[16], uint8_t out[16]) { Aes(key).encrypt(in, out); }

uint8_t ctr_flags(uint8_t nf) { return uint8_t((((nf >> 5) & 3) << 6) | (nf & 7)); }

uint8_t cbc_flags(uint8_t nf, uint8_t mic_len) {
    return uint8_t((((nf >> 3) & 3) << 6) | (((mic_len - 2) / 2 & 7) << 3) | (nf & 7));
}

Layout layout(const Setup& s, const std::vector<uint8_t>& f) {
    Layout l;
    if (f.empty()) return l;
    const size_t len = f[0] & 0x7F;
    if (len < 2 || f.size() < 1 + len) return l;
    l.fcs_begin = len - 1;   // 1 + len - 2
    const size_t mic = s.mode == Mode::CbcMac || s.mode == Mode::Ccm ? s.mic_len : 0;
    l.body_begin = 1 + size_t(s.clear_len);
    if (l.fcs_begin < mic || l.body_begin > l.fcs_begin - mic) return l;
    l.mic_begin = l.body_end = l.fcs_begin - mic;
    l.fits = true;
    return l;
}

bool protect(const Setup& s, std::vector<uint8_t>& f) {
    const Layout l = layout(s, f);
    if (!l.fits || s.mode == Mode::Off) return false;
    const Aes aes(s.key);
    uint8_t t[16];
    switch (s.mode) {
    case Mode::Ctr: ctr_xor(aes, s, first_counter(s), f, l.body_begin, l.body_end); break;
    case Mode::CbcMac:
        cbc_tag(aes, s, l, f, t);
        std::copy(t, t + s.mic_len, f.begin() + long(l.mic_begin));
        break;
    case Mode::Ccm:
        ccm_tag(aes, s, l, f, t);
        ccm_encrypt_tag(aes, s, t);
        ctr_xor(aes, s, first_counter(s), f, l.body_begin, l.body_end);
        std::copy(t, t + s.mic_len, f.begin() + long(l.mic_begin));
        break;
    case Mode::Off: break;
    }
    return true;
}

void encrypt_loaded(const Setup& s, std::vector<uint8_t>& f, size_t end) {
    const Layout l = layout(s, f);
    if (!l.fits || (s.mode != Mode::Ctr && s.mode != Mode::Ccm) || end <= l.body_begin) return;
    ctr_xor(Aes(s.key), s, first_counter(s), f, l.body_begin, std::min(end, l.body_end));
}

bool unprotect(const Setup& s, std::vector<uint8_t>& f) {
    const Layout l = layout(s, f);
    const bool has_mic = s.mode == Mode::CbcMac || s.mode == Mode::Ccm;
    if (s.mode == Mode::Off) return false;
    if (!l.fits) {   // too short: nothing decrypted; a MIC check reports failure in the last byte
        if (has_mic && !f.empty() && (f[0] & 0x7F) >= 3 && f.size() >= size_t(f[0] & 0x7F) + 1)
            f[size_t(f[0] & 0x7F) - 2] = kMicFailed;
        return false;
    }
    const Aes aes(s.key);
    uint8_t t[16];
    bool ok = true;
    switch (s.mode) {
    case Mode::Ctr: ctr_xor(aes, s, first_counter(s), f, l.body_begin, l.body_end); return true;
    case Mode::CbcMac: cbc_tag(aes, s, l, f, t); break;
    case Mode::Ccm:
        ctr_xor(aes, s, first_counter(s), f, l.body_begin, l.body_end);
        ccm_tag(aes, s, l, f, t);
        ccm_encrypt_tag(aes, s, t);   // compare with the MIC as sent (encrypted)
        break;
    case Mode::Off: break;
    }
    ok = std::equal(t, t + s.mic_len, f.begin() + long(l.mic_begin));
    f[l.fcs_begin - 1] = ok ? kMicOk : kMicFailed;
    return ok;
}

uint64_t saes_ns() { return kBlockNs; }

uint64_t inline_ns(Mode mode, size_t clear_len, size_t body_len, bool cbc_head) {
    switch (mode) {
    case Mode::Ctr: return kCtrSetupNs + kBlockNs * blocks(body_len);
    case Mode::CbcMac: return kBlockNs * blocks(body_len + (cbc_head ? 1 : 0));
    case Mode::Ccm: {
        const size_t auth = 1 + (clear_len ? blocks(2 + clear_len) : 0) + blocks(body_len);
        return kBlockNs * (auth + 1 + blocks(body_len));
    }
    case Mode::Off: return 0;
    }
    return 0;
}

uint64_t inline_ns(const Setup& s, const std::vector<uint8_t>& f) {
    const Layout l = layout(s, f);
    if (!l.fits) return kBlockNs;   // nothing to do but notice it
    return inline_ns(s.mode, s.clear_len, l.body_end - l.body_begin, s.cbc_head);
}

}  // namespace sim::cc2420_sec
