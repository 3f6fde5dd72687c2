// One flash array for the nodes that run the same program (avr/shared_flash.hpp): shared only
// between equal bytes, never for a program that can write its flash (SPM), given back on
// own_flash(), and a node runs the same on it as on its own.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "avr/avr_node.hpp"
#include "avr/shared_flash.hpp"

extern "C" {
#include <sim_avr.h>
}

namespace {

constexpr uint64_t kMs = 7373;   // cycles of 7.3728 MHz
const std::vector<uint8_t> kCount = {0x03, 0x95, 0xFE, 0xCF};   // inc r16; rjmp .-4
const std::vector<uint8_t> kSpm = {0xE8, 0x95, 0xFF, 0xCF};     // spm; rjmp .

std::unique_ptr<sim::AvrNode> node(const char* label, const std::vector<uint8_t>& flash) {
    return std::make_unique<sim::AvrNode>(0, sim::Firmware::from_bytes(label, flash, {}), 0, 0x01);
}

}  // namespace

TEST(SharedFlash, NodesWithTheSameBytesReadOneArray) {
    auto a = node("a", kCount), b = node("b", kCount);   // two loads of the same program
    auto other = node("other", {0xFF, 0xCF});
    EXPECT_EQ(a->avr()->flash, b->avr()->flash);
    EXPECT_NE(a->avr()->flash, other->avr()->flash);
    EXPECT_EQ(std::memcmp(a->avr()->flash, kCount.data(), kCount.size()), 0);
}

TEST(SharedFlash, AProgramThatCanWriteItsFlashKeepsItsOwn) {
    EXPECT_TRUE(sim::SharedFlash::may_write_flash(kSpm.data(), kSpm.size()));
    EXPECT_FALSE(sim::SharedFlash::may_write_flash(kCount.data(), kCount.size()));
    const uint8_t spm_z_plus[] = {0xF8, 0x95};
    EXPECT_TRUE(sim::SharedFlash::may_write_flash(spm_z_plus, sizeof spm_z_plus));
    auto a = node("a", kSpm), b = node("b", kSpm);
    EXPECT_NE(a->avr()->flash, b->avr()->flash);
}

TEST(SharedFlash, OwnFlashGivesTheNodeItsArrayBackWithTheSameBytes) {
    auto a = node("a", kCount), b = node("b", kCount), c = node("c", kCount);
    const uint8_t* shared = a->avr()->flash;
    b->own_flash();
    EXPECT_NE(b->avr()->flash, shared);
    EXPECT_EQ(c->avr()->flash, shared);   // the others keep reading the one array
    EXPECT_EQ(std::memcmp(b->avr()->flash, shared, a->avr()->flashend + 1u), 0);
    a.reset();   // the last holder but one gone: c still reads it
    EXPECT_EQ(c->avr()->flash, shared);
    EXPECT_EQ(std::memcmp(c->avr()->flash, kCount.data(), kCount.size()), 0);
}

TEST(SharedFlash, ANodeRunsTheSameOnTheSharedArrayAsOnItsOwn) {
    auto shared = node("a", kCount), keep = node("b", kCount), own = node("c", kCount);
    own->own_flash();
    ASSERT_EQ(shared->avr()->flash, keep->avr()->flash);
    ASSERT_NE(shared->avr()->flash, own->avr()->flash);
    for (uint64_t ms = 1; ms <= 3; ++ms) {
        shared->run_until(ms * kMs);
        own->run_until(ms * kMs);
        EXPECT_EQ(shared->avr()->cycle, own->avr()->cycle);
        EXPECT_EQ(shared->avr()->pc, own->avr()->pc);
        EXPECT_EQ(shared->avr()->data[16], own->avr()->data[16]);   // r16, the count
    }
    EXPECT_NE(shared->avr()->data[16], 0);
}
