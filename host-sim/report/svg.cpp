#include "report/svg.hpp"

namespace sim::svg {

std::string colour(char group, int index, int count) {
    static const char* east[] = {"#08306b", "#2171b5", "#4292c6", "#6baed6"};
    static const char* west[] = {"#67000d", "#cb181d", "#ef3b2c", "#fb6a4a"};
    (void)count;
    return (group == 'E' ? east : west)[index % 4];
}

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

std::string header(const Frame& f, const std::string& title) {
    std::string s = fmt::format(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
        "font-family=\"sans-serif\" font-size=\"11\">\n"
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        "<text x=\"{2:.1f}\" y=\"20\" font-size=\"12\">{3}</text>\n",
        f.width, f.height, f.left, esc(title));
    return s;
}

std::string alley_band(const Frame& f, double y_lo, double y_hi) {
    return fmt::format("<rect class=\"alley\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#efefef\"/>\n",
                       f.left, f.py(y_hi), f.plot_w(), f.py(y_lo) - f.py(y_hi));
}

std::string cross(double x, double y, double r) {
    return fmt::format("M{:.1f} {:.1f}l{:.1f} {:.1f}m0 {:.1f}l{:.1f} {:.1f}", x - r, y - r, 2 * r, 2 * r, -2 * r, -2 * r,
                       2 * r);
}

std::string legend_entry(const Frame& f, int row, const std::string& stroke, bool dashed, const std::string& text) {
    const double x = f.width - f.right + 12, y = f.top + 8 + 16 * row;
    return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"{}/>"
                       "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
                       x, y, x + 22, y, stroke, dashed ? " stroke-dasharray=\"6 3\"" : "", x + 28, y + 4, esc(text));
}

std::string marker_group(const Markers& m) {
    return "<g stroke=\"black\" stroke-width=\"1.4\" fill=\"none\">\n" + m.paths + "</g>\n";
}

std::string marker_legend(const Frame& f, int row, const std::string& what, const Markers& m) {
    return fmt::format("<path d=\"{}\" stroke=\"black\" stroke-width=\"1.4\"/><text x=\"{:.1f}\" y=\"{:.1f}\">{} ({})</text>\n",
                       cross(f.width - f.right + 23, f.top + 8 + 16 * row, 4), f.width - f.right + 40,
                       f.top + 12 + 16 * row, what, m.count);
}

std::string track(char group, const char* kind, int id, const std::string& stroke, const char* width,
                  const std::string& d) {
    return fmt::format("<path class=\"track {}\" data-{}=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{} d=\"{}\"/>\n",
                       group, kind, id, stroke, width, group == 'W' ? " stroke-dasharray=\"6 3\"" : "", d);
}

}  // namespace sim::svg
