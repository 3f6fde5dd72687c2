#pragma once
// Front IR ranger: a Sharp GP2Y0A21YK0F (10-80 cm) on an ADC channel. The
// application samples it on a schedule (sample()), the ranger keeps the last
// kWindow readings and reports the median, converted to a distance by the
// datasheet curve (gp2y0a21_curve.hpp), and to "an object within d cells".
#include <stdint.h>

#include "drivers/gp2y0a21_curve.hpp"

namespace drivers {

enum class RangeStatus : uint8_t {
    Ok,       // 10-80 cm
    TooNear,  // closer than 10 cm (the output would fold back below it)
    TooFar,   // nothing within 80 cm
    NoData,   // not sampled yet
};

struct Range {
    RangeStatus status;
    uint16_t mm;  // valid for Ok; 100 for TooNear, 0 otherwise
};

// Inverts the curve: millivolts to distance.
inline Range range_from_millivolts(uint16_t mv) {
    using namespace gp2y0a21;
    if (mv > mv_at(0)) return Range{RangeStatus::TooNear, kMinMm};
    if (mv < mv_at(kPoints - 1)) return Range{RangeStatus::TooFar, 0};
    uint8_t i = 1;
    while (i < kPoints - 1 && mv_at(i) > mv) ++i;
    // No division (one per poll of a move): the segment's slope is kept as a multiplier.
    return Range{RangeStatus::Ok, uint16_t(mm_at(i - 1) + segment_mm(i, uint16_t(mv_at(i - 1) - mv)))};
}

// How many cells ahead the sensed object stands (the game's sensed distance d):
// the sensor sits at the front of a body `body_mm` long centred in its cell and
// sees the rear of an equal body, so an object d cells ahead reads about
// d*cell - body. Rounded to the nearest cell; 0 = nothing sensed.
inline uint8_t cells_ahead(Range r, uint16_t cell_mm, uint16_t body_mm) {
    if (r.status == RangeStatus::TooNear) return 1;
    if (r.status != RangeStatus::Ok) return 0;
    const uint32_t centre_to_centre = uint32_t(r.mm) + body_mm;
    return uint8_t((centre_to_centre + cell_mm / 2) / cell_mm);
}

template <class Board, uint8_t Window = 5>
class IrRanger {
    static_assert(Window % 2 == 1 && Window <= 9, "median of an odd window");

public:
    explicit IrRanger(uint8_t adc_channel) : channel_(adc_channel) {}

    void init() { Board::Adc::init(); }

    // One ADC conversion (~113 us at clk/64) into the window.
    void sample() {
        samples_[next_] = Board::Adc::read_mv(channel_);
        next_ = uint8_t((next_ + 1) % Window);
        if (count_ < Window) ++count_;
    }

    uint16_t median_mv() const {
        uint16_t s[Window];
        for (uint8_t i = 0; i < count_; ++i) s[i] = samples_[i];
        for (uint8_t i = 1; i < count_; ++i)  // insertion sort: at most 9 values
            for (uint8_t j = i; j > 0 && s[j - 1] > s[j]; --j) {
                const uint16_t t = s[j];
                s[j] = s[j - 1];
                s[j - 1] = t;
            }
        return s[count_ / 2];
    }

    Range range() const {
        if (count_ == 0) return Range{RangeStatus::NoData, 0};
        return range_from_millivolts(median_mv());
    }

    void reset() { count_ = next_ = 0; }
    uint8_t samples() const { return count_; }

private:
    uint8_t channel_;
    uint16_t samples_[Window] = {};
    uint8_t next_ = 0;
    uint8_t count_ = 0;
};

}  // namespace drivers
