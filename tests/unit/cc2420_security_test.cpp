// The CC2420 model's security engine driven over SPI as a driver would: keys and nonces into
// RAM (little endian), SECCTRL0/1, the frame into a FIFO, a strobe, ENC_BUSY polled, the
// result read back. Checked against IEEE 802.15.4-2006 Annex C (C.2.1 beacon MIC-64, C.2.2 data
// ENC, C.2.3 command ENC-MIC-64), against OpenSSL's own CCM and CTR on random frames, and on
// the air between two chips; plus the datasheet's operation times and the misuse cases.
#include <gtest/gtest.h>
#include <openssl/evp.h>

#include <random>
#include <tuple>

#include "cc2420_peer.hpp"
#include "radio/cc2420_security.hpp"

namespace {

using namespace radio_test;
using Model = sim::Cc2420Model;
namespace c = cc2420;
using Bytes = std::vector<uint8_t>;

// One chip on a nanosecond clock of its own, powered, oscillator running.
struct Chip {
    uint64_t t = 0, wake = UINT64_MAX;
    Model m{Model::Env{[this] { return t; }, [this](uint64_t at) { wake = at; }, nullptr}};
    Chip() {
        m.set_vreg_en(true);
        m.set_resetn(true);
        strobe(c::SXOSCON);
        advance_ns(1000000);
    }
    void advance_ns(uint64_t d) {
        const uint64_t end = t + d;
        while (wake <= end) {
            t = std::max(t, wake);
            wake = UINT64_MAX;
            m.service();
        }
        t = end;
    }
    uint8_t strobe(uint8_t s) { return Bench::strobe(m, s); }
    bool busy() { return strobe(c::SNOP) & c::ENC_BUSY; }
    // Polls ENC_BUSY every 100 ns; returns how long it stayed set.
    uint64_t wait_idle() {
        uint64_t waited = 0;
        while (busy() && waited < 10000000) {
            advance_ns(100);
            waited += 100;
        }
        return waited;
    }
    void write_reg(uint8_t r, uint16_t v) { Bench::write_reg(m, r, v); }
    void write_ram(uint16_t a, const Bytes& b) { peer_write_ram(m, a, b); }
    // 16 bytes given in the standard's order go into RAM reversed, as the chip keeps them.
    void write_ram_reversed(uint16_t a, const Bytes& b) { write_ram(a, Bytes(b.rbegin(), b.rend())); }
    Bytes read_ram(uint16_t a, size_t n) {
        m.set_csn(false);
        m.spi_byte(uint8_t(c::kRamAccess | (a & 0x7F)));
        m.spi_byte(uint8_t(((a >> 1) & 0xC0) | c::kRamRead));
        Bytes out;
        for (size_t i = 0; i < n; ++i) out.push_back(m.spi_byte(0));
        m.set_csn(true);
        return out;
    }
    void load_fifo(uint8_t fifo_reg, const Bytes& frame) {
        m.set_csn(false);
        m.spi_byte(fifo_reg);
        for (uint8_t b : frame) m.spi_byte(b);
        m.set_csn(true);
    }
};

const Bytes kKeyC0 = {0xC0, 0xC1, 0xC2, 0xC3, 0xC4, 0xC5, 0xC6, 0xC7,
                      0xC8, 0xC9, 0xCA, 0xCB, 0xCC, 0xCD, 0xCE, 0xCF};

// The 13-byte CCM* nonce: source EUI-64, frame counter (MSB first), security level.
Bytes nonce13(uint32_t fc, uint8_t level) {
    return {0xAC, 0xDE, 0x48, 0x00, 0x00, 0x00, 0x00, 0x01, uint8_t(fc >> 24), uint8_t(fc >> 16), uint8_t(fc >> 8),
            uint8_t(fc), level};
}

// The chip's nonce block, standard order: flags (Adata when there is a header, L = 2),
// the nonce, block counter 1 (the first data block; the MIC block is counter 0).
Bytes nonce_block(const Bytes& n13, bool adata) {
    Bytes b{uint8_t(0x01 | (adata ? 0x08 : 0))};
    b.insert(b.end(), n13.begin(), n13.end());
    b.push_back(0x00);
    b.push_back(0x01);
    return b;
}

uint16_t secctrl0(uint16_t mode, int mic_len) {
    return uint16_t(c::SECCTRL0_SEC_CBC_HEAD | mode | uint16_t(((mic_len - 2) / 2) << c::SECCTRL0_SEC_M_SHIFT));
}

// A FIFO frame: the length byte, header, body, `mic` placeholder bytes, two FCS bytes.
Bytes fifo_frame(const Bytes& hdr, const Bytes& body, size_t mic) {
    Bytes f{uint8_t(hdr.size() + body.size() + mic + 2)};
    f.insert(f.end(), hdr.begin(), hdr.end());
    f.insert(f.end(), body.begin(), body.end());
    f.insert(f.end(), mic + 2, 0x00);
    return f;
}

Bytes hex_bytes(std::initializer_list<int> v) {
    Bytes b;
    for (int x : v) b.push_back(uint8_t(x));
    return b;
}

// Annex C vectors: header (a data), plaintext body, security level, expected body and MIC.
struct Vector {
    const char* name;
    Bytes hdr, body;
    uint8_t level;
    Bytes enc_body, mic;
};

std::vector<Vector> annex_c() {
    return {
        {"C.2.1 beacon MIC-64",
         hex_bytes({0x08, 0xD0, 0x84, 0x21, 0x43, 0x01, 0x00, 0x00, 0x00, 0x00, 0x48, 0xDE, 0xAC,
                    0x02, 0x05, 0x00, 0x00, 0x00, 0x55, 0xCF, 0x00, 0x00, 0x51, 0x52, 0x53, 0x54}),
         {}, 2, {}, hex_bytes({0x22, 0x3B, 0xC1, 0xEC, 0x84, 0x1A, 0xB5, 0x53})},
        {"C.2.2 data ENC",
         hex_bytes({0x69, 0xDC, 0x84, 0x21, 0x43, 0x02, 0x00, 0x00, 0x00, 0x00, 0x48, 0xDE, 0xAC,
                    0x01, 0x00, 0x00, 0x00, 0x00, 0x48, 0xDE, 0xAC, 0x04, 0x05, 0x00, 0x00, 0x00}),
         hex_bytes({0x61, 0x62, 0x63, 0x64}), 4, hex_bytes({0xD4, 0x3E, 0x02, 0x2B}), {}},
        {"C.2.3 command ENC-MIC-64",
         hex_bytes({0x2B, 0xDC, 0x84, 0x21, 0x43, 0x02, 0x00, 0x00, 0x00, 0x00, 0x48, 0xDE, 0xAC, 0xFF, 0xFF,
                    0x01, 0x00, 0x00, 0x00, 0x00, 0x48, 0xDE, 0xAC, 0x06, 0x05, 0x00, 0x00, 0x00, 0x01}),
         hex_bytes({0xCE}), 6, hex_bytes({0xD8}), hex_bytes({0x4F, 0xDE, 0x52, 0x90, 0x61, 0xF9, 0xC6, 0xF1})},
    };
}

// Key and nonce for `v` in both directions; SECCTRL0/1 for its level (CTR for ENC only).
void configure(Chip& ch, const Vector& v) {
    ch.write_ram_reversed(c::RAM_KEY0, kKeyC0);
    ch.write_ram_reversed(c::RAM_KEY1, kKeyC0);
    const Bytes nb = nonce_block(nonce13(5, v.level), true);
    ch.write_ram_reversed(c::RAM_TXNONCE, nb);
    ch.write_ram_reversed(c::RAM_RXNONCE, nb);
    const uint16_t mode = v.mic.empty() ? c::SEC_MODE_CTR : c::SEC_MODE_CCM;
    ch.write_reg(c::SECCTRL0, secctrl0(mode, v.mic.empty() ? 4 : int(v.mic.size())));
    ch.write_reg(c::SECCTRL1, uint16_t(v.hdr.size() << c::SECCTRL1_SEC_TXL_SHIFT | v.hdr.size()));
}

Bytes secured_mpdu(const Vector& v) {
    Bytes f = v.hdr;
    f.insert(f.end(), v.enc_body.begin(), v.enc_body.end());
    f.insert(f.end(), v.mic.begin(), v.mic.end());
    return f;
}

TEST(Cc2420Security, AnnexCVectorsThroughStxenc) {
    for (const Vector& v : annex_c()) {
        Chip ch;
        configure(ch, v);
        const Bytes f = fifo_frame(v.hdr, v.body, v.mic.size());
        ch.strobe(c::SFLUSHTX);
        ch.load_fifo(c::TXFIFO, Bytes(f.begin(), f.end() - 2 - long(v.mic.size())));   // no MIC, no FCS
        EXPECT_EQ(ch.strobe(c::STXENC) & c::ENC_BUSY, 0) << v.name;   // the status byte predates it
        EXPECT_TRUE(ch.busy()) << v.name;
        ch.wait_idle();
        const Bytes out = ch.read_ram(c::RAM_TXFIFO + 1, f[0] - 2u);
        EXPECT_EQ(out, secured_mpdu(v)) << v.name;
        EXPECT_EQ(ch.m.counters().sec_ops, 1u);
    }
}

TEST(Cc2420Security, AnnexCVectorsThroughSrxdecAndAFlippedByte) {
    for (const Vector& v : annex_c()) {
        for (int flip = 0; flip < 2; ++flip) {
            Chip ch;
            configure(ch, v);
            Bytes mpdu = secured_mpdu(v);
            if (flip) mpdu[mpdu.size() - 1 - v.mic.size()] ^= 0x01;   // the last byte before the MIC
            Bytes f{uint8_t(mpdu.size() + 2)};
            f.insert(f.end(), mpdu.begin(), mpdu.end());
            f.push_back(0xD0);   // RSSI and CRC_OK|correlation, as the chip writes them
            f.push_back(0xEC);
            ch.load_fifo(c::RXFIFO, f);
            ASSERT_EQ(ch.m.rx_fifo_bytes(), f.size());
            ch.strobe(c::SRXDEC);
            EXPECT_FALSE(ch.m.pin(Model::Pin::Fifop)) << "FIFOP inactive while decrypting";
            ch.wait_idle();
            const Bytes got = peer_read_frame(ch.m);
            ASSERT_EQ(got.size(), f.size()) << v.name;
            const size_t body_at = 1 + v.hdr.size();
            if (!flip) {
                const Bytes plain(got.begin() + long(body_at), got.begin() + long(body_at + v.body.size()));
                EXPECT_EQ(plain, v.body) << v.name;
            }
            if (!v.mic.empty()) {
                EXPECT_EQ(got[got.size() - 3], flip ? c::kSecMicFailed : c::kSecMicOk) << v.name << " flip " << flip;
                EXPECT_EQ(ch.m.counters().sec_mic_failed, uint64_t(flip)) << v.name;
            }
            EXPECT_EQ(got[got.size() - 1], 0xEC);   // the footer is left alone
        }
    }
}

// OpenSSL's CCM (L = 2) of `m` with header `a`: ciphertext then tag.
Bytes openssl_ccm(const Bytes& key, const Bytes& n13, const Bytes& a, const Bytes& m, int mic) {
    EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
    int n = 0;
    Bytes out(m.size() + size_t(mic));
    EVP_EncryptInit_ex(ctx, EVP_aes_128_ccm(), nullptr, nullptr, nullptr);
    EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_AEAD_SET_IVLEN, 13, nullptr);
    EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_AEAD_SET_TAG, mic, nullptr);
    EVP_EncryptInit_ex(ctx, nullptr, nullptr, key.data(), n13.data());
    EVP_EncryptUpdate(ctx, nullptr, &n, nullptr, int(m.size()));
    if (!a.empty()) EVP_EncryptUpdate(ctx, nullptr, &n, a.data(), int(a.size()));
    const uint8_t none = 0;   // an empty message still needs a non-null pointer for the tag
    EVP_EncryptUpdate(ctx, out.data(), &n, m.empty() ? &none : m.data(), int(m.size()));
    EVP_EncryptFinal_ex(ctx, out.data() + n, &n);
    EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_AEAD_GET_TAG, mic, out.data() + m.size());
    EVP_CIPHER_CTX_free(ctx);
    return out;
}

// OpenSSL's CTR from the counter block A_1.
Bytes openssl_ctr(const Bytes& key, const Bytes& n13, const Bytes& m) {
    Bytes iv{0x01};
    iv.insert(iv.end(), n13.begin(), n13.end());
    iv.push_back(0x00);
    iv.push_back(0x01);
    EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
    int n = 0;
    Bytes out(m.size());
    EVP_EncryptInit_ex(ctx, EVP_aes_128_ctr(), nullptr, key.data(), iv.data());
    EVP_EncryptUpdate(ctx, out.data(), &n, m.data(), int(m.size()));
    EVP_CIPHER_CTX_free(ctx);
    return out;
}

Bytes random_bytes(std::mt19937& rng, size_t n) {
    Bytes b(n);
    for (auto& x : b) x = uint8_t(rng());
    return b;
}

// Random keys, nonces, header and body lengths, every MIC length, against OpenSSL.
TEST(Cc2420Security, RandomFramesMatchOpenSslCcmAndCtr) {
    std::mt19937 rng(2420);
    for (int round = 0; round < 120; ++round) {
        const int mic = round % 8 == 7 ? 0 : 4 + 2 * (round % 7);   // 4..16, and CTR alone
        Chip ch;
        const Bytes key = random_bytes(rng, 16), n13 = random_bytes(rng, 13);
        const size_t la = rng() % 30, lm = rng() % (125 - la - size_t(mic) - 2 + 1);
        const Bytes a = random_bytes(rng, la), m = random_bytes(rng, lm);
        ch.write_ram_reversed(c::RAM_KEY1, key);   // SEC_TXKEYSEL = 1
        ch.write_ram_reversed(c::RAM_TXNONCE, nonce_block(n13, la > 0));
        ch.write_reg(c::SECCTRL0, uint16_t(secctrl0(mic ? c::SEC_MODE_CCM : c::SEC_MODE_CTR, mic ? mic : 4) |
                                           c::SECCTRL0_SEC_TXKEYSEL));
        ch.write_reg(c::SECCTRL1, uint16_t(la << c::SECCTRL1_SEC_TXL_SHIFT));
        const Bytes f = fifo_frame(a, m, size_t(mic));
        ch.strobe(c::SFLUSHTX);
        ch.load_fifo(c::TXFIFO, f);   // this time with placeholder MIC and FCS bytes
        ch.strobe(c::STXENC);
        ch.wait_idle();
        const Bytes out = ch.read_ram(uint16_t(c::RAM_TXFIFO + 1 + la), lm + size_t(mic));
        const Bytes want = mic ? openssl_ccm(key, n13, a, m, mic) : openssl_ctr(key, n13, m);
        ASSERT_EQ(out, want) << "round " << round << " la " << la << " lm " << lm << " M " << mic;
        EXPECT_EQ(ch.read_ram(c::RAM_TXFIFO + 1, la), a);   // the header stays in clear
    }
}

// Two chips 2 m apart: STXON with CCM in-line security, SRXDEC at the receiver.
TEST(Cc2420Security, InlineTxAtStxonAndSrxdecOverTheAir) {
    Bench b;
    Model& tx = b.add_peer({0, 0});
    Model& rx = b.add_peer({2, 0});
    const Bytes n13 = nonce13(77, 5);
    for (Model* m : {&tx, &rx}) {
        peer_write_ram(*m, c::RAM_KEY0, Bytes(kKeyC0.rbegin(), kKeyC0.rend()));
        const Bytes nb = nonce_block(n13, true);
        peer_write_ram(*m, m == &tx ? c::RAM_TXNONCE : c::RAM_RXNONCE, Bytes(nb.rbegin(), nb.rend()));
        Bench::write_reg(*m, c::SECCTRL0, secctrl0(c::SEC_MODE_CCM, 4));   // KEYSELs 0
        Bench::write_reg(*m, c::SECCTRL1, uint16_t(15 << c::SECCTRL1_SEC_TXL_SHIFT | 15));
    }
    Bench::strobe(rx, c::SRXON);
    b.advance_us(400);
    Bytes hdr = data_frame(9, 0xFFFF, 0xFFFF, false);   // 9-byte MAC header + "xy"
    hdr.resize(9);
    hdr[0] = 0x49;   // data, security enabled, PAN ID compression
    hdr[1] = 0x98;   // short addresses, frame version 1
    hdr.insert(hdr.end(), {0x0D, 77, 0, 0, 0, 0});     // aux header: level 5, key id mode 1
    const Bytes body = {'s', 'e', 'c', 'r', 'e', 't', '!', 0x01, 0x02};
    Bytes mpdu = hdr;
    mpdu.insert(mpdu.end(), body.begin(), body.end());
    mpdu.insert(mpdu.end(), 4, 0x00);   // MIC placeholder
    b.peer_send(tx, mpdu);               // STXON: encrypted in place, then on air
    EXPECT_TRUE(Bench::strobe(tx, c::SNOP) & c::ENC_BUSY);
    b.advance_us(3000);
    ASSERT_EQ(rx.rx_fifo_bytes(), mpdu.size() + 3);
    const Bytes on_air = openssl_ccm(kKeyC0, n13, hdr, body, 4);
    // The sender's TX FIFO holds what went out.
    for (size_t i = 0; i < on_air.size(); ++i) EXPECT_EQ(tx.ram(uint16_t(1 + hdr.size() + i)), on_air[i]) << i;
    Bench::strobe(rx, c::SRXDEC);
    b.advance_us(300);
    EXPECT_FALSE(Bench::strobe(rx, c::SNOP) & c::ENC_BUSY);
    const Bytes got = peer_read_frame(rx);
    ASSERT_EQ(got.size(), mpdu.size() + 3);
    EXPECT_EQ(Bytes(got.begin() + 1, got.begin() + 1 + long(hdr.size())), hdr);
    EXPECT_EQ(Bytes(got.begin() + 1 + long(hdr.size()), got.begin() + 1 + long(hdr.size() + body.size())), body);
    EXPECT_EQ(got[got.size() - 3], c::kSecMicOk);
    EXPECT_TRUE(got.back() & c::kFooterCrcOk);   // the FCS on air covered the encrypted frame
}

}  // namespace

namespace {

// SEC_MODE 1: CBC-MAC with a zero IV over [length of the body] + body, every MIC length,
// against OpenSSL's AES-128-CBC (the last ciphertext block of the zero-padded input).
TEST(Cc2420Security, CbcMacEveryMicLengthAgainstOpenSslCbc) {
    std::mt19937 rng(15);
    for (int mic = 4; mic <= 16; mic += 2) {
        Chip ch;
        const Bytes key = random_bytes(rng, 16), hdr = random_bytes(rng, 11), body = random_bytes(rng, 20 + mic);
        ch.write_ram_reversed(c::RAM_KEY0, key);
        ch.write_reg(c::SECCTRL0, secctrl0(c::SEC_MODE_CBC_MAC, mic));   // TXKEYSEL 0
        ch.write_reg(c::SECCTRL1, uint16_t(hdr.size() << c::SECCTRL1_SEC_TXL_SHIFT | hdr.size()));
        ch.strobe(c::SFLUSHTX);
        ch.load_fifo(c::TXFIFO, fifo_frame(hdr, body, size_t(mic)));
        ch.strobe(c::STXENC);
        ch.wait_idle();
        Bytes in{uint8_t(body.size())};
        in.insert(in.end(), body.begin(), body.end());
        in.resize((in.size() + 15) / 16 * 16, 0);
        Bytes cbc(in.size());
        const uint8_t iv[16] = {};
        int n = 0;
        EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
        EVP_EncryptInit_ex(ctx, EVP_aes_128_cbc(), nullptr, key.data(), iv);
        EVP_CIPHER_CTX_set_padding(ctx, 0);
        EVP_EncryptUpdate(ctx, cbc.data(), &n, in.data(), int(in.size()));
        EVP_CIPHER_CTX_free(ctx);
        const Bytes want(cbc.end() - 16, cbc.end() - 16 + mic);
        EXPECT_EQ(ch.read_ram(uint16_t(1 + hdr.size() + body.size()), size_t(mic)), want) << "M " << mic;
        EXPECT_EQ(ch.read_ram(uint16_t(1 + hdr.size()), body.size()), body);   // not encrypted
        // The same frame verified by SRXDEC (RX key KEY1 at reset: select KEY0).
        ch.write_reg(c::SECCTRL0, secctrl0(c::SEC_MODE_CBC_MAC, mic));
        Bytes f = fifo_frame(hdr, body, 0);
        f[0] = uint8_t(f[0] + mic);
        f.insert(f.end() - 2, want.begin(), want.end());
        ch.load_fifo(c::RXFIFO, f);
        ch.strobe(c::SRXDEC);
        ch.wait_idle();
        EXPECT_EQ(peer_read_frame(ch.m)[f.size() - 3], c::kSecMicOk) << "M " << mic;
    }
}

// Random CCM frames at every MIC length, each protected by STXENC on one chip and checked by
// SRXDEC on another: the plaintext comes back and the MIC result is 0x00.
TEST(Cc2420Security, CcmRoundTripEveryMicLength) {
    std::mt19937 rng(7);
    for (int mic = 4; mic <= 16; mic += 2) {
        Chip a, b;
        const Bytes key = random_bytes(rng, 16), n13 = random_bytes(rng, 13);
        const Bytes hdr = random_bytes(rng, 15), body = random_bytes(rng, 40);
        for (Chip* ch : {&a, &b}) {
            ch->write_ram_reversed(c::RAM_KEY1, key);   // reset KEYSELs: KEY1
            ch->write_ram_reversed(c::RAM_TXNONCE, nonce_block(n13, true));
            ch->write_ram_reversed(c::RAM_RXNONCE, nonce_block(n13, true));
            ch->write_reg(c::SECCTRL0, uint16_t(secctrl0(c::SEC_MODE_CCM, mic) | 0xE0));
            ch->write_reg(c::SECCTRL1, uint16_t(15 << c::SECCTRL1_SEC_TXL_SHIFT | 15));
        }
        const Bytes f = fifo_frame(hdr, body, size_t(mic));
        a.load_fifo(c::TXFIFO, f);
        a.strobe(c::STXENC);
        a.wait_idle();
        Bytes sent = a.read_ram(c::RAM_TXFIFO, f.size() - 2);
        EXPECT_NE(Bytes(sent.begin() + 16, sent.begin() + 56), body);   // encrypted
        sent.push_back(0x00);
        sent.push_back(0x80);
        b.load_fifo(c::RXFIFO, sent);
        b.strobe(c::SRXDEC);
        b.wait_idle();
        const Bytes got = peer_read_frame(b.m);
        EXPECT_EQ(Bytes(got.begin() + 16, got.begin() + 56), body) << "M " << mic;
        EXPECT_EQ(got[got.size() - 3], c::kSecMicOk) << "M " << mic;
    }
}

// FIPS-197 appendix C.1: SAES encrypts SABUF in place with the SAKEYSEL key in 14 us.
TEST(Cc2420Security, SaesFips197VectorAndItsTime) {
    Chip ch;
    Bytes key(16), pt(16);
    for (int i = 0; i < 16; ++i) {
        key[size_t(i)] = uint8_t(i);
        pt[size_t(i)] = uint8_t(i * 0x11);
    }
    ch.write_ram_reversed(c::RAM_KEY1, key);   // SEC_SAKEYSEL = 1 at reset
    ch.write_ram(c::RAM_SABUF, pt);
    ch.strobe(c::SAES);
    EXPECT_EQ(ch.read_ram(c::RAM_SABUF, 16), pt) << "the result lands when ENC_BUSY ends";
    const uint64_t busy = ch.wait_idle();
    EXPECT_EQ(busy, 14000u);
    EXPECT_EQ(ch.read_ram(c::RAM_SABUF, 16), hex_bytes({0x69, 0xC4, 0xE0, 0xD8, 0x6A, 0x7B, 0x04, 0x30, 0xD8, 0xCD,
                                                        0xB7, 0x80, 0x70, 0xB4, 0xC5, 0x5A}));
}

// The operation times against the datasheet's table 8 (within 3 us): CCM l(a)=50 l(m)=69 M=8
// 222 us, CTR l(m)=15 99 us, CBC-MAC l(a)=17 l(m)=98 M=12 99 us, stand-alone 14 us. (The table's
// CCM and CBC-MAC frames are longer than a FIFO frame can be, so they are checked on the formula.)
TEST(Cc2420Security, OperationTimesMatchTheDatasheetTable) {
    namespace s = sim::cc2420_sec;
    EXPECT_NEAR(double(s::inline_ns(s::Mode::Ccm, 50, 69, true)) / 1000, 222, 3);
    EXPECT_NEAR(double(s::inline_ns(s::Mode::Ctr, 0, 15, true)) / 1000, 99, 3);
    EXPECT_NEAR(double(s::inline_ns(s::Mode::CbcMac, 17, 98, true)) / 1000, 99, 3);
    EXPECT_EQ(s::saes_ns(), 14000u);
}

// ENC_BUSY over SPI for our frame shape: CCM l(a)=15 l(m)=20 M=4 is B0, 2 header blocks, 2 body
// blocks, A0 and 2 key stream blocks: 8 AES blocks, 112 us. CTR over 20 bytes: 85 + 2 x 14 us.
TEST(Cc2420Security, EncBusyLastsTheOperationTime) {
    for (const auto& [mode, mic, us] : {std::tuple<uint16_t, int, uint64_t>{c::SEC_MODE_CCM, 4, 112},
                                        std::tuple<uint16_t, int, uint64_t>{c::SEC_MODE_CTR, 0, 113}}) {
        Chip ch;
        ch.write_reg(c::SECCTRL0, secctrl0(mode, mic ? mic : 4));
        ch.write_reg(c::SECCTRL1, uint16_t(15 << c::SECCTRL1_SEC_TXL_SHIFT | 15));
        ch.load_fifo(c::TXFIFO, fifo_frame(Bytes(15, 0x11), Bytes(20, 0x22), size_t(mic)));
        ch.strobe(c::STXENC);
        EXPECT_EQ(ch.wait_idle(), us * 1000) << "mode " << mode;
    }
}

TEST(Cc2420Security, StrobesWhileBusyAreIgnored) {
    Chip ch;
    ch.write_ram(c::RAM_SABUF, Bytes(16, 0x00));
    ch.strobe(c::SAES);
    ch.advance_ns(5000);
    ch.strobe(c::SAES);   // ignored: one encryption, not two
    ch.wait_idle();
    uint8_t once[16], zero[16] = {}, key[16] = {};
    sim::cc2420_sec::aes128_encrypt(key, zero, once);
    EXPECT_EQ(ch.read_ram(c::RAM_SABUF, 16), Bytes(once, once + 16));
    EXPECT_EQ(ch.m.counters().sec_ops, 1u);
    EXPECT_EQ(ch.m.counters().strobes_ignored, 1u);
}

TEST(Cc2420Security, SrxdecWithoutAFrameIsIgnoredAndAShortFrameFails) {
    Chip ch;
    ch.write_reg(c::SECCTRL0, secctrl0(c::SEC_MODE_CCM, 8));
    ch.write_reg(c::SECCTRL1, 15);
    ch.strobe(c::SRXDEC);
    EXPECT_FALSE(ch.busy());
    EXPECT_EQ(ch.m.counters().sec_ops, 0u);
    const Bytes f = {9, 1, 2, 3, 4, 5, 6, 7, 0xD0, 0x80};   // 9 bytes: no room for 15 + 8
    ch.load_fifo(c::RXFIFO, f);
    ch.strobe(c::SRXDEC);
    ch.wait_idle();
    const Bytes got = peer_read_frame(ch.m);
    EXPECT_EQ(Bytes(got.begin(), got.begin() + 7), Bytes(f.begin(), f.begin() + 7));
    EXPECT_EQ(got[7], c::kSecMicFailed);
    EXPECT_EQ(ch.m.counters().sec_mic_failed, 1u);
}

// STXENC before the frame is loaded waits with ENC_BUSY set; SFLUSHTX drops it.
TEST(Cc2420Security, StxencWaitsForThePlaintextAndSflushtxDropsIt) {
    const Vector v = annex_c()[2];
    Chip ch;
    configure(ch, v);
    ch.strobe(c::STXENC);
    ch.advance_ns(1000000);
    EXPECT_TRUE(ch.busy());
    const Bytes f = fifo_frame(v.hdr, v.body, v.mic.size());
    ch.load_fifo(c::TXFIFO, Bytes(f.begin(), f.end() - 2 - long(v.mic.size())));
    ch.wait_idle();
    EXPECT_EQ(ch.read_ram(c::RAM_TXFIFO + 1, f[0] - 2u), secured_mpdu(v));
    ch.strobe(c::SFLUSHTX);
    ch.strobe(c::STXENC);
    ch.advance_ns(1000000);
    EXPECT_TRUE(ch.busy());
    ch.strobe(c::SFLUSHTX);
    EXPECT_FALSE(ch.busy());
    EXPECT_EQ(ch.m.counters().sec_ops, 1u);
}

// STXON while STXENC still runs sends STXENC's result once, not encrypted twice.
TEST(Cc2420Security, StxonDuringStxencSendsItsResult) {
    const Vector v = annex_c()[2];
    Chip ch;
    configure(ch, v);
    const Bytes f = fifo_frame(v.hdr, v.body, v.mic.size());
    ch.load_fifo(c::TXFIFO, f);
    ch.strobe(c::STXENC);
    ch.strobe(c::STXON);
    ch.wait_idle();
    EXPECT_EQ(ch.read_ram(c::RAM_TXFIFO + 1, f[0] - 2u), secured_mpdu(v));
    EXPECT_EQ(ch.m.counters().sec_ops, 1u);
}

// SEC_MODE 0: STXON leaves the TX FIFO as it was and the engine idle.
TEST(Cc2420Security, SecModeOffTouchesNothing) {
    Chip ch;
    ch.write_reg(c::SECCTRL0, c::kResetSecctrl0);
    const Bytes f = fifo_frame(Bytes(15, 0x33), Bytes(20, 0x44), 4);
    ch.load_fifo(c::TXFIFO, f);
    ch.strobe(c::STXON);
    EXPECT_FALSE(ch.busy());
    EXPECT_EQ(ch.read_ram(c::RAM_TXFIFO, f.size() - 2), Bytes(f.begin(), f.end() - 2));
    EXPECT_EQ(ch.m.counters().sec_ops, 0u);
}

}  // namespace

namespace {

// The RX FIFO's RAM (0x080-0x0FF) holds the frames as received, and the decrypted frame after
// SRXDEC: a driver may read the plaintext by RAM access, as OpenWSN's does.
TEST(Cc2420Security, SrxdecResultIsInTheRxFifoRam) {
    const Vector v = annex_c()[2];
    Chip ch;
    configure(ch, v);
    ch.load_fifo(c::RXFIFO, {3, 0x02, 0x00, 0x00});   // one 3-byte frame first: ours starts at 0x084
    peer_read_frame(ch.m);
    Bytes f{uint8_t(secured_mpdu(v).size() + 2)};
    const Bytes mpdu = secured_mpdu(v);
    f.insert(f.end(), mpdu.begin(), mpdu.end());
    f.insert(f.end(), {0xD0, 0xEC});
    ch.load_fifo(c::RXFIFO, f);
    EXPECT_EQ(ch.read_ram(c::RAM_RXFIFO + 4, f.size()), f);
    ch.strobe(c::SRXDEC);
    ch.wait_idle();
    const Bytes ram = ch.read_ram(uint16_t(c::RAM_RXFIFO + 4), f.size());
    EXPECT_EQ(ram[1 + v.hdr.size()], 0xCE);                 // the plaintext
    EXPECT_EQ(ram[f.size() - 3], c::kSecMicOk);             // the MIC result
    EXPECT_EQ(peer_read_frame(ch.m), ram);                  // the same through the RXFIFO register
}

// STXONCCA: in-line security when it sends; when it does not (not in RX), the FIFO is untouched.
TEST(Cc2420Security, StxonccaSecuresOnlyWhenItSends) {
    const Vector v = annex_c()[2];
    Chip ch;
    configure(ch, v);
    const Bytes f = fifo_frame(v.hdr, v.body, v.mic.size());
    ch.load_fifo(c::TXFIFO, f);
    ch.strobe(c::STXONCCA);   // idle, not receiving: refused
    EXPECT_EQ(ch.read_ram(c::RAM_TXFIFO, f.size() - 2), Bytes(f.begin(), f.end() - 2));
    EXPECT_EQ(ch.m.counters().sec_ops, 0u);
    EXPECT_EQ(ch.m.counters().tx_frames, 0u);
    // On a medium, listening on a clear channel: it sends, secured.
    Bench b;
    Model& tx = b.add_peer({0, 0});
    peer_write_ram(tx, c::RAM_KEY0, Bytes(kKeyC0.rbegin(), kKeyC0.rend()));
    const Bytes nb = nonce_block(nonce13(5, v.level), true);
    peer_write_ram(tx, c::RAM_TXNONCE, Bytes(nb.rbegin(), nb.rend()));
    Bench::write_reg(tx, c::SECCTRL0, secctrl0(c::SEC_MODE_CCM, 8));
    Bench::write_reg(tx, c::SECCTRL1, uint16_t(v.hdr.size() << c::SECCTRL1_SEC_TXL_SHIFT));
    Bench::strobe(tx, c::SRXON);
    b.advance_us(400);
    tx.set_csn(false);
    tx.spi_byte(c::TXFIFO);
    for (uint8_t x : f) tx.spi_byte(x);
    tx.set_csn(true);
    Bench::strobe(tx, c::STXONCCA);
    EXPECT_EQ(tx.counters().tx_frames, 1u);
    const Bytes want = secured_mpdu(v);
    for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(tx.ram(uint16_t(1 + i)), want[i]) << i;
}

}  // namespace

namespace {

// STXON with only part of the body loaded: a TX underflow, and the part on air is ciphertext
// (the same bytes the whole frame would have had there), never the plaintext.
TEST(Cc2420Security, InlineUnderflowSendsNoPlaintext) {
    const Bytes hdr(15, 0x11), body = {'p', 'l', 'a', 'i', 'n', 't', 'e', 'x', 't', '!'};
    Bytes whole;
    for (int part = 0; part < 2; ++part) {
        Chip ch;
        ch.write_ram_reversed(c::RAM_KEY0, kKeyC0);
        ch.write_ram_reversed(c::RAM_TXNONCE, nonce_block(nonce13(9, 5), true));
        ch.write_reg(c::SECCTRL0, secctrl0(c::SEC_MODE_CCM, 4));
        ch.write_reg(c::SECCTRL1, uint16_t(15 << c::SECCTRL1_SEC_TXL_SHIFT));
        const Bytes f = fifo_frame(hdr, body, 4);
        ch.load_fifo(c::TXFIFO, Bytes(f.begin(), f.begin() + (part ? 16 + 6 : 16 + 10)));
        ch.strobe(c::STXON);
        const Bytes out = ch.read_ram(c::RAM_TXFIFO + 16, 6);
        if (!part) {
            whole = out;
            EXPECT_EQ(ch.m.counters().tx_underflow, 0u);
        } else {
            EXPECT_EQ(out, whole);   // the first 6 body bytes, encrypted as in the whole frame
            EXPECT_NE(out, Bytes(body.begin(), body.begin() + 6));
            EXPECT_EQ(ch.m.counters().tx_underflow, 1u);
        }
    }
}

}  // namespace
