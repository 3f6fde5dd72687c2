#pragma once
// The SVG pieces the space-time diagrams (space_time.hpp) are drawn with: a frame mapping data
// to pixels, long time axes wrapped into rows, the document header, axes with ticks, legend
// entries and collision/bump crosses. Colours, font and sizes are the one figure style's
// (figure_style.hpp). Written as text directly, so the bytes depend only on the numbers given.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "report/figure_style.hpp"

namespace sim::svg {

// Colours per group: E blue, W red (the figure style's shades by position in the group), W also
// dashed so the groups stay apart in grey-scale print.
std::string colour(char group, int index);

// Text with the XML special characters escaped; a C0 control character (not allowed in XML 1.0) becomes U+FFFD.
std::string esc(const std::string& s);

// A tick step from {1, 2, 5} x 10^n giving at most `max_ticks` ticks over `span`.
double nice_step(double span, int max_ticks);

// Data coordinates to SVG pixels: x across (time), y up (position).
struct Frame {
    double x0, x1, y0, y1;          // data range
    double left = 125, right = 235, top = 40, bottom = 46;
    double width = 0, height = 0;   // height: the bottom edge of this frame's row
    double px(double x) const { return left + (x - x0) / (x1 - x0) * (width - left - right); }
    double py(double y) const { return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom); }
    double plot_w() const { return width - left - right; }
    double plot_h() const { return height - top - bottom; }
};

// A time axis x0..x1 laid out by the width rule: at most the style's max_width_px wide, at least
// min_width_px; the axis gets `density.hi` pixels per unit while that fits, then fewer, down to
// `density.lo`, and below that it wraps into rows of `span` units each, stacked downwards.
struct Rows {
    Frame first{0, 1, 0, 1};   // row 0
    int count = 1;
    double span = 1;           // data units per row (the last row may be shorter)
    double pitch = 0;          // pixels from one row's top to the next row's
    double x_end = 1;
    Frame row(int k) const;    // row k: its x range, shifted down by k pitches
    double height() const { return first.height + (count - 1) * pitch; }
};
Rows wrap_rows(double x0, double x1, double y0, double y1, style::Range density, double row_height);

// The data layer (tracks, markers; drawn in row 0's coordinates) shown in every row, clipped to
// it; one row: the layer as it is.
std::string in_rows(const Rows& r, const std::string& layer);

// The XML declaration, the <svg> element in the style's font, a white background and the title.
std::string header(double width, double height, double title_x, const std::string& title);

// The shaded band of the alley from y_lo to y_hi (data coordinates), across the plot.
std::string alley_band(const Frame& f, double y_lo, double y_hi);

// Axis lines, ticks and labels. y_label_of(value) gives a tick's label ("" = no tick); an empty
// x_label draws none (the upper rows of a wrapped diagram).
template <class YLabel>
std::string axes(const Frame& f, double x_step, const std::string& x_label, double y_step, YLabel y_label_of,
                 const std::string& y_label) {
    const style::Style& st = style::get();
    std::string s = fmt::format("<g class=\"axes\" stroke=\"{}\" stroke-width=\"{:.2f}\" fill=\"none\">\n", st.axis,
                                st.axis_px);
    s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>\n", f.left, f.top, f.plot_w(),
                     f.plot_h());
    s += fmt::format("</g>\n<g class=\"ticks\" fill=\"{}\">\n", st.text);
    // Tick k at k * step: an integer counter, so no rounding error builds up from tick to tick.
    for (long k = long(std::ceil(f.x0 / x_step - 1e-9)); double(k) * x_step <= f.x1 + 1e-9; ++k) {
        const double x = double(k) * x_step;
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{5}\"/>"
                         "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4}</text>\n",
                         f.px(x), f.height - f.bottom, f.height - f.bottom + 4, f.height - f.bottom + 18,
                         fmt::format("{:g}", x), st.axis);
    }
    for (long k = long(std::ceil(f.y0 / y_step)); double(k) * y_step <= f.y1 + 1e-9; ++k) {
        const double y = double(k) * y_step;
        const std::string l = y_label_of(y);
        if (l.empty()) continue;
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"{6}\"/>"
                         "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                         f.left - 4, f.py(y), f.left, f.left - 6, f.py(y) + 4, esc(l), st.axis);
    }
    if (!x_label.empty())
        s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", f.left + f.plot_w() / 2,
                         f.height - 8, esc(x_label));
    s += fmt::format("<text transform=\"translate(16 {:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                     f.top + f.plot_h() / 2, esc(y_label));
    s += "</g>\n";
    return s;
}

// A cross of half-size r centred on (x, y), as path data.
std::string cross(double x, double y, double r);

// A line sample and its text in the legend's row `row`, right of the plot.
std::string legend_entry(const Frame& f, int row, const std::string& stroke, bool dashed, const std::string& text);

// The crosses drawn over the tracks (collisions or bumper contacts) and how many there are.
struct Markers {
    std::string paths;   // one <path> line each
    int count = 0;
};

// The markers' group, drawn over the tracks.
std::string marker_group(const Markers& m);

// The markers' legend entry in row `row`: a cross and "what (count)".
std::string marker_legend(const Frame& f, int row, const std::string& what, const Markers& m);

// A series' track as a <path class="track G" data-KIND="id">, W dashed.
std::string track(char group, const char* kind, int id, const std::string& stroke, const std::string& d);

}  // namespace sim::svg
