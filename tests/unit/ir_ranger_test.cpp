#include <gtest/gtest.h>

#include "board.hpp"
#include "drivers/ir_ranger.hpp"

using namespace drivers;
using hal::host::Device;
using B = board::Host;

TEST(Gp2y0a21Curve, PointsAndInterpolation) {
    EXPECT_EQ(gp2y0a21::millivolts_at(100), 2300);
    EXPECT_EQ(gp2y0a21::millivolts_at(800), 410);
    EXPECT_EQ(gp2y0a21::millivolts_at(350), 830);  // halfway between 920 (30 cm) and 740 (40 cm)
    EXPECT_EQ(gp2y0a21::millivolts_at(50), 2300);  // clamped
    for (uint16_t mm = 100; mm < 800; mm += 10)
        EXPECT_GT(gp2y0a21::millivolts_at(mm), gp2y0a21::millivolts_at(mm + 10)) << mm;  // strictly falling
}

TEST(IrRanger, VoltageToDistanceInvertsTheCurve) {
    for (uint16_t mm = 100; mm <= 800; mm += 25) {
        const Range r = range_from_millivolts(gp2y0a21::millivolts_at(mm));
        ASSERT_EQ(r.status, RangeStatus::Ok) << mm;
        EXPECT_NEAR(r.mm, mm, 3) << mm;
    }
}

// range_from_millivolts interpolates without a division (one is ~200 cycles on the AVR, at
// every poll of a move): each segment's slope is a Q16 multiplier. For every reading on every
// segment it gives the distance the division gives.
TEST(IrRanger, TheSlopeMultiplierIsTheDivisionForEveryReading) {
    for (uint8_t i = 1; i < gp2y0a21::kPoints; ++i) {
        const uint32_t v0 = gp2y0a21::mv_at(uint8_t(i - 1)), v1 = gp2y0a21::mv_at(i);
        const uint32_t m0 = gp2y0a21::mm_at(uint8_t(i - 1)), m1 = gp2y0a21::mm_at(i);
        for (uint32_t x = 0; x <= v0 - v1; ++x)
            ASSERT_EQ(gp2y0a21::segment_mm(i, uint16_t(x)), x * (m1 - m0) / (v0 - v1)) << "segment " << int(i) << " x " << x;
    }
    for (uint32_t mv = 0; mv <= 3300; ++mv) {
        const Range r = range_from_millivolts(uint16_t(mv));
        if (mv > gp2y0a21::mv_at(0) || mv < gp2y0a21::mv_at(gp2y0a21::kPoints - 1)) continue;
        uint8_t i = 1;
        while (i < gp2y0a21::kPoints - 1 && gp2y0a21::mv_at(i) > mv) ++i;
        const uint32_t v0 = gp2y0a21::mv_at(uint8_t(i - 1)), v1 = gp2y0a21::mv_at(i);
        const uint32_t m0 = gp2y0a21::mm_at(uint8_t(i - 1)), m1 = gp2y0a21::mm_at(i);
        ASSERT_EQ(r.status, RangeStatus::Ok) << mv;
        ASSERT_EQ(r.mm, m0 + (v0 - mv) * (m1 - m0) / (v0 - v1)) << mv;
    }
}

TEST(IrRanger, OutOfRangeReadingsAreReportedAsSuch) {
    EXPECT_EQ(range_from_millivolts(2600).status, RangeStatus::TooNear);
    EXPECT_EQ(range_from_millivolts(300).status, RangeStatus::TooFar);
    EXPECT_EQ(range_from_millivolts(0).status, RangeStatus::TooFar);
    EXPECT_EQ(range_from_millivolts(2300).status, RangeStatus::Ok);
    EXPECT_EQ(range_from_millivolts(410).status, RangeStatus::Ok);
}

TEST(IrRanger, CellsAhead) {
    // 450 mm cells, 300 mm bodies: one cell ahead reads 150 mm, two cells 600 mm.
    EXPECT_EQ(cells_ahead(Range{RangeStatus::Ok, 150}, 450, 300), 1);
    EXPECT_EQ(cells_ahead(Range{RangeStatus::Ok, 600}, 450, 300), 2);
    EXPECT_EQ(cells_ahead(Range{RangeStatus::Ok, 400}, 450, 300), 2);  // 700 mm centre to centre rounds to 2
    EXPECT_EQ(cells_ahead(Range{RangeStatus::Ok, 350}, 450, 300), 1);
    EXPECT_EQ(cells_ahead(Range{RangeStatus::TooNear, 100}, 450, 300), 1);
    EXPECT_EQ(cells_ahead(Range{RangeStatus::TooFar, 0}, 450, 300), 0);
    EXPECT_EQ(cells_ahead(Range{RangeStatus::NoData, 0}, 450, 300), 0);
}

TEST(IrRanger, MedianRejectsASpike) {
    Device d;
    Device::Scope s(d);
    IrRanger<B> ranger(B::kAdcIrFront);
    EXPECT_EQ(ranger.range().status, RangeStatus::NoData);
    const uint16_t readings[] = {920, 930, 2900, 910, 925};  // one reflection spike
    for (uint16_t mv : readings) {
        d.adc_mv[B::kAdcIrFront] = mv;
        ranger.sample();
    }
    EXPECT_EQ(ranger.median_mv(), 923);   // 925 mV through the 10-bit ADC: 286 steps of 3.3 V / 1023
    const Range r = ranger.range();
    ASSERT_EQ(r.status, RangeStatus::Ok);
    EXPECT_NEAR(r.mm, 297, 3);
    // The window slides: five far readings replace the near ones.
    d.adc_mv[B::kAdcIrFront] = 200;
    for (int i = 0; i < 5; ++i) ranger.sample();
    EXPECT_EQ(ranger.range().status, RangeStatus::TooFar);
}
