#include "report/space_time.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "world/alley_world.hpp"

namespace sim {

namespace {

// Colours per group: E blues, W reds (shade by position in the group), W also dashed so the
// groups stay apart in grey-scale print.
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
            default: o += c;
        }
    }
    return o;
}

// A tick step from {1, 2, 5} x 10^n giving at most `max_ticks` ticks over `span`.
double nice_step(double span, int max_ticks) {
    if (span <= 0) return 1;
    const double raw = span / max_ticks;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

// Data coordinates to SVG pixels: x across (time), y up (position).
struct Frame {
    double x0, x1, y0, y1;          // data range
    double left = 100, right = 180, top = 36, bottom = 44;
    double width = 0, height = 0;
    double px(double x) const { return left + (x - x0) / (x1 - x0) * (width - left - right); }
    double py(double y) const { return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom); }
    double plot_w() const { return width - left - right; }
    double plot_h() const { return height - top - bottom; }
};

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

// Axis lines, ticks and labels. y_label_of(value) gives a tick's label ("" = no tick).
template <class YLabel>
std::string axes(const Frame& f, double x_step, const std::string& x_label, double y_step, YLabel y_label_of,
                 const std::string& y_label) {
    std::string s = "<g class=\"axes\" stroke=\"#444\" fill=\"none\">\n";
    s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>\n", f.left, f.top, f.plot_w(),
                     f.plot_h());
    s += "</g>\n<g class=\"ticks\" fill=\"#222\">\n";
    for (double x = std::ceil(f.x0 / x_step) * x_step; x <= f.x1 + 1e-9; x += x_step)
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#444\"/>"
                         "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4}</text>\n",
                         f.px(x), f.height - f.bottom, f.height - f.bottom + 4, f.height - f.bottom + 16,
                         fmt::format("{:g}", x));
    for (double y = std::ceil(f.y0 / y_step) * y_step; y <= f.y1 + 1e-9; y += y_step) {
        const std::string l = y_label_of(y);
        if (l.empty()) continue;
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#444\"/>"
                         "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                         f.left - 4, f.py(y), f.left, f.left - 6, f.py(y) + 4, esc(l));
    }
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", f.left + f.plot_w() / 2,
                     f.height - 8, esc(x_label));
    s += fmt::format("<text transform=\"translate(14 {:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                     f.top + f.plot_h() / 2, esc(y_label));
    s += "</g>\n";
    return s;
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

int to_int(const std::string& s, const std::string& where) {
    size_t used = 0;
    int v = 0;
    try {
        v = std::stoi(s, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != s.size()) throw TraceError(fmt::format("{}: '{}' is not an integer", where, s));
    return v;
}

}  // namespace

Trace parse_trace(const std::string& csv, const std::string& source) {
    Trace t;
    std::istringstream in(csv);
    std::string line;
    int n = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const std::string where = fmt::format("{}:{}", source, n);
        if (line[0] == '#') {
            static const std::string tag = "# alley trace v1:";
            if (line.compare(0, tag.size(), tag) == 0) {
                std::istringstream kv(line.substr(tag.size()));
                std::string pair;
                while (kv >> pair)
                    if (auto eq = pair.find('='); eq != std::string::npos) t.meta[pair.substr(0, eq)] = pair.substr(eq + 1);
            }
            continue;
        }
        if (!have_header) {
            if (line != "slot,vehicle,group,x,action,collision,t_e")
                throw TraceError(where + ": expected the header 'slot,vehicle,group,x,action,collision,t_e'");
            have_header = true;
            continue;
        }
        std::vector<std::string> f;
        std::istringstream cells(line);
        std::string c;
        while (std::getline(cells, c, ',')) f.push_back(c);
        if (f.size() != 7) throw TraceError(fmt::format("{}: {} fields, a trace row has 7", where, f.size()));
        TraceRow r;
        r.slot = to_int(f[0], where);
        r.vehicle = to_int(f[1], where);
        if (f[2] != "E" && f[2] != "W") throw TraceError(where + ": group must be E or W");
        r.group = f[2][0];
        r.x = to_int(f[3], where);
        r.action = to_int(f[4], where);
        r.collision = to_int(f[5], where);
        r.t_e = to_int(f[6], where);
        if (r.slot < 0 || r.vehicle < 0 || r.vehicle > 255) throw TraceError(where + ": slot or vehicle out of range");
        t.rows.push_back(r);
    }
    if (!have_header) throw TraceError(source + ": no trace header (docs/trace-format.md)");
    auto it = t.meta.find("L");
    if (it == t.meta.end()) throw TraceError(source + ": the '# alley trace v1:' line has no L=");
    t.L = to_int(it->second, source + ": L");
    if (t.L < 1) throw TraceError(source + ": L must be at least 1");
    return t;
}

std::string space_time_svg(const Trace& t, const std::string& title_in) {
    const int L = t.L;
    struct Track {
        char group = 'E';
        std::vector<const TraceRow*> rows;
    };
    std::map<int, Track> tracks;
    int max_slot = 1, min_cell = -1, max_cell = L;
    auto cell_of = [L](const TraceRow& r) { return r.group == 'E' ? r.x : L - 1 - r.x; };
    for (const auto& r : t.rows) {
        Track& tr = tracks[r.vehicle];
        tr.group = r.group;
        tr.rows.push_back(&r);
        max_slot = std::max(max_slot, r.slot);
        min_cell = std::min(min_cell, cell_of(r));
        max_cell = std::max(max_cell, cell_of(r));
    }
    for (auto& [v, tr] : tracks)
        std::stable_sort(tr.rows.begin(), tr.rows.end(), [](auto* a, auto* b) { return a->slot < b->slot; });

    auto meta = [&](const char* k) {
        auto it = t.meta.find(k);
        return it == t.meta.end() ? std::string("?") : it->second;
    };
    const std::string title =
        !title_in.empty() ? title_in
                          : fmt::format("space-time diagram: {} {} vs {}, L={}, k={}, seed={} run={} (x = collision)",
                                        meta("policy"), meta("east"), meta("west"), L, meta("k"), meta("seed"),
                                        meta("run"));
    Frame f{0, double(max_slot + 1), min_cell - 0.5, max_cell + 0.5};
    f.width = std::clamp(f.left + f.right + 10.0 * (max_slot + 1), 760.0, 2600.0);
    f.height = std::clamp(f.top + f.bottom + 16.0 * (max_cell - min_cell + 1), 320.0, 1400.0);

    std::string s = header(f, title);
    // The alley (cells 0..L-1) shaded; outside it the queues and escaped vehicles.
    s += fmt::format("<rect class=\"alley\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#efefef\"/>\n",
                     f.left, f.py(L - 0.5), f.plot_w(), f.py(-0.5) - f.py(L - 0.5));
    const int cell_step = L <= 24 ? 1 : int(nice_step(L, 20));
    s += axes(f, nice_step(max_slot + 1, 16), "time slot", 1,
              [&](double y) {
                  const int c = int(std::lround(y));
                  if (c >= 0 && c < L) return c % cell_step == 0 || c == L - 1 ? fmt::format("{}", c) : std::string();
                  if (c == -1) return std::string("E queue, W out");
                  if (c == L) return std::string("W queue, E out");
                  return std::string();
              },
              "cell (shaded: the alley)");

    std::map<char, int> in_group, group_size;
    for (auto& [v, tr] : tracks) group_size[tr.group]++;
    int legend_row = 0, collisions = 0;
    std::string marks;
    for (auto& [v, tr] : tracks) {
        const int idx = in_group[tr.group]++;
        const std::string col = colour(tr.group, idx, group_size[tr.group]);
        const bool west = tr.group == 'W';
        std::string d;
        for (size_t i = 0; i < tr.rows.size(); ++i) {
            const TraceRow& r = *tr.rows[i];
            const double x = f.px(r.slot), y = f.py(cell_of(r));
            if (i == 0) d += fmt::format("M{:.1f} {:.1f}", x, y);
            else d += fmt::format("H{:.1f}V{:.1f}", x, y);
            if (r.collision > 0) {
                marks += fmt::format("<path class=\"collision\" data-vehicle=\"{}\" data-slot=\"{}\" d=\"{}\"/>\n", v,
                                     r.slot, cross(x, y, 4));
                ++collisions;
            }
        }
        const TraceRow& last = *tr.rows.back();
        if (last.x < L) d += fmt::format("H{:.1f}", f.px(max_slot + 1));   // still in the alley at the end
        s += fmt::format("<path class=\"track {}\" data-vehicle=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{} d=\"{}\"/>\n",
                         tr.group, v, col, west ? " stroke-dasharray=\"6 3\"" : "", d);
        s += legend_entry(f, legend_row++, col, west,
                          fmt::format("vehicle {} ({})", v, last.x >= L ? fmt::format("{}, t_e {}", tr.group, last.t_e)
                                                                          : fmt::format("{}, not escaped", tr.group)));
    }
    s += "<g stroke=\"black\" stroke-width=\"1.4\" fill=\"none\">\n" + marks + "</g>\n";
    s += legend_entry(f, legend_row++, "white", false, "");
    s += fmt::format("<path d=\"{}\" stroke=\"black\" stroke-width=\"1.4\"/><text x=\"{:.1f}\" y=\"{:.1f}\">collision ({})</text>\n",
                     cross(f.width - f.right + 23, f.top + 8 + 16 * legend_row, 4), f.width - f.right + 40,
                     f.top + 12 + 16 * legend_row, collisions);
    s += "</svg>\n";
    return s;
}

PositionRecorder::PositionRecorder(const world::AlleyWorld& w, double interval_s)
    : w_(w), interval_s_(interval_s), per_robot_(size_t(w.size())), contacts_seen_(size_t(w.size()), 0) {}

void PositionRecorder::on_quantum(double now_s) {
    if (now_s + 1e-12 < next_s_) return;
    next_s_ = now_s + interval_s_;
    t_.push_back(now_s);
    for (int i = 0; i < w_.size(); ++i) {
        const world::Robot& r = w_.robot(i);
        const bool bump = r.contacts > contacts_seen_[size_t(i)];
        contacts_seen_[size_t(i)] = r.contacts;
        per_robot_[size_t(i)].push_back(Sample{float(r.x_mm), uint8_t(r.place), bump});
    }
}

void PositionRecorder::on_slot(int slot, double now_s) { slots_.emplace_back(slot, now_s); }

std::string PositionRecorder::csv() const {
    static const char* const kPlace[] = {"queued", "alley", "escaped"};
    std::string s = "t_s,robot,x_mm,place,bump\n";
    for (size_t k = 0; k < t_.size(); ++k)
        for (size_t i = 0; i < per_robot_.size(); ++i) {
            const Sample& sm = per_robot_[i][k];
            s += fmt::format("{:.3f},{},{:.1f},{},{}\n", t_[k], i, sm.x_mm, kPlace[sm.place], sm.bump ? 1 : 0);
        }
    return s;
}

std::string PositionRecorder::svg(const std::string& title) const {
    const auto& p = w_.params();
    const double alley_mm = p.cells * p.cell_mm;
    double lo = -p.cell_mm, hi = alley_mm + p.cell_mm;
    for (const auto& rs : per_robot_)
        for (const auto& sm : rs)
            if (sm.place != uint8_t(world::Place::Escaped)) {
                lo = std::min(lo, double(sm.x_mm));
                hi = std::max(hi, double(sm.x_mm));
            }
    const double t_end = t_.empty() ? 1.0 : std::max(1.0, t_.back());
    Frame f{0, t_end, lo - p.cell_mm / 2, hi + p.cell_mm / 2};
    f.width = std::clamp(f.left + f.right + 4.0 * t_end, 760.0, 2600.0);
    f.height = std::clamp(f.top + f.bottom + 16.0 * (f.y1 - f.y0) / p.cell_mm, 320.0, 1400.0);
    std::string s = header(f, title);
    s += fmt::format("<rect class=\"alley\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#efefef\"/>\n",
                     f.left, f.py(alley_mm), f.plot_w(), f.py(0) - f.py(alley_mm));
    // Cell boundaries, then the slot boundaries the assistance node announced (every 5th labelled).
    s += "<g class=\"cells\" stroke=\"#d8d8d8\" stroke-width=\"0.6\">\n";
    for (int c = 1; c < p.cells; ++c)
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n", f.left, f.py(c * p.cell_mm),
                         f.left + f.plot_w(), f.py(c * p.cell_mm));
    s += "</g>\n<g class=\"slots\" stroke=\"#9ecae1\" stroke-width=\"0.6\">\n";
    for (const auto& [slot, ts] : slots_) {
        if (ts > t_end) continue;
        s += fmt::format("<line class=\"slot\" data-slot=\"{}\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n",
                         slot, f.px(ts), f.top, f.px(ts), f.top + f.plot_h());
        if (slot % 5 == 0)
            s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#3182bd\" stroke=\"none\" font-size=\"9\" "
                             "text-anchor=\"middle\">{}</text>\n",
                             f.px(ts), f.top - 3, slot);
    }
    s += "</g>\n";
    const double cell_mm = p.cell_mm;
    s += axes(f, nice_step(t_end, 16), "simulated time (s); vertical lines: slot boundaries (game slot numbers above)",
              cell_mm,
              [&](double y) {
                  const int c = int(std::lround(y / cell_mm));
                  return c >= 0 && c <= p.cells && (c % 5 == 0 || c == p.cells) ? fmt::format("{:.0f}", y)
                                                                               : std::string();
              },
              fmt::format("body centre (mm; shaded: the alley, lines: {:.0f} mm cells)", cell_mm));

    std::map<char, int> in_group;
    std::string marks;
    int bumps = 0;
    for (int i = 0; i < w_.size(); ++i) {
        const world::Robot& r = w_.robot(i);
        const char g = r.heading == world::Heading::East ? 'E' : 'W';
        const std::string col = colour(g, in_group[g]++, 0);
        const auto& rs = per_robot_[size_t(i)];
        std::string d;
        size_t end = rs.size();
        for (size_t k = 0; k < rs.size(); ++k)
            if (rs[k].place == uint8_t(world::Place::Escaped)) {
                end = k + 1;   // the first escaped sample ends the track: the robot leaves it
                break;
            }
        for (size_t k = 0; k < end; ++k) {
            // A robot standing still needs only the first and last sample of the stretch.
            const bool same_prev = k > 0 && rs[k].x_mm == rs[k - 1].x_mm;
            const bool same_next = k + 1 < end && rs[k].x_mm == rs[k + 1].x_mm;
            if (same_prev && same_next && !rs[k].bump) continue;
            const double x = f.px(t_[k]), y = f.py(rs[k].x_mm);
            d += fmt::format("{}{:.1f} {:.1f}", d.empty() ? "M" : "L", x, y);
            if (rs[k].bump) {
                marks += fmt::format("<path class=\"bump\" data-robot=\"{}\" d=\"{}\"/>\n", r.id, cross(x, y, 4));
                ++bumps;
            }
        }
        s += fmt::format("<path class=\"track {}\" data-robot=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.4\"{} d=\"{}\"/>\n",
                         g, r.id, col, g == 'W' ? " stroke-dasharray=\"6 3\"" : "", d);
        const bool escaped = end < rs.size() || (!rs.empty() && rs.back().place == uint8_t(world::Place::Escaped));
        s += legend_entry(f, i, col, g == 'W',
                          fmt::format("robot {} ({}{})", r.id, g,
                                      escaped ? fmt::format(", out at {:.0f} s", t_[end - 1]) : ", not out"));
    }
    s += "<g stroke=\"black\" stroke-width=\"1.4\" fill=\"none\">\n" + marks + "</g>\n";
    const int row = w_.size() + 1;
    s += fmt::format("<path d=\"{}\" stroke=\"black\" stroke-width=\"1.4\"/><text x=\"{:.1f}\" y=\"{:.1f}\">bumper contact ({})</text>\n",
                     cross(f.width - f.right + 23, f.top + 8 + 16 * row, 4), f.width - f.right + 40, f.top + 12 + 16 * row,
                     bumps);
    s += "</svg>\n";
    return s;
}

}  // namespace sim
