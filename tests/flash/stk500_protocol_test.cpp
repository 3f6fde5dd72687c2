// The emulated STK500v1 programmer at the byte level (AVR061), and the part.
#include <gtest/gtest.h>

#include <iterator>

#include "programmer/stk500_part.hpp"
#include "programmer/stk500_protocol.hpp"

using namespace sim::stk500;

namespace {
std::vector<uint8_t> send(Protocol& p, std::vector<uint8_t> bytes) { return p.feed(bytes.data(), bytes.size()); }
using Bytes = std::vector<uint8_t>;
}  // namespace

TEST(Stk500, SyncAndParameters) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_EQ(send(p, {0x30, 0x20}), (Bytes{0x14, 0x10}));
    EXPECT_EQ(send(p, {0x41, 0x81, 0x20}), (Bytes{0x14, kSwMajor, 0x10}));
    EXPECT_EQ(send(p, {0x41, 0x82, 0x20}), (Bytes{0x14, kSwMinor, 0x10}));
    EXPECT_EQ(send(p, {0x40, 0x89, 0x07, 0x20}), (Bytes{0x14, 0x10}));
    EXPECT_EQ(send(p, {0x41, 0x89, 0x20}), (Bytes{0x14, 0x07, 0x10}));
}

TEST(Stk500, CommandsSplitAcrossReadsAreReassembled) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_TRUE(send(p, {0x41}).empty());
    EXPECT_TRUE(send(p, {0x81}).empty());
    EXPECT_EQ(send(p, {0x20, 0x30, 0x20}), (Bytes{0x14, kSwMajor, 0x10, 0x14, 0x10}));
}

TEST(Stk500, MissingEopIsNoSyncAndUnknownCommandIsUnknown) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_EQ(send(p, {0x30, 0x21}), (Bytes{0x15}));
    EXPECT_EQ(send(p, {0x30, 0x20}), (Bytes{0x14, 0x10}));  // re-synchronised
    EXPECT_EQ(send(p, {0x99, 0x20}), (Bytes{0x12}));
}

TEST(Stk500, NoTargetAnswersNoDevice) {
    Atmega128Part part;
    Protocol p(part);
    p.target_connected = false;
    EXPECT_EQ(send(p, {0x50, 0x20}), (Bytes{0x14, 0x13}));
    EXPECT_FALSE(p.in_progmode());
}

TEST(Stk500, SignatureAndFusesThroughUniversal) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_EQ(send(p, {0x56, 0x30, 0x00, 0x00, 0x00, 0x20}), (Bytes{0x14, 0x1E, 0x10}));
    EXPECT_EQ(send(p, {0x56, 0x30, 0x00, 0x01, 0x00, 0x20}), (Bytes{0x14, 0x97, 0x10}));
    EXPECT_EQ(send(p, {0x56, 0x30, 0x00, 0x02, 0x00, 0x20}), (Bytes{0x14, 0x02, 0x10}));
    send(p, {0x56, 0xAC, 0xA0, 0x00, 0x9F, 0x20});  // write lfuse
    send(p, {0x56, 0xAC, 0xA8, 0x00, 0xD9, 0x20});  // write hfuse
    send(p, {0x56, 0xAC, 0xA4, 0x00, 0x03, 0x20});  // write efuse: unused bits read 1
    send(p, {0x56, 0xAC, 0xE0, 0x00, 0x3C, 0x20});  // write lock bits
    EXPECT_EQ(send(p, {0x56, 0x50, 0x00, 0x00, 0x00, 0x20}), (Bytes{0x14, 0x9F, 0x10}));
    EXPECT_EQ(send(p, {0x56, 0x58, 0x08, 0x00, 0x00, 0x20}), (Bytes{0x14, 0xD9, 0x10}));
    EXPECT_EQ(send(p, {0x56, 0x50, 0x08, 0x00, 0x00, 0x20}), (Bytes{0x14, 0xFF, 0x10}));
    EXPECT_EQ(send(p, {0x56, 0x58, 0x00, 0x00, 0x00, 0x20}), (Bytes{0x14, 0xFC, 0x10}));
    EXPECT_EQ(part.unknown_isp, 0u);
}

// Found by tests/fuzz (stk500): signature address 3 read past the 3-byte signature (the
// calibration byte came back). The chip answers 0xFF there.
TEST(Stk500, SignatureAddressThreeReadsFF) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_EQ(send(p, {0x56, 0x30, 0x00, 0x03, 0x00, 0x20}), (Bytes{0x14, 0xFF, 0x10}));
}

TEST(Stk500, FlashPagesUseWordAddressesEepromPagesByteAddresses) {
    Atmega128Part part;
    Protocol p(part);
    send(p, {0x55, 0x00, 0x01, 0x20});  // word 0x0100 = byte 0x0200
    EXPECT_EQ(send(p, {0x64, 0x00, 0x04, 'F', 1, 2, 3, 4, 0x20}), (Bytes{0x14, 0x10}));
    EXPECT_EQ(part.flash[0x200], 1);
    EXPECT_EQ(part.flash[0x203], 4);
    send(p, {0x55, 0x00, 0x01, 0x20});
    EXPECT_EQ(send(p, {0x74, 0x00, 0x03, 'F', 0x20}), (Bytes{0x14, 1, 2, 3, 0x10}));
    send(p, {0x55, 0x20, 0x00, 0x20});  // EEPROM byte 0x20 (avrdude 7.1)
    send(p, {0x64, 0x00, 0x02, 'E', 0xA1, 0x01, 0x20});
    EXPECT_EQ(part.eeprom[0x20], 0xA1);
    EXPECT_EQ(part.eeprom[0x21], 0x01);
    EXPECT_EQ(send(p, {0x74, 0x00, 0x01, 'X', 0x20}), (Bytes{0x14, 0x11}));
}

TEST(Atmega128Part, FlashBitsOnlyClearWithoutErase) {
    Atmega128Part part;
    const uint8_t a = 0xF0, b = 0x0F;
    part.write_flash(0, &a, 1);
    part.write_flash(0, &b, 1);
    EXPECT_EQ(part.flash[0], 0x00);
    part.chip_erase();
    EXPECT_EQ(part.flash[0], 0xFF);
}

TEST(Atmega128Part, ChipEraseKeepsEepromOnlyWithEesave) {
    Atmega128Part part;
    const uint8_t v = 0x42;
    part.write_eeprom(0x20, &v, 1);
    part.lock = 0xFC;
    part.chip_erase();
    EXPECT_EQ(part.eeprom[0x20], 0xFF);
    EXPECT_EQ(part.lock, 0xFF);
    part.write_eeprom(0x20, &v, 1);
    part.hfuse = 0xD1;  // EESAVE programmed
    part.chip_erase();
    EXPECT_EQ(part.eeprom[0x20], 0x42);
}

TEST(Atmega128Part, LockBit1BlocksProgramming) {
    Atmega128Part part;
    part.lock = 0xFE;
    const uint8_t v = 0x00;
    part.write_flash(0, &v, 1);
    part.write_eeprom(0, &v, 1);
    EXPECT_EQ(part.flash[0], 0xFF);
    EXPECT_EQ(part.eeprom[0], 0xFF);
}

TEST(Atmega128Part, CorruptCellFlipsBitZero) {
    Atmega128Part part;
    part.corrupt_flash_at = 5;
    const uint8_t d[8] = {0, 0, 0, 0, 0, 0x10, 0, 0};
    part.write_flash(0, d, 8);
    EXPECT_EQ(part.flash[5], 0x11);
    EXPECT_EQ(part.flash[4], 0x00);
}

TEST(Stk500, ResynchronisesAfterArbitraryBytes) {
    Atmega128Part part;
    Protocol p(part);
    uint32_t x = 12345;  // xorshift: a fixed, reproducible byte stream
    for (int i = 0; i < 200000; ++i) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        uint8_t b = uint8_t(x);
        if (b == cmd::kProgPage || b == cmd::kSetDeviceExt) b = cmd::kGetSync;  // keep pending lengths short
        p.feed(&b, 1);
    }
    // avrdude's way back: GET_SYNC until INSYNC OK; a pending command is at most 22 bytes long.
    bool synced = false;
    for (int tries = 0; tries < 12 && !synced; ++tries) {
        const Bytes r = send(p, {0x30, 0x20});
        synced = r.size() >= 2 && r[r.size() - 2] == resp::kInSync && r.back() == resp::kOk;
    }
    EXPECT_TRUE(synced);
    EXPECT_EQ(send(p, {0x41, 0x81, 0x20}), (Bytes{0x14, kSwMajor, 0x10}));
}

namespace {
Bytes mib510_switch(uint8_t on) {
    Bytes b(std::begin(kMib510Isp), std::end(kMib510Isp));
    b.push_back(on);
    return b;
}
}  // namespace

TEST(Mib510, AnswersNothingOutsideIspMode) {
    Atmega128Part part;
    Protocol p(part);
    p.mib510 = true;
    EXPECT_TRUE(send(p, {0x30, 0x20}).empty());  // GET_SYNC goes to the mote's UART
    EXPECT_EQ(send(p, mib510_switch(1)), (Bytes{0x14, 0x10}));
    EXPECT_TRUE(p.in_mib510_isp());
    EXPECT_EQ(send(p, {0x30, 0x20}), (Bytes{0x14, 0x10}));
    EXPECT_EQ(send(p, {0x41, 0x81, 0x20}), (Bytes{0x14, kSwMajor, 0x10}));
}

TEST(Mib510, SwitchFoundAfterUartBytesAndSplitAcrossReads) {
    Atmega128Part part;
    Protocol p(part);
    p.mib510 = true;
    const Bytes sw = mib510_switch(1);
    EXPECT_TRUE(send(p, {'h', 'b', 0xAA, 0x55, '\n', sw[0], sw[1], sw[2]}).empty());  // a stray 0xAA, then a start
    EXPECT_TRUE(send(p, Bytes(sw.begin() + 3, sw.end() - 1)).empty());
    EXPECT_FALSE(p.in_mib510_isp());
    EXPECT_EQ(send(p, {sw.back(), 0x30, 0x20}), (Bytes{0x14, 0x10, 0x14, 0x10}));  // the switch, then GET_SYNC
}

TEST(Mib510, ReadPageEndsInInSyncWhereTheStk500SaysOk) {
    Atmega128Part part;
    part.flash[0] = 0x0C;
    part.flash[1] = 0x94;
    Protocol stk(part), mib(part);
    mib.mib510 = true;
    send(mib, mib510_switch(1));
    const Bytes read_page{0x55, 0x00, 0x00, 0x20, 0x74, 0x00, 0x02, 'F', 0x20};
    EXPECT_EQ(send(stk, read_page), (Bytes{0x14, 0x10, 0x14, 0x0C, 0x94, 0x10}));
    EXPECT_EQ(send(mib, read_page), (Bytes{0x14, 0x10, 0x14, 0x0C, 0x94, 0x14}));
}

TEST(Mib510, IspOffEndsProgrammingAndAnswering) {
    Atmega128Part part;
    Protocol p(part);
    p.mib510 = true;
    send(p, mib510_switch(1));
    EXPECT_EQ(send(p, {0x50, 0x20}), (Bytes{0x14, 0x10}));
    EXPECT_TRUE(p.in_progmode());
    EXPECT_EQ(send(p, mib510_switch(0)), (Bytes{0x14, 0x10}));
    EXPECT_FALSE(p.in_progmode());
    EXPECT_FALSE(p.in_mib510_isp());
    EXPECT_TRUE(send(p, {0x30, 0x20}).empty());
    EXPECT_EQ(send(p, mib510_switch(2)), (Bytes{0x14, 0x11}));  // neither on nor off
}

TEST(Mib510, AnStk500AnswersTheSwitchWithNoSync) {
    Atmega128Part part;
    Protocol p(part);
    EXPECT_EQ(send(p, mib510_switch(1)), (Bytes{0x15}));  // as avrdude -c mib510 sees it: "cannot get into sync"
    EXPECT_EQ(send(p, {0x30, 0x20}), (Bytes{0x14, 0x10}));
}
