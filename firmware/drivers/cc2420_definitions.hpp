#pragma once
// CC2420 register map, strobes, RAM layout and field values (Chipcon/TI
// CC2420 datasheet SWRS041, sections 13 "Configuration registers" and 37
// "Register descriptions"). Names as the datasheet spells them. Not a
// template: shared by the driver and the simulator's device model.
#include <stdint.h>

namespace cc2420 {

// Command strobes (address byte 0x00-0x0E, datasheet 13.4)
enum Strobe : uint8_t {
    SNOP = 0x00, SXOSCON = 0x01, STXCAL = 0x02, SRXON = 0x03, STXON = 0x04, STXONCCA = 0x05,
    SRFOFF = 0x06, SXOSCOFF = 0x07, SFLUSHRX = 0x08, SFLUSHTX = 0x09, SACK = 0x0A, SACKPEND = 0x0B,
    SRXDEC = 0x0C, STXENC = 0x0D, SAES = 0x0E,
};

// 16-bit configuration registers
enum Reg : uint8_t {
    MAIN = 0x10, MDMCTRL0 = 0x11, MDMCTRL1 = 0x12, RSSI = 0x13, SYNCWORD = 0x14, TXCTRL = 0x15,
    RXCTRL0 = 0x16, RXCTRL1 = 0x17, FSCTRL = 0x18, SECCTRL0 = 0x19, SECCTRL1 = 0x1A, BATTMON = 0x1B,
    IOCFG0 = 0x1C, IOCFG1 = 0x1D, MANFIDL = 0x1E, MANFIDH = 0x1F, FSMTC = 0x20, MANAND = 0x21,
    MANOR = 0x22, AGCCTRL = 0x23, AGCTST0 = 0x24, AGCTST1 = 0x25, AGCTST2 = 0x26, FSTST0 = 0x27,
    FSTST1 = 0x28, FSTST2 = 0x29, FSTST3 = 0x2A, RXBPFTST = 0x2B, FSMSTATE = 0x2C, ADCTST = 0x2D,
    DACTST = 0x2E, TOPTST = 0x2F, RESERVED = 0x30,
    TXFIFO = 0x3E, RXFIFO = 0x3F,
};
constexpr uint8_t kRegRead = 0x40;   // address byte bit 6: read
constexpr uint8_t kRamAccess = 0x80; // address byte bit 7: RAM
constexpr uint8_t kRamRead = 0x20;   // RAM second byte bit 5: read

// RAM (datasheet 13.5, figure 17): byte addresses, little endian fields
constexpr uint16_t RAM_TXFIFO = 0x000;
constexpr uint16_t RAM_RXFIFO = 0x080;
// Security RAM (datasheet 21.1, table 6): 16 bytes each. Keys and nonces are little endian
// (the standard's last octet at the lowest address); SABUF holds the block in its own order.
constexpr uint16_t RAM_KEY0 = 0x100;
constexpr uint16_t RAM_RXNONCE = 0x110;
constexpr uint16_t RAM_SABUF = 0x120;
constexpr uint16_t RAM_KEY1 = 0x130;
constexpr uint16_t RAM_TXNONCE = 0x140;
constexpr uint16_t RAM_CBCSTATE = 0x150;
constexpr uint16_t RAM_IEEEADR = 0x160;
constexpr uint16_t RAM_PANID = 0x168;
constexpr uint16_t RAM_SHORTADR = 0x16A;
constexpr uint16_t kRamSize = 0x170;
constexpr uint8_t kFifoSize = 128;

// Status byte, returned for every address byte (datasheet 13.3, table 5)
enum Status : uint8_t {
    RSSI_VALID = 1u << 1, LOCK = 1u << 2, TX_ACTIVE = 1u << 3, ENC_BUSY = 1u << 4,
    TX_UNDERFLOW = 1u << 5, XOSC16M_STABLE = 1u << 6,
};

// Fields
constexpr uint16_t MDMCTRL0_ADR_DECODE = 1u << 11;
constexpr uint16_t MDMCTRL0_AUTOCRC = 1u << 5;
constexpr uint16_t MDMCTRL0_AUTOACK = 1u << 4;
constexpr uint16_t IOCFG0_FIFOP_THR_MASK = 0x7F;
constexpr uint16_t IOCFG0_CCA_POLARITY = 1u << 7;
constexpr uint16_t IOCFG0_SFD_POLARITY = 1u << 8;
constexpr uint16_t IOCFG0_FIFOP_POLARITY = 1u << 9;
constexpr uint16_t IOCFG0_FIFO_POLARITY = 1u << 10;
constexpr uint16_t IOCFG0_BCN_ACCEPT = 1u << 11;
constexpr uint16_t SECCTRL0_RXFIFO_PROTECTION = 1u << 9;
constexpr uint16_t SECCTRL0_SEC_CBC_HEAD = 1u << 8;
constexpr uint16_t SECCTRL0_SEC_SAKEYSEL = 1u << 7;   // 0: KEY0, 1: KEY1
constexpr uint16_t SECCTRL0_SEC_TXKEYSEL = 1u << 6;
constexpr uint16_t SECCTRL0_SEC_RXKEYSEL = 1u << 5;
constexpr uint8_t SECCTRL0_SEC_M_SHIFT = 2;           // 3 bits: (M - 2) / 2, M the MIC bytes
constexpr uint16_t SECCTRL0_SEC_MODE_MASK = 0x3;
constexpr uint16_t SEC_MODE_OFF = 0, SEC_MODE_CBC_MAC = 1, SEC_MODE_CTR = 2, SEC_MODE_CCM = 3;
constexpr uint8_t SECCTRL1_SEC_TXL_SHIFT = 8;         // 7 bits: bytes after the length byte in clear (TX)
constexpr uint16_t SECCTRL1_SEC_RXL_MASK = 0x7F;      // the same for RX
constexpr uint8_t kSecMicOk = 0x00;                   // SRXDEC: the last MIC byte after the check
constexpr uint8_t kSecMicFailed = 0xFF;
constexpr uint16_t TXCTRL_PA_LEVEL_MASK = 0x1F;
constexpr uint16_t FSCTRL_FREQ_MASK = 0x3FF;
constexpr uint16_t MDMCTRL1_CORR_THR_SHIFT = 6;
constexpr uint16_t MDMCTRL0_RESERVED_FRAME_MODE = 1u << 13;
constexpr uint16_t MDMCTRL0_PAN_COORDINATOR = 1u << 12;
constexpr uint8_t MDMCTRL0_CCA_HYST_SHIFT = 8;   // 3 bits, dB
constexpr uint8_t MDMCTRL0_CCA_MODE_SHIFT = 6;   // 2 bits: 1 energy, 2 not receiving, 3 both
constexpr uint16_t IOCFG1_CCAMUX_MASK = 0x1F;
constexpr uint8_t IOCFG1_SFDMUX_SHIFT = 5;      // 5 bits
constexpr uint8_t kMuxNormal = 0;               // CCAMUX/SFDMUX: the CCA / SFD signal
constexpr uint8_t kMuxXosc16mStable = 24;       // CCAMUX/SFDMUX: XOSC16M_STABLE
constexpr uint8_t kFcfAckRequest = 1u << 5;     // frame control, low byte
constexpr uint8_t kFcfFramePending = 1u << 4;
constexpr int8_t kRssiOffset = -45;            // RSSI_VAL + offset = dBm (datasheet 23)
constexpr uint8_t kFooterCrcOk = 0x80;          // second footer byte: CRC_OK | correlation

// Reset values (datasheet 37)
constexpr uint16_t kResetMain = 0xF800, kResetMdmctrl0 = 0x0AE2, kResetMdmctrl1 = 0x0000, kResetRssi = 0xE080,
                   kResetSyncword = 0xA70F, kResetTxctrl = 0xA0FF, kResetRxctrl0 = 0x12E5, kResetRxctrl1 = 0x0A56,
                   kResetFsctrl = 0x4165, kResetSecctrl0 = 0x03E4, kResetSecctrl1 = 0x0000, kResetIocfg0 = 0x0040,
                   kResetIocfg1 = 0x0000, kResetManfidl = 0x233D, kResetManfidh = 0x3000, kResetFsmtc = 0x7A94,
                   kResetAgcctrl = 0x07F3;
constexpr uint16_t kManfidl = 0x233D;   // PARTNUM 0x002, MANFID 0x33D (Chipcon)

// FSCTRL.FREQ for an 802.15.4 channel 11-26: 2405 + 5 (k - 11) MHz = 2048 + FREQ.
inline uint16_t freq_for_channel(uint8_t channel) { return uint16_t(357 + 5 * (channel - 11)); }

// 802.15.4 2.4 GHz PHY timing
constexpr uint16_t kSymbolUs = 16;
constexpr uint16_t kByteUs = 32;
constexpr uint16_t kTurnaroundUs = 12 * kSymbolUs;   // RX<->TX, 12 symbols
constexpr uint16_t kSyncHeaderBytes = 5;             // preamble (4) + SFD (1)
constexpr uint16_t kRssiValidUs = 8 * kSymbolUs;
constexpr uint16_t kUnitBackoffUs = 20 * kSymbolUs;  // aUnitBackoffPeriod = 320 us

}  // namespace cc2420
