/* The CC2420 security engine the way a MicaZ driver uses it. Node 1 (PROBE_ROLE 1): SAES on the
 * FIPS-197 vector, STXENC on IEEE 802.15.4-2006 Annex C.2.3 (command frame, ENC-MIC-64), then two
 * frames secured in-line at STXON (CCM, MIC-32, 15 header bytes in clear), the second under a
 * wrong key. Node 2 (PROBE_ROLE 2): reads each frame's header from the RX FIFO, builds the nonce
 * from its source address and frame counter, SRXDEC, and reads the plaintext and the MIC result
 * (0x00 the first frame, 0xFF the second). Keys and nonces go into RAM reversed (little endian). */
#include <string.h>
#include <util/delay.h>

#include "probe.h"

#ifndef PROBE_ROLE
#define PROBE_ROLE 1
#endif

#define CC_SRXDEC 0x0C
#define CC_STXENC 0x0D
#define CC_SAES 0x0E
#define CC_SECCTRL1 0x1A
#define CC_RAM_KEY0 0x100
#define CC_RAM_RXNONCE 0x110
#define CC_RAM_SABUF 0x120
#define CC_RAM_KEY1 0x130
#define CC_RAM_TXNONCE 0x140
#define ENC_BUSY 0x10
#define SECCTRL0_CCM_MIC(m) (0x0100 | (((m) - 2) / 2) << 2 | 3)   /* CBC_HEAD, KEYSELs 0, CCM */
#define PAN 0x2222

static const uint8_t kKey[16] = {0xC0, 0xC1, 0xC2, 0xC3, 0xC4, 0xC5, 0xC6, 0xC7,
                                 0xC8, 0xC9, 0xCA, 0xCB, 0xCC, 0xCD, 0xCE, 0xCF};
static const uint8_t kBody[10] = {'s', 'e', 'c', 'u', 'r', 'e', 'd', '!', 0x12, 0x34};

static void write_reversed(uint16_t a, const uint8_t* p) {
    uint8_t r[16];
    for (uint8_t i = 0; i < 16; ++i) r[i] = p[15 - i];
    cc_write_ram(a, r, 16);
}

static uint16_t wait_idle(void) {   /* polls ENC_BUSY; returns the polls it took */
    uint16_t n = 0;
    while ((cc_strobe(CC_SNOP) & ENC_BUSY) && n < 60000) ++n;
    return n;
}

/* The nonce block for a sender's short address, frame counter and level (standard order
 * flags 0x09, EUI-64 A1:00:00:00:00:00:HH:LL, counter MSB first, level, block counter 1). */
static void write_nonce(uint16_t a, uint16_t src, uint32_t fc, uint8_t level) {
    const uint8_t n[16] = {0x09, 0xA1, 0, 0, 0, 0, 0, (uint8_t)(src >> 8), (uint8_t)src, (uint8_t)(fc >> 24),
                           (uint8_t)(fc >> 16), (uint8_t)(fc >> 8), (uint8_t)fc, level, 0x00, 0x01};
    write_reversed(a, n);
}

static void radio_up(uint16_t short_addr) {
    cc_init();
    cc_write_reg(CC_IOCFG0, 127);   /* FIFOP on whole frames */
    cc_set_addresses(PAN, short_addr, 0);
    write_reversed(CC_RAM_KEY0, kKey);
    cc_write_reg(CC_SECCTRL0, SECCTRL0_CCM_MIC(4));
    cc_write_reg(CC_SECCTRL1, 15 << 8 | 15);
}

#if PROBE_ROLE == 2
static uint8_t spi(uint8_t b) {
    SPDR = b;
    while (!(SPSR & _BV(SPIF))) {}
    return SPDR;
}

/* Reads n bytes of the RX FIFO (continues where the last read stopped). */
static void read_rx(uint8_t* p, uint8_t n) {
    PORTB &= (uint8_t)~_BV(0);
    spi(CC_RXFIFO | 0x40);
    while (n--) *p++ = spi(0);
    PORTB |= _BV(0);
}

/* One frame: header first, then the nonce from it, SRXDEC, then the rest. Returns the MIC result. */
static uint8_t receive(uint8_t* body_ok) {
    uint8_t h[16], rest[20];
    while (!CC_PIN_FIFOP()) {}
    read_rx(h, 16);   /* length, 9 MAC header bytes, 6 aux header bytes */
    const uint16_t src = (uint16_t)(h[8] | h[9] << 8);
    const uint32_t fc = (uint32_t)h[11] | (uint32_t)h[12] << 8 | (uint32_t)h[13] << 16 | (uint32_t)h[14] << 24;
    write_nonce(CC_RAM_RXNONCE, src, fc, h[10] & 7);
    cc_strobe(CC_SRXDEC);
    wait_idle();
    const uint8_t left = (uint8_t)(h[0] - 15);   /* body, MIC, footer */
    read_rx(rest, left);
    *body_ok = left == sizeof kBody + 4 + 2 && memcmp(rest, kBody, sizeof kBody) == 0;
    return rest[left - 3];
}

int main(void) {
    probe_uart_init();
    probe_print("probe security receiver\n");
    radio_up(0x0002);
    cc_strobe(CC_SRXON);
    cc_strobe(CC_SFLUSHRX);
    uint8_t body_ok = 0;
    uint8_t mic = receive(&body_ok);
    probe_check(body_ok, "srxdec_plaintext", "SRXDEC did not give back the plaintext");
    probe_check(mic == 0x00, "srxdec_mic_ok", "the MIC of a good frame did not check");
    mic = receive(&body_ok);
    probe_check(mic == 0xFF, "srxdec_mic_wrong_key", "a frame under another key passed");
    probe_done();
    return 0;
}
#else
/* An alley frame (level 5: 0x0D, key id mode 1) with frame counter fc, MIC placeholders. */
static void send_secured(uint32_t fc) {
    const uint8_t f[] = {31, 0x49, 0x98, (uint8_t)fc, (uint8_t)PAN, (uint8_t)(PAN >> 8), 0xFF, 0xFF, 0x01, 0x00,
                         0x0D, (uint8_t)fc, (uint8_t)(fc >> 8), (uint8_t)(fc >> 16), (uint8_t)(fc >> 24), 0x01};
    write_nonce(CC_RAM_TXNONCE, 0x0001, fc, 5);
    cc_strobe(CC_SFLUSHTX);
    cc_write_txfifo(f, sizeof f);
    cc_write_txfifo(kBody, sizeof kBody);   /* the MIC is the engine's */
    cc_strobe(CC_STXON);
    while (cc_strobe(CC_SNOP) & _BV(3)) {}   /* TX_ACTIVE */
}

static void check_saes(void) {
    static const uint8_t want[16] = {0x69, 0xC4, 0xE0, 0xD8, 0x6A, 0x7B, 0x04, 0x30,
                                     0xD8, 0xCD, 0xB7, 0x80, 0x70, 0xB4, 0xC5, 0x5A};
    uint8_t k[16], b[16];
    for (uint8_t i = 0; i < 16; ++i) {
        k[i] = i;
        b[i] = (uint8_t)(i * 0x11);
    }
    write_reversed(CC_RAM_KEY1, k);
    cc_write_reg(CC_SECCTRL0, 0x0080);   /* SAKEYSEL: KEY1 */
    cc_write_ram(CC_RAM_SABUF, b, 16);
    cc_strobe(CC_SAES);
    const uint8_t busy = cc_strobe(CC_SNOP) & ENC_BUSY;
    wait_idle();
    cc_read_ram(CC_RAM_SABUF, b, 16);
    probe_check(busy != 0, "saes_enc_busy", "ENC_BUSY not set after SAES");
    probe_check(memcmp(b, want, 16) == 0, "saes_fips197", "SAES gave the wrong ciphertext");
}

static void check_stxenc_annex_c23(void) {
    static const uint8_t f[] = {40,   0x2B, 0xDC, 0x84, 0x21, 0x43, 0x02, 0x00, 0x00, 0x00, 0x00,
                                0x48, 0xDE, 0xAC, 0xFF, 0xFF, 0x01, 0x00, 0x00, 0x00, 0x00, 0x48,
                                0xDE, 0xAC, 0x06, 0x05, 0x00, 0x00, 0x00, 0x01, 0xCE};
    static const uint8_t want[9] = {0xD8, 0x4F, 0xDE, 0x52, 0x90, 0x61, 0xF9, 0xC6, 0xF1};
    static const uint8_t n[16] = {0x09, 0xAC, 0xDE, 0x48, 0, 0, 0, 0, 0x01, 0, 0, 0, 0x05, 0x06, 0x00, 0x01};
    uint8_t out[9];
    write_reversed(CC_RAM_TXNONCE, n);
    cc_write_reg(CC_SECCTRL0, SECCTRL0_CCM_MIC(8));
    cc_write_reg(CC_SECCTRL1, 29 << 8);
    cc_strobe(CC_SFLUSHTX);
    cc_write_txfifo(f, sizeof f);
    cc_strobe(CC_STXENC);
    const uint16_t polls = wait_idle();
    cc_read_ram(30, out, 9);
    probe_print("stxenc polls ");
    probe_print_dec(polls);
    probe_print("\n");
    probe_check(memcmp(out, want, 9) == 0, "stxenc_annex_c23", "STXENC differs from IEEE 802.15.4-2006 C.2.3");
    cc_strobe(CC_SFLUSHTX);
}

int main(void) {
    probe_uart_init();
    probe_print("probe security\n");
    radio_up(0x0001);
    check_saes();
    check_stxenc_annex_c23();
    cc_write_reg(CC_SECCTRL0, SECCTRL0_CCM_MIC(4));
    cc_write_reg(CC_SECCTRL1, 15 << 8 | 15);
    _delay_ms(20);   /* node 2 listens by then */
    send_secured(1);
    _delay_ms(20);
    uint8_t wrong[16];
    memcpy(wrong, kKey, 16);
    wrong[3] ^= 0x40;
    write_reversed(CC_RAM_KEY0, wrong);
    send_secured(2);
    probe_check(1, "sent", "");
    probe_done();
    return 0;
}
#endif
