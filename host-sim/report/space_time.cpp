#include "report/space_time.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/figure_style.hpp"
#include "report/svg.hpp"
#include "world/alley_world.hpp"

namespace sim {

using svg::Frame;

namespace {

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
            static const std::string tag = "# alley trace v2:";
            if (line.compare(0, tag.size(), tag) == 0) {
                std::istringstream kv(line.substr(tag.size()));
                std::string pair;
                while (kv >> pair)
                    if (auto eq = pair.find('='); eq != std::string::npos) t.meta[pair.substr(0, eq)] = pair.substr(eq + 1);
            }
            continue;
        }
        if (!have_header) {
            if (line == "slot,vehicle,group,x,action,collision,t_e")
                throw TraceError(where + ": a v1 trace (robots numbered 0..n-1); write it again with this version "
                                         "(v2 names robots by their ids, docs/trace-format.md)");
            if (line != "slot,robot,group,x,action,collision,t_e")
                throw TraceError(where + ": expected the header 'slot,robot,group,x,action,collision,t_e'");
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
        r.robot = to_int(f[1], where);
        if (f[2] != "E" && f[2] != "W") throw TraceError(where + ": group must be E or W");
        r.group = f[2][0];
        r.x = to_int(f[3], where);
        r.action = to_int(f[4], where);
        r.collision = to_int(f[5], where);
        r.t_e = to_int(f[6], where);
        if (r.slot < 0 || r.robot < 0 || r.robot > 65535) throw TraceError(where + ": slot or robot id out of range");
        t.rows.push_back(r);
    }
    if (!have_header) throw TraceError(source + ": no trace header (docs/trace-format.md)");
    auto it = t.meta.find("L");
    if (it == t.meta.end()) throw TraceError(source + ": the '# alley trace v2:' line has no L=");
    t.L = to_int(it->second, source + ": L");
    if (t.L < 1 || t.L > 1000) throw TraceError(source + ": L must be 1..1000 (the game plays at most 120 cells)");
    return t;
}

namespace {

// One robot's rows of a trace, in slot order.
struct Track {
    int robot = 0;
    char group = 'E';
    std::vector<const TraceRow*> rows;
};

// A trace's rows by robot, in the order the trace first lists them, and the ranges they span
// (cells: -1 and L are the queues).
struct SlotTracks {
    int L = 0;
    std::vector<Track> tracks;
    int max_slot = 1, min_cell = -1, max_cell = 0;
};

// The cell a row's position is, counted from the east end.
int cell_of(const TraceRow& r, int L) { return r.group == 'E' ? r.x : L - 1 - r.x; }

SlotTracks collect_tracks(const Trace& t) {
    SlotTracks st;
    st.L = t.L;
    st.max_cell = t.L;
    std::map<int, size_t> track_of;   // robot id -> index into st.tracks
    for (const auto& r : t.rows) {
        const auto [it, added] = track_of.emplace(r.robot, st.tracks.size());
        if (added) st.tracks.push_back(Track{r.robot, r.group, {}});
        Track& tr = st.tracks[it->second];
        tr.group = r.group;
        tr.rows.push_back(&r);
        st.max_slot = std::max(st.max_slot, r.slot);
        st.min_cell = std::min(st.min_cell, cell_of(r, t.L));
        st.max_cell = std::max(st.max_cell, cell_of(r, t.L));
    }
    for (auto& tr : st.tracks)
        std::stable_sort(tr.rows.begin(), tr.rows.end(), [](auto* a, auto* b) { return a->slot < b->slot; });
    return st;
}

std::string slot_title(const Trace& t, const std::string& title_in) {
    if (!title_in.empty()) return title_in;
    auto meta = [&](const char* k) {
        auto it = t.meta.find(k);
        return it == t.meta.end() ? std::string("?") : it->second;
    };
    return fmt::format("space-time diagram: {} {} vs {}, L={}, k={}, seed={} run={} (x = collision)", meta("policy"),
                       meta("east"), meta("west"), t.L, meta("k"), meta("seed"), meta("run"));
}

// Slots across by the figure style's width rule (long runs scale, then wrap into rows), cells up.
svg::Rows slot_rows(const SlotTracks& st) {
    const Frame m{0, 1, 0, 1};
    const double row_h = std::clamp(m.top + m.bottom + 16.0 * (st.max_cell - st.min_cell + 1), 320.0, 1400.0);
    return svg::wrap_rows(0, double(st.max_slot + 1), st.min_cell - 0.5, st.max_cell + 0.5, style::get().slot_px, row_h);
}

// The alley (cells 0..L-1) shaded, outside it the queues and escaped vehicles; the axes.
std::string slot_background(const Frame& f, const SlotTracks& st, double slot_step, const std::string& x_label) {
    const int L = st.L;
    std::string s = svg::alley_band(f, -0.5, L - 0.5);
    const int cell_step = L <= 24 ? 1 : int(svg::nice_step(L, 20));
    s += svg::axes(f, slot_step, x_label, 1,
                   [&](double y) {
                       const int c = int(std::lround(y));
                       if (c >= 0 && c < L) return c % cell_step == 0 || c == L - 1 ? fmt::format("{}", c) : std::string();
                       if (c == -1) return std::string("E queue, W out");
                       if (c == L) return std::string("W queue, E out");
                       return std::string();
                   },
                   "cell (shaded: the alley)");
    return s;
}

// A robot's step line (a cross in `collisions` at each slot it collided); its legend entry goes
// to `legend`.
std::string slot_track(const Frame& f, const SlotTracks& st, const Track& tr, const std::string& col,
                       int legend_row, svg::Markers& collisions, std::string& legend) {
    std::string d;
    for (size_t i = 0; i < tr.rows.size(); ++i) {
        const TraceRow& r = *tr.rows[i];
        const double x = f.px(r.slot), y = f.py(cell_of(r, st.L));
        if (i == 0) d += fmt::format("M{:.1f} {:.1f}", x, y);
        else d += fmt::format("H{:.1f}V{:.1f}", x, y);
        if (r.collision > 0) {
            collisions.paths += fmt::format("<path class=\"collision\" data-robot=\"{}\" data-slot=\"{}\" d=\"{}\"/>\n",
                                            tr.robot, r.slot, svg::cross(x, y, 4));
            ++collisions.count;
        }
    }
    const TraceRow& last = *tr.rows.back();
    if (last.x < st.L) d += fmt::format("H{:.1f}", f.px(st.max_slot + 1));   // still in the alley at the end
    legend += svg::legend_entry(f, legend_row, col, tr.group == 'W',
                                fmt::format("robot {} ({})", tr.robot,
                                            last.x >= st.L ? fmt::format("{}, t_e {}", tr.group, last.t_e)
                                                           : fmt::format("{}, not escaped", tr.group)));
    return svg::track(tr.group, "robot", tr.robot, col, d);
}

}  // namespace

std::string space_time_svg(const Trace& t, const std::string& title_in) {
    const SlotTracks st = collect_tracks(t);
    const svg::Rows rows = slot_rows(st);
    const Frame& f = rows.first;
    std::string s = svg::header(f.width, rows.height(), f.left, slot_title(t, title_in));
    const double slot_step = svg::nice_step(rows.span, 16);
    for (int k = 0; k < rows.count; ++k)
        s += slot_background(rows.row(k), st, slot_step, k + 1 == rows.count ? "time slot" : "");
    std::map<char, int> in_group;
    int legend_row = 0;
    svg::Markers collisions;
    std::string layer, legend;
    for (auto& tr : st.tracks)
        layer += slot_track(f, st, tr, svg::colour(tr.group, in_group[tr.group]++), legend_row++, collisions, legend);
    s += svg::in_rows(rows, layer + svg::marker_group(collisions));
    s += legend;
    s += svg::marker_legend(f, legend_row + 1, "collision", collisions);
    s += "</svg>\n";
    return s;
}

PositionRecorder::PositionRecorder(const world::AlleyWorld& w, std::vector<int> listing, double interval_s)
    : w_(w), listing_(std::move(listing)), interval_s_(interval_s), per_robot_(size_t(w.size())),
      contacts_seen_(size_t(w.size()), 0) {
    if (listing_.empty())
        for (int i = 0; i < w.size(); ++i) listing_.push_back(i);
}

void PositionRecorder::sample(double now_s) {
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
        for (const int i : listing_) {
            const Sample& sm = per_robot_[size_t(i)][k];
            s += fmt::format("{:.3f},{},{:.1f},{},{}\n", t_[k], w_.robot(i).id, sm.x_mm, kPlace[sm.place],
                             sm.bump ? 1 : 0);
        }
    return s;
}

double PositionRecorder::t_end() const { return t_.empty() ? 1.0 : std::max(1.0, t_.back()); }

// Time across to the last sample; up, the alley with a cell either side and every body
// position sampled outside it (escaped robots aside), half a cell of margin.
svg::Rows PositionRecorder::svg_rows() const {
    const auto& p = w_.params();
    const double alley_mm = p.cells * p.cell_mm;
    double lo = -p.cell_mm, hi = alley_mm + p.cell_mm;
    for (const auto& rs : per_robot_)
        for (const auto& sm : rs)
            if (sm.place != uint8_t(world::Place::Escaped)) {
                lo = std::min(lo, double(sm.x_mm));
                hi = std::max(hi, double(sm.x_mm));
            }
    const double end = t_end();
    const Frame m{0, 1, 0, 1};
    const double row_h = std::clamp(m.top + m.bottom + 16.0 * (hi - lo + p.cell_mm) / p.cell_mm, 320.0, 1400.0);
    return svg::wrap_rows(0, end, lo - p.cell_mm / 2, hi + p.cell_mm / 2, style::get().second_px, row_h);
}

// The slot boundaries the assistance node announced (every 5th labelled).
std::string PositionRecorder::svg_slots(const Frame& f) const {
    const double end = t_end();
    const style::Style& st = style::get();
    std::string s = fmt::format("<g class=\"slots\" stroke=\"{}\" stroke-width=\"0.6\">\n", st.slot_line);
    for (const auto& [slot, ts] : slots_) {
        if (ts > end) continue;
        s += fmt::format("<line class=\"slot\" data-slot=\"{}\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n",
                         slot, f.px(ts), f.top, f.px(ts), f.top + f.plot_h());
        if (slot % 5 == 0)
            s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\" stroke=\"none\" font-size=\"{:.1f}\" "
                             "text-anchor=\"middle\">{}</text>\n",
                             f.px(ts), f.top - 3, st.slot_text, st.small_px, slot);
    }
    s += "</g>\n";
    return s;
}

// The shaded alley, the cell boundaries and the axes of one row.
std::string PositionRecorder::svg_background(const Frame& f, double t_step, const std::string& x_label) const {
    const auto& p = w_.params();
    const double alley_mm = p.cells * p.cell_mm;
    std::string s = svg::alley_band(f, 0, alley_mm);
    s += fmt::format("<g class=\"cells\" stroke=\"{}\" stroke-width=\"0.6\">\n", style::get().cell_line);
    for (int c = 1; c < p.cells; ++c)
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"/>\n", f.left, f.py(c * p.cell_mm),
                         f.left + f.plot_w(), f.py(c * p.cell_mm));
    s += "</g>\n";
    const double cell_mm = p.cell_mm;
    s += svg::axes(f, t_step, x_label, cell_mm,
                   [&](double y) {
                       const int c = int(std::lround(y / cell_mm));
                       return c >= 0 && c <= p.cells && (c % 5 == 0 || c == p.cells) ? fmt::format("{:.0f}", y)
                                                                                    : std::string();
                   },
                   fmt::format("body centre (mm; lines: {:.0f} mm cells)", cell_mm));
    return s;
}

// Robot i's track up to the sample it escaped at (a cross in `bumps` at each bumper
// contact); its legend entry goes to `legend`.
std::string PositionRecorder::svg_track(const Frame& f, int i, int row, char g, const std::string& col,
                                        svg::Markers& bumps, std::string& legend) const {
    const world::Robot& r = w_.robot(i);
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
            bumps.paths += fmt::format("<path class=\"bump\" data-robot=\"{}\" d=\"{}\"/>\n", r.id, svg::cross(x, y, 4));
            ++bumps.count;
        }
    }
    const bool escaped = end < rs.size() || (!rs.empty() && rs.back().place == uint8_t(world::Place::Escaped));
    legend += svg::legend_entry(f, row, col, g == 'W',
                                fmt::format("robot {} ({}{})", r.id, g,
                                            escaped ? fmt::format(", out at {:.0f} s", t_[end - 1]) : ", not out"));
    return svg::track(g, "robot", r.id, col, d);
}

std::string PositionRecorder::svg(const std::string& title) const {
    const svg::Rows rows = svg_rows();
    const Frame& f = rows.first;
    std::string s = svg::header(f.width, rows.height(), f.left, title);
    const double t_step = svg::nice_step(rows.span, 16);
    for (int k = 0; k < rows.count; ++k)
        s += svg_background(rows.row(k), t_step,
                            k + 1 == rows.count
                                ? "simulated time (s); blue lines: slot boundaries (game slot numbers above)"
                                : "");
    std::map<char, int> in_group;
    svg::Markers bumps;
    std::string layer = svg_slots(f), legend;
    int row = 0;
    for (const int i : listing_) {
        const char g = w_.robot(i).heading == world::Heading::East ? 'E' : 'W';
        layer += svg_track(f, i, row++, g, svg::colour(g, in_group[g]++), bumps, legend);
    }
    s += svg::in_rows(rows, layer + svg::marker_group(bumps));
    s += legend;
    s += svg::marker_legend(f, w_.size() + 1, "bumper contact", bumps);
    s += "</svg>\n";
    return s;
}

}  // namespace sim
