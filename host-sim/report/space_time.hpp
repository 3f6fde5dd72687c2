#pragma once
// Space-time diagrams of one run, as SVG written directly (no plotting library, so every
// alley-sim run has them and the bytes depend only on the run):
//  - the slot diagram, from a trace in docs/trace-format.md (the firmware's trace.csv or
//    alley-model --trace): slots across, cells up, one step line per robot (E solid blue,
//    W dashed red: the figure style's, figure_style.hpp), a cross at every slot with a
//    collision, queues outside the shaded alley;
//  - the physical diagram, from the world's body positions sampled while the run goes
//    (PositionRecorder): simulated seconds across, millimetres along the alley up, the
//    slot boundaries the assistance node announced, a cross at every bumper contact.
// A long run's time axis scales, then wraps into rows, so no diagram grows past the style's
// maximum width (svg::wrap_rows).
// Both name robots by their scenario id and list them in the trace's (the scenario's) order;
// they carry their series as <path class="track E|W" data-robot=ID> and markers as
// <path class="collision"|"bump" data-robot=ID ...>, so tests and scripts can read them back.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace world {
class AlleyWorld;
}

namespace sim {

namespace svg {
struct Frame;
struct Markers;
struct Rows;
}  // namespace svg

class TraceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct TraceRow {
    int slot = 0, robot = 0;   // robot: its scenario id (alley-model: 1..n, or its --ids)
    char group = 'E';
    int x = 0, action = 0, collision = 0, t_e = 0;
};

struct Trace {
    std::map<std::string, std::string> meta;   // the "# alley trace v2:" key=value pairs
    std::vector<TraceRow> rows;
    int L = 0;
};

// Throws TraceError naming the source and the line on a malformed trace.
Trace parse_trace(const std::string& csv, const std::string& source);

// The slot-by-slot space-time diagram. `title` empty: one made from the trace's parameters.
std::string space_time_svg(const Trace& t, const std::string& title = {});

// Samples every robot's body position in the world every `interval_s` of simulated time
// (bumper contacts are collected every quantum in between, so none is missed).
class PositionRecorder {
public:
    // `listing`: the world's robot indices in the order the files list them (the scenario's);
    // empty: the world's order.
    explicit PositionRecorder(const world::AlleyWorld& w, std::vector<int> listing = {}, double interval_s = 0.05);
    void on_quantum(double now_s) {          // after the world stepped (inline: mostly no sample due)
        if (now_s + 1e-12 >= next_s_) sample(now_s);
    }
    double next_sample_s() const { return next_s_; }   // on_quantum samples from now_s + 1e-12 >= this on
    void on_slot(int slot, double now_s);    // a slot boundary (the game's slot numbering)
    std::string svg(const std::string& title) const;
    // The samples as CSV: t_s,robot,x_mm,place,bump (robot = its id, place queued|alley|escaped).
    std::string csv() const;
    size_t samples() const { return t_.size(); }

private:
    struct Sample {
        float x_mm;
        uint8_t place;   // world::Place
        bool bump;       // a contact began since the previous sample
    };
    void sample(double now_s);   // every robot's position and contacts now
    // The pieces of svg():
    double t_end() const;   // the time axis' end (s)
    svg::Rows svg_rows() const;
    std::string svg_background(const svg::Frame& f, double t_step, const std::string& x_label) const;
    std::string svg_slots(const svg::Frame& f) const;
    // Robot i (world index) drawn in legend row `row`.
    std::string svg_track(const svg::Frame& f, int i, int row, char group, const std::string& colour,
                          svg::Markers& bumps, std::string& legend) const;
    const world::AlleyWorld& w_;
    std::vector<int> listing_;   // world indices in listing order
    double interval_s_, next_s_ = 0;
    std::vector<double> t_;
    std::vector<std::vector<Sample>> per_robot_;
    std::vector<unsigned> contacts_seen_;
    std::vector<std::pair<int, double>> slots_;
};

}  // namespace sim
