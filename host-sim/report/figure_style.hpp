#pragma once
// The one figure style of alley for the SVGs the host programs draw: palette, font and size rule,
// from host-sim/report/figure_style.json (built in at configure time; tools/common/figure_style.py
// reads the same file for the matplotlib figures, so E and W, fonts and sizes agree).
// Sizes there are in points; here in SVG pixels, one pixel = 1/dpi inch, as in a PNG saved at dpi.
#include <string>
#include <vector>

namespace sim::style {

struct Range {
    double lo = 0, hi = 0;
};

struct Style {
    std::string east, west;                          // the groups' colours
    std::vector<std::string> east_shades, west_shades;   // robots of a group in order; [0] = the group's
    std::string text, axis, grid, alley, marker, slot_line, slot_text, cell_line;
    std::string font_family;                         // e.g. "DejaVu Sans, sans-serif"
    double font_px = 0, title_px = 0, small_px = 0;
    double track_px = 0, axis_px = 0, marker_px = 0;   // line widths
    std::string west_dash;                           // stroke-dasharray of W's lines (px)
    double dpi = 0, max_width_px = 0, min_width_px = 0;
    Range slot_px, second_px;                        // time-axis density of long runs (px per slot / s)
};

// The style, parsed once from the built-in figure_style.json.
const Style& get();

// The colour of the `index`-th robot of `group` ('E' or 'W') in listing order.
std::string group_colour(char group, int index);

// A length in points as SVG pixels.
double px(double pt);

}  // namespace sim::style
