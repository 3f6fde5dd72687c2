// core::Log: numbers in decimal and hex, the same text on the host and the AVR.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "core/log.hpp"

namespace {
struct StringUart {
    static std::string out;
    static bool write(uint8_t b) {
        out.push_back(char(b));
        return true;
    }
};
std::string StringUart::out;

template <class T>
std::string logged(T v) {
    StringUart::out.clear();
    core::Log<StringUart> log;
    log << v;
    return StringUart::out;
}
}  // namespace

TEST(Log, DecimalNumbersAtTheEdges) {
    EXPECT_EQ(logged(uint32_t(0)), "0");
    EXPECT_EQ(logged(uint32_t(9)), "9");
    EXPECT_EQ(logged(uint32_t(10)), "10");
    EXPECT_EQ(logged(uint32_t(99)), "99");
    EXPECT_EQ(logged(uint32_t(100)), "100");
    EXPECT_EQ(logged(uint32_t(999999999)), "999999999");
    EXPECT_EQ(logged(uint32_t(1000000000)), "1000000000");
    EXPECT_EQ(logged(uint32_t(4294967295u)), "4294967295");
    EXPECT_EQ(logged(uint16_t(65535)), "65535");
    EXPECT_EQ(logged(uint8_t(7)), "7");
    EXPECT_EQ(logged(int32_t(-1)), "-1");
    EXPECT_EQ(logged(int32_t(INT32_MIN)), "-2147483648");
    EXPECT_EQ(logged(core::hex16(0xa11e)), "0xa11e");
}

TEST(Log, EveryNumberAsStdToString) {
    for (uint32_t v = 0; v < 200000; v += 7) ASSERT_EQ(logged(v), std::to_string(v));
    for (uint32_t v = 4294967295u; v > 4294000000u; v -= 9973) ASSERT_EQ(logged(v), std::to_string(v));
}

TEST(Log, AFormatLineWritesEachNumberInItsPlaceholder) {
    StringUart::out.clear();
    core::Log<StringUart> log;
    log.line(HAL_FLASH_STR("flood rx o={} s={} h={} rssi={}"), uint8_t(254), uint16_t(65535), uint8_t(1), int32_t(-45));
    EXPECT_EQ(StringUart::out, "flood rx o=254 s=65535 h=1 rssi=-45\n");
    StringUart::out.clear();
    log.line(HAL_FLASH_STR("{}{} and {}"), uint32_t(4294967295u), int32_t(INT32_MIN), int16_t(0));
    EXPECT_EQ(StringUart::out, "4294967295-2147483648 and 0\n");
    StringUart::out.clear();
    log.line(HAL_FLASH_STR("a={} b={}"), int8_t(-7));   // a placeholder without its number stays
    EXPECT_EQ(StringUart::out, "a=-7 b={}\n");
}
