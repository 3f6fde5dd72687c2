// host-sim's space-time diagrams: traces read back, one series per robot (by its id, in the
// trace's order), markers.
#include <gtest/gtest.h>

#include <string>

#include <fmt/format.h>

#include "report/figure_style.hpp"
#include "report/space_time.hpp"
#include "world/alley_world.hpp"

namespace {

// 1 vs 1 in L = 3: W backs out after a collision in slot 2, E escapes in slot 3; W never does.
// Robot 7 (E) is listed before robot 3 (W): the diagram keeps the trace's order, not the ids'.
const char* kTrace =
    "# alley trace v2: policy=nocomm L=3 k=10 D=2 tau=9 w=6 east=1 west=1 seed=7 run=0 run_seed=1 cap=50\n"
    "slot,robot,group,x,action,collision,t_e\n"
    "0,7,E,-1,0,0,0\n"
    "0,3,W,-1,0,0,0\n"
    "1,7,E,0,1,0,1\n"
    "1,3,W,0,1,0,1\n"
    "2,7,E,0,1,1,12\n"
    "2,3,W,0,1,1,12\n"
    "3,7,E,1,1,0,13\n"
    "3,3,W,-1,-1,0,13\n"
    "4,7,E,3,1,0,14\n"
    "4,3,W,-1,0,0,14\n";

size_t count(const std::string& hay, const std::string& needle) {
    size_t n = 0;
    for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
    return n;
}

}  // namespace

TEST(SpaceTime, ParsesTheTraceFormat) {
    const sim::Trace t = sim::parse_trace(kTrace, "t.csv");
    EXPECT_EQ(t.L, 3);
    EXPECT_EQ(t.meta.at("policy"), "nocomm");
    ASSERT_EQ(t.rows.size(), 10u);
    EXPECT_EQ(t.rows[5].slot, 2);
    EXPECT_EQ(t.rows[5].group, 'W');
    EXPECT_EQ(t.rows[5].robot, 3);
    EXPECT_EQ(t.rows[5].collision, 1);
    EXPECT_EQ(t.rows[5].t_e, 12);
}

TEST(SpaceTime, MalformedTracesNameTheLine) {
    auto err = [](const std::string& text) {
        try {
            sim::parse_trace(text, "bad.csv");
        } catch (const sim::TraceError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string meta = "# alley trace v2: L=3\n";
    const std::string hdr = "slot,robot,group,x,action,collision,t_e\n";
    EXPECT_EQ(err(meta + "slot,x\n"), "bad.csv:2: expected the header 'slot,robot,group,x,action,collision,t_e'");
    EXPECT_EQ(err("# alley trace v1: L=3\nslot,vehicle,group,x,action,collision,t_e\n"),
              "bad.csv:2: a v1 trace (robots numbered 0..n-1); write it again with this version (v2 names robots "
              "by their ids, docs/trace-format.md)");
    EXPECT_EQ(err(meta + hdr + "0,65536,E,-1,0,0,0\n"), "bad.csv:3: slot or robot id out of range");
    EXPECT_EQ(err(meta + hdr + "0,0,E,-1,0,0\n"), "bad.csv:3: 6 fields, a trace row has 7");
    EXPECT_EQ(err(meta + hdr + "0,0,E,minus,0,0,0\n"), "bad.csv:3: 'minus' is not an integer");
    EXPECT_EQ(err(meta + hdr + "0,0,N,-1,0,0,0\n"), "bad.csv:3: group must be E or W");
    EXPECT_EQ(err(hdr + "0,0,E,-1,0,0,0\n"), "bad.csv: the '# alley trace v2:' line has no L=");
    EXPECT_EQ(err(""), "bad.csv: no trace header (docs/trace-format.md)");
}

TEST(SpaceTime, OneTrackPerRobotAndACrossPerCollision) {
    const std::string svg = sim::space_time_svg(sim::parse_trace(kTrace, "t.csv"));
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("</svg>\n"), std::string::npos);
    EXPECT_EQ(count(svg, "class=\"track "), 2u);
    EXPECT_EQ(count(svg, "class=\"track E\" data-robot=\"7\""), 1u);
    EXPECT_EQ(count(svg, "class=\"track W\" data-robot=\"3\""), 1u);
    EXPECT_EQ(count(svg, "stroke-dasharray"), 2u) << "W's track and its legend line are dashed, E's are not";
    EXPECT_EQ(count(svg, "class=\"collision\""), 2u);
    EXPECT_EQ(count(svg, "class=\"collision\" data-robot=\"3\" data-slot=\"2\""), 1u);
    const size_t first = svg.find("robot 7 (E, t_e 14)"), second = svg.find("robot 3 (W, not escaped)");
    ASSERT_NE(first, std::string::npos);
    ASSERT_NE(second, std::string::npos);
    EXPECT_LT(first, second) << "the legend lists the robots in the trace's order";
    EXPECT_NE(svg.find("nocomm 1 vs 1, L=3"), std::string::npos);
    EXPECT_EQ(svg, sim::space_time_svg(sim::parse_trace(kTrace, "t.csv"))) << "deterministic";
}

TEST(SpaceTime, PositionDiagramHasEveryRobotSlotLinesAndBumps) {
    world::WorldParams p;
    p.cells = 4;
    world::AlleyWorld w(p);
    const int e = w.add_robot(5, world::Heading::East);
    const int wst = w.add_robot(9, world::Heading::West);
    sim::PositionRecorder rec(w, {wst, e}, 0.05);   // listed W first, as a scenario may
    for (int i : {e, wst}) {
        auto& d = w.robot(i).drive;
        d.dir_left = d.dir_right = 1;
        d.duty_left = d.duty_right = 200;
    }
    // Both drive at each other: they meet in the alley and their bumpers close.
    double t = 0;
    for (int k = 0; k < 8000; ++k) {
        w.step(0.001);
        t += 0.001;
        rec.on_quantum(t);
        if (k % 4000 == 0) rec.on_slot(1 + k / 4000, t);
    }
    ASSERT_GT(w.robot(e).contacts, 0u);
    EXPECT_EQ(rec.samples(), 160u);
    const std::string svg = rec.svg("test");
    EXPECT_EQ(count(svg, "class=\"track "), 2u);
    EXPECT_EQ(count(svg, "class=\"track E\" data-robot=\"5\""), 1u);
    EXPECT_EQ(count(svg, "class=\"track W\" data-robot=\"9\""), 1u);
    EXPECT_EQ(count(svg, "class=\"slot\""), 2u);
    EXPECT_GE(count(svg, "class=\"bump\" data-robot=\"5\""), 1u);
    EXPECT_GE(count(svg, "class=\"bump\" data-robot=\"9\""), 1u);
    EXPECT_LT(svg.find("robot 9 (W"), svg.find("robot 5 (E")) << "the legend in listing order";
    const std::string csv = rec.csv();
    EXPECT_EQ(csv.rfind("t_s,robot,x_mm,place,bump\n0.001,9,", 0), 0u) << csv.substr(0, 80);
    EXPECT_NE(csv.find("\n0.001,5,"), std::string::npos) << "robots by their ids, W's first";
}

namespace {

// 1 vs 1 in L = 5 for `slots` slots: both wait in their queues, E escapes at the end.
std::string long_trace(int slots) {
    std::string t = "# alley trace v2: policy=random L=5 k=10 D=2 tau=15 w=10 east=1 west=1 seed=1 run=0 run_seed=1 cap=900\n"
                    "slot,robot,group,x,action,collision,t_e\n";
    for (int s = 0; s < slots; ++s) {
        const bool last = s + 1 == slots;
        t += fmt::format("{},1,E,{},0,{},{}\n", s, last ? 5 : -1, s % 50 == 7 ? 1 : 0, s);
        t += fmt::format("{},2,W,-1,0,{},{}\n", s, s % 50 == 7 ? 1 : 0, s);
    }
    return t;
}

double svg_width(const std::string& svg) {
    const size_t at = svg.find("<svg ");
    const size_t w = svg.find("width=\"", at);
    return std::stod(svg.substr(w + 7));
}

}  // namespace

TEST(SpaceTime, LongRunsWrapIntoRowsWithinTheMaximumWidth) {
    const double max_px = sim::style::get().max_width_px;
    ASSERT_GT(max_px, 0);
    const std::string short_run = sim::space_time_svg(sim::parse_trace(long_trace(40), "short.csv"));
    EXPECT_LE(svg_width(short_run), max_px);
    EXPECT_EQ(count(short_run, "class=\"row\""), 0u) << "a short run is one plot";
    for (int slots : {150, 600, 2000}) {
        const std::string svg = sim::space_time_svg(sim::parse_trace(long_trace(slots), "long.csv"));
        EXPECT_LE(svg_width(svg), max_px) << slots << " slots";
        EXPECT_EQ(count(svg, "class=\"track E\" data-robot=\"1\""), 1u) << "each track drawn once, shown in every row";
        EXPECT_EQ(count(svg, "class=\"collision\""), size_t(2 * ((slots - 8) / 50 + 1)));
        // At least the style's lowest density (px per slot) in every row: rows = ceil(slots * lo / room).
        const size_t rows = count(svg, "class=\"row\"");
        if (slots == 150) {
            EXPECT_EQ(rows, 0u) << "150 slots scale into one row";
        } else {
            EXPECT_GE(rows, 2u) << slots << " slots wrap";
        }
        EXPECT_EQ(count(svg, ">time slot</text>"), 1u) << "one x label, under the last row";
    }
}

TEST(SpaceTime, ColoursFontAndSizesAreTheFigureStyles) {
    const sim::style::Style& st = sim::style::get();
    EXPECT_EQ(st.east_shades.at(0), st.east) << "a group's first robot has the group's colour";
    EXPECT_EQ(st.west_shades.at(0), st.west);
    EXPECT_NE(st.east, st.west);
    const std::string svg = sim::space_time_svg(sim::parse_trace(kTrace, "t.csv"));
    EXPECT_NE(svg.find("class=\"track E\" data-robot=\"7\" fill=\"none\" stroke=\"" + st.east + "\""), std::string::npos);
    EXPECT_NE(svg.find("class=\"track W\" data-robot=\"3\" fill=\"none\" stroke=\"" + st.west + "\""), std::string::npos);
    EXPECT_NE(svg.find("font-family=\"" + st.font_family + "\""), std::string::npos);
    EXPECT_DOUBLE_EQ(sim::style::px(72), st.dpi) << "a point is 1/72 inch, a pixel 1/dpi";
}
