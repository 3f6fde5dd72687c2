#include "report/svg.hpp"

#include <algorithm>

namespace sim::svg {

std::string colour(char group, int index) { return style::group_colour(group, index); }

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            case '\t': case '\n': case '\r': o += c; break;
            // XML 1.0 allows no other C0 control character, not even as a reference.
            default: o += static_cast<unsigned char>(c) < 0x20 ? std::string("\xEF\xBF\xBD") : std::string(1, c);
        }
    }
    return o;
}

double nice_step(double span, int max_ticks) {
    if (span <= 0) return 1;
    const double raw = span / max_ticks;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

Frame Rows::row(int k) const {
    Frame f = first;
    const double scale = first.plot_w() / span;   // pixels per unit, the same in every row
    f.x0 = first.x0 + k * span;
    f.x1 = std::min(f.x0 + span, x_end);
    f.right = first.right + (span - (f.x1 - f.x0)) * scale;   // a shorter last row ends early
    f.top = first.top + k * pitch;
    f.height = first.height + k * pitch;
    return f;
}

Rows wrap_rows(double x0, double x1, double y0, double y1, style::Range density, double row_height) {
    const style::Style& st = style::get();
    Rows r;
    r.first = Frame{x0, x1, y0, y1};
    r.first.height = row_height;
    r.x_end = x1;
    const double units = x1 - x0, margins = r.first.left + r.first.right;
    const double room = st.max_width_px - margins;   // the widest plot the rule allows
    r.span = units;
    if (units * density.lo > room) {   // too long even at the lowest density: rows
        r.count = int(std::ceil(units * density.lo / room));
        r.span = std::ceil(units / r.count);
        r.count = int(std::ceil(units / r.span));
        r.first.x1 = x0 + r.span;
        r.first.width = st.max_width_px;
    } else {
        r.first.width = std::clamp(margins + units * density.hi, st.min_width_px, st.max_width_px);
    }
    r.pitch = row_height - r.first.top + 14;   // the next row's plot starts below this one's axis labels
    return r;
}

std::string in_rows(const Rows& r, const std::string& layer) {
    if (r.count == 1) return layer;
    const double scale = r.first.plot_w() / r.span;
    std::string s = "<defs>\n<g id=\"alley-data\">\n" + layer + "</g>\n";
    for (int k = 0; k < r.count; ++k) {
        const Frame f = r.row(k);   // the plot, a cross' width wider, and the labels above it
        s += fmt::format("<clipPath id=\"alley-row-{}\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>"
                         "</clipPath>\n",
                         k, f.left - 5, f.top - 14, f.plot_w() + 10, f.plot_h() + 14);
    }
    s += "</defs>\n";
    for (int k = 0; k < r.count; ++k)
        s += fmt::format("<g class=\"row\" clip-path=\"url(#alley-row-{0})\"><use href=\"#alley-data\" "
                         "transform=\"translate({1:.1f} {2:.1f})\"/></g>\n",
                         k, -k * r.span * scale, k * r.pitch);
    return s;
}

std::string header(double width, double height, double title_x, const std::string& title) {
    const style::Style& st = style::get();
    return fmt::format(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
        "font-family=\"{2}\" font-size=\"{3:.1f}\" fill=\"{4}\">\n"
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        "<text x=\"{5:.1f}\" y=\"22\" font-size=\"{6:.1f}\">{7}</text>\n",
        width, height, esc(st.font_family), st.font_px, st.text, title_x, st.title_px, esc(title));
}

std::string alley_band(const Frame& f, double y_lo, double y_hi) {
    return fmt::format("<rect class=\"alley\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                       f.left, f.py(y_hi), f.plot_w(), f.py(y_lo) - f.py(y_hi), style::get().alley);
}

std::string cross(double x, double y, double r) {
    return fmt::format("M{:.1f} {:.1f}l{:.1f} {:.1f}m0 {:.1f}l{:.1f} {:.1f}", x - r, y - r, 2 * r, 2 * r, -2 * r, -2 * r,
                       2 * r);
}

std::string legend_entry(const Frame& f, int row, const std::string& stroke, bool dashed, const std::string& text) {
    const style::Style& st = style::get();
    const double x = f.width - f.right + 14, y = f.top + 8 + 18 * row;
    return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{:.2f}\"{}/>"
                       "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
                       x, y, x + 24, y, stroke, st.track_px,
                       dashed ? fmt::format(" stroke-dasharray=\"{}\"", st.west_dash) : std::string(), x + 30, y + 4,
                       esc(text));
}

std::string marker_group(const Markers& m) {
    const style::Style& st = style::get();
    return fmt::format("<g stroke=\"{}\" stroke-width=\"{:.2f}\" fill=\"none\">\n", st.marker, st.marker_px) +
           m.paths + "</g>\n";
}

std::string marker_legend(const Frame& f, int row, const std::string& what, const Markers& m) {
    const style::Style& st = style::get();
    return fmt::format("<path d=\"{}\" stroke=\"{}\" stroke-width=\"{:.2f}\"/><text x=\"{:.1f}\" y=\"{:.1f}\">{} ({})</text>\n",
                       cross(f.width - f.right + 26, f.top + 8 + 18 * row, 4), st.marker, st.marker_px,
                       f.width - f.right + 44, f.top + 12 + 18 * row, what, m.count);
}

std::string track(char group, const char* kind, int id, const std::string& stroke, const std::string& d) {
    const style::Style& st = style::get();
    return fmt::format("<path class=\"track {}\" data-{}=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:.2f}\"{} d=\"{}\"/>\n",
                       group, kind, id, stroke, st.track_px,
                       group == 'W' ? fmt::format(" stroke-dasharray=\"{}\"", st.west_dash) : std::string(), d);
}

}  // namespace sim::svg
