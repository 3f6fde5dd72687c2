#include "report/figure_style.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace sim::style {

namespace {

// figure_style.json as a string literal (CMake writes it from the source file at configure time).
const char* const kStyleJson =
#include "report/figure_style_json.inc"
    ;

std::vector<std::string> strings(const nlohmann::json& a) {
    std::vector<std::string> out;
    for (const auto& s : a) out.push_back(s.get<std::string>());
    return out;
}

Style parse() {
    const auto j = nlohmann::json::parse(kStyleJson);
    Style s;
    s.dpi = j.at("dpi").get<double>();
    const auto to_px = [&](double pt) { return pt * s.dpi / 72.0; };
    s.east = j.at("group").at("E").get<std::string>();
    s.west = j.at("group").at("W").get<std::string>();
    s.east_shades = strings(j.at("group_shades").at("E"));
    s.west_shades = strings(j.at("group_shades").at("W"));
    const auto& n = j.at("neutral");
    for (auto [field, key] : {std::pair{&s.text, "text"}, {&s.axis, "axis"}, {&s.grid, "grid"}, {&s.alley, "alley"},
                              {&s.marker, "marker"}, {&s.slot_line, "slot_line"}, {&s.slot_text, "slot_text"},
                              {&s.cell_line, "cell_line"}})
        *field = n.at(key).get<std::string>();
    const auto& f = j.at("font");
    s.font_family = f.at("family").get<std::string>() + ", " + f.at("fallback").get<std::string>();
    s.font_px = to_px(f.at("size_pt").get<double>());
    s.title_px = to_px(f.at("title_pt").get<double>());
    s.small_px = to_px(f.at("small_pt").get<double>());
    const auto& l = j.at("line_pt");
    s.track_px = to_px(l.at("track").get<double>());
    s.axis_px = to_px(l.at("axis").get<double>());
    s.marker_px = to_px(l.at("marker").get<double>());
    const auto& dash = j.at("west_dash_pt");
    s.west_dash = fmt::format("{:.1f} {:.1f}", to_px(dash.at(0).get<double>()), to_px(dash.at(1).get<double>()));
    s.max_width_px = j.at("width").at("max_px").get<double>();
    s.min_width_px = j.at("width").at("min_px").get<double>();
    const auto& w = j.at("wrap");
    s.slot_px = {w.at("slot_px").at(0).get<double>(), w.at("slot_px").at(1).get<double>()};
    s.second_px = {w.at("second_px").at(0).get<double>(), w.at("second_px").at(1).get<double>()};
    return s;
}

}  // namespace

const Style& get() {
    static const Style s = parse();
    return s;
}

std::string group_colour(char group, int index) {
    const auto& shades = group == 'E' ? get().east_shades : get().west_shades;
    return shades[size_t(index) % shades.size()];
}

double px(double pt) { return pt * get().dpi / 72.0; }

}  // namespace sim::style
