// alley-model: Monte Carlo runs of the narrow-alley game model (docs/game-model.md),
// the per-run results and summaries behind ./alley figures, one run's trace, and a benchmark.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <fmt/ostream.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "cli/cli_common.hpp"
#include "cli/version_flag.hpp"
#include "json/json_text.hpp"
#include "monte_carlo.hpp"

namespace {

// "60", "30.5", "3L", "1.5L" -> half-slots. Throws CLI::ValidationError on bad input.
int parse_half_slots(const std::string& text, int L, const char* what) {
    std::string t = text;
    double factor = 1;
    if (!t.empty() && (t.back() == 'L' || t.back() == 'l')) {
        t.pop_back();
        factor = L;
        if (t.empty()) t = "1";
    }
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(t, &used);
    } catch (...) {
        used = 0;
    }
    if (used != t.size() || !std::isfinite(v) || v < 0)
        throw CLI::ValidationError(what, "'" + text + "' is not a number of slots (e.g. 60, 30.5, 3L, 1.5L)");
    const double half = 2 * v * factor;
    if (std::fabs(half - std::round(half)) > 1e-9)
        throw CLI::ValidationError(what, "'" + text + "' is not a whole number of half-slots");
    return int(std::lround(half));
}

// A robot of the trace: the model's vehicle (east 0..east-1 from the queue's head, then west)
// and the id the trace names it by.
struct ListedRobot {
    uint8_t vehicle = 0;
    int id = 0;
};

// One --ids entry, ID:GN (robot ID is group G's N-th in its queue, 0 = the head). Throws.
ListedRobot parse_listed_robot(const std::string& entry, int east, int west) {
    const auto bad = [&](const std::string& why) {
        return CLI::ValidationError("--ids", "'" + entry + "': " + why + " (entries are ID:GN, e.g. 7:W0,3:E0,12:E1)");
    };
    const size_t colon = entry.find(':');
    if (colon == std::string::npos || colon + 2 > entry.size()) throw bad("not ID:GN");
    const char g = entry[colon + 1];
    if (g != 'E' && g != 'W') throw bad("the group is E or W");
    int id = -1, place = -1;
    const auto whole = [](const std::string& t, int& v) {
        const auto [end, err] = std::from_chars(t.data(), t.data() + t.size(), v);
        return !t.empty() && err == std::errc() && end == t.data() + t.size();
    };
    if (!whole(entry.substr(0, colon), id) || id < 0 || id > 65535) throw bad("the id is 0..65535");
    const int size = g == 'E' ? east : west;
    if (!whole(entry.substr(colon + 2), place) || place < 0 || place >= size)
        throw bad(fmt::format("group {} has {} robot{} (--{})", g, size, size == 1 ? "" : "s",
                              g == 'E' ? "east" : "west"));
    return ListedRobot{uint8_t(g == 'E' ? place : east + place), id};
}

// The robots in the order the trace lists them: --ids as given, or (empty) ids 1..n, E then W.
std::vector<ListedRobot> listed_robots(const std::string& list, int east, int west) {
    std::vector<ListedRobot> robots;
    if (list.empty()) {
        for (int v = 0; v < east + west; ++v) robots.push_back(ListedRobot{uint8_t(v), v + 1});
        return robots;
    }
    std::set<int> ids, vehicles;
    std::stringstream ss(list);
    for (std::string entry; std::getline(ss, entry, ',');) {
        robots.push_back(parse_listed_robot(entry, east, west));
        if (!ids.insert(robots.back().id).second)
            throw CLI::ValidationError("--ids", fmt::format("robot id {} is listed twice", robots.back().id));
        if (!vehicles.insert(robots.back().vehicle).second)
            throw CLI::ValidationError("--ids", "'" + entry + "': that queue place is taken twice");
    }
    if (int(robots.size()) != east + west)
        throw CLI::ValidationError("--ids", fmt::format("{} robot{} listed, --east and --west make {}", robots.size(),
                                                        robots.size() == 1 ? "" : "s", east + west));
    return robots;
}

std::string fmt_half(int half2) { return half2 % 2 ? fmt::format("{}.5", half2 / 2) : fmt::format("{}", half2 / 2); }

// A number of half-slots as the trace header writes it (60 or 30.5), as a JSON number.
sim::Json half_json(int half2) { return half2 % 2 ? sim::Json(half2 / 2.0) : sim::Json(half2 / 2); }

bool contract_readings(const game::Readings& r) { return r.stall_rule && r.commit_rule && r.collision_in_elapsed; }

// The readings other than the contract's, as " stall_rule=off ..." (empty for the contract's).
std::string readings_text(const game::Readings& r) {
    std::string t;
    if (!r.stall_rule) t += " stall_rule=off";
    if (!r.commit_rule) t += " commit_rule=off";
    if (!r.collision_in_elapsed) t += " collision_cost_in=utility";
    return t;
}

sim::Json params_json(const model::Config& c, unsigned threads) {
    const auto& p = c.params;
    sim::Json j = {{"L", p.L},
            {"k", p.k},
            {"D", p.D},
            {"tau", half_json(p.tau2)},
            {"w", half_json(p.w2)},
            {"tau2", p.tau2},
            {"w2", p.w2},
            {"east", c.east},
            {"west", c.west},
            {"seed", c.seed},
            {"runs", c.runs},
            {"cap", c.cap},
            {"threads", threads},
            {"run_seed", "splitmix64(seed + run)"},
            {"vehicle_stream", "pcg32(run_seed, vehicle_id)"}};
    if (!contract_readings(c.readings))   // recorded when not the contract's (docs/reproduction.md)
        j["readings"] = {{"stall_rule", c.readings.stall_rule ? "on" : "off"},
                         {"commit_rule", c.readings.commit_rule ? "on" : "off"},
                         {"collision_cost_in", c.readings.collision_in_elapsed ? "elapsed" : "utility"}};
    return j;
}

sim::Json stat_json(const model::Stat& s) {
    return {{"mean", sim::rounded(s.mean, 6)},
            {"ci95", sim::rounded(s.ci95, 6)},
            {"min", sim::number(s.min)},
            {"max", sim::number(s.max)}};
}

int run_trace(const model::Config& c, game::Policy policy, uint32_t run, const std::string& path,
              const std::vector<ListedRobot>& robots) {
    std::error_code ec;   // its folder is made as -o's is (runs/ in a fresh checkout); a failure shows below
    const auto folder = std::filesystem::path(path).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder, ec);
    std::ofstream f(path);
    if (!f) {
        fmt::print(stderr, "alley-model: cannot write {}\n", path);
        return 1;
    }
    const auto& p = c.params;
    fmt::print(f, "# alley trace v2: policy={} L={} k={} D={} tau={} w={} east={} west={} seed={} run={} run_seed={} cap={}{}\n",
               model::policy_name(policy), p.L, p.k, p.D, fmt_half(p.tau2), fmt_half(p.w2), c.east, c.west, c.seed,
               run, model::run_seed(c.seed, run), c.cap, readings_text(c.readings));
    fmt::print(f, "slot,robot,group,x,action,collision,t_e\n");
    const auto r = model::run_one(c, policy, run, [&](const game::World& w) {
        for (const ListedRobot& robot : robots) {
            const auto& v = w.vehicle(robot.vehicle);
            const auto& rec = w.record(robot.vehicle);
            if (w.slot() > 0 && !rec.active) continue;  // escaped before this slot
            fmt::print(f, "{},{},{},{},{},{},{}\n", w.slot(), robot.id, v.group == game::Group::kEast ? 'E' : 'W', v.x,
                       w.slot() == 0 ? 0 : int(rec.action), w.slot() == 0 ? 0 : int(rec.collided), v.t_e);
        }
    });
    fmt::print(stderr, "alley-model: trace of {} run {} ({} slots, mean elapsed {:.1f}, makespan {}{}) in {}\n",
               model::policy_name(policy), run, r.slots, r.mean_elapsed, r.makespan, r.deadlock ? ", DEADLOCK" : "",
               path);
    return 0;
}

int run_bench(const model::Config& base, const std::vector<game::Policy>& policies, unsigned threads) {
    model::Config c = base;
    c.east = c.west = 1;
    fmt::print("one-vs-one Monte Carlo runs per second (L={}, k={}, D={}, {} runs each)\n", c.params.L, c.params.k,
               c.params.D, c.runs);
    for (const auto policy : policies) {
        for (const unsigned t : {1u, threads}) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::clock_t c0 = std::clock();
            const model::BatchTotals totals = model::run_batch_totals(c, policy, t);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
            const double slots = double(totals.slots);
            // wall-clock rate, and per CPU second (what one core does when the machine is shared)
            fmt::print("  {:<9} {} thread{}: {:>10.0f} runs/s wall, {:>10.0f} runs per CPU-second  ({:.1f} slots/run)\n",
                       model::policy_name(policy), t, t == 1 ? " " : "s", c.runs / s, c.runs / cpu, slots / c.runs);
            if (threads == 1) break;
        }
    }
    return 0;
}

// The command line as given (validated into a model::Config by make_config).
struct Options {
    int L = 20, k = 10, D = 2, east = 1, west = 1, cap = game::kDefaultSlotCap;
    std::string utility_end = "3L", utility_width = "2L", policy_list = "all", out_dir, trace_path, ids;
    std::string stall_rule = "on", commit_rule = "on", collision_cost_in = "elapsed";  // readings
    uint64_t seed = 1;
    uint32_t runs = 10000, trace_run = 0;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    bool bench = false, quiet = false;
    int tau2 = 0, w2 = 0;  // --utility-end (tau) and --utility-width (w) in half-slots, set by make_config
};

void add_options(CLI::App& app, Options& o) {
    app.add_option("-L,--length", o.L, "alley length in cells")->check(CLI::Range(2, int(game::kMaxL)));
    app.add_option("-k,--collision-cost", o.k, "collision cost k in slots")->check(CLI::Range(0, int(game::kMaxK)));
    app.add_option("-D,--range", o.D, "sensing range in cells")->check(CLI::Range(1, int(game::kMaxL)));
    app.add_option("--utility-end", o.utility_end, "tau, the end of the utility block: slots or a multiple of L (60, 1.5L)")
        ->capture_default_str();
    app.add_option("--utility-width", o.utility_width, "w, the width of the utility's triangle leg: slots or a multiple of L")
        ->capture_default_str();
    app.add_option("--stall-rule", o.stall_rule, "reading: R1, the stall rule, on (the contract) or off")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--commit-rule", o.commit_rule,
                   "reading: R2, the commit rule of NOCOMM, TYPES and STATE, on (the contract) or off")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--collision-cost-in", o.collision_cost_in,
                   "reading: a collision adds k to the elapsed time (elapsed, the contract) or costs k only in the "
                   "stage game's payoffs (utility)")
        ->check(CLI::IsMember({"elapsed", "utility"}))->capture_default_str();
    app.add_option("-e,--east", o.east, "eastbound group size")->check(CLI::Range(0, int(game::kMaxVehicles)));
    app.add_option("-w,--west", o.west, "westbound group size")->check(CLI::Range(0, int(game::kMaxVehicles)));
    app.add_option("-p,--policy", o.policy_list,
                   "comma list of random,random-c,nocomm,types,state,central, or all")->capture_default_str();
    app.add_option("-r,--runs", o.runs, "runs per policy")->check(CLI::Range(1u, 100000000u));
    app.add_option("-s,--seed", o.seed, "base seed (run r uses splitmix64(seed + r))")->check(cli::non_negative_integer());
    app.add_option("--cap", o.cap, "slot cap: a run reaching it is a deadlock")->check(CLI::Range(1, 60000));
    app.add_option("-j,--threads", o.threads, "worker threads (results do not depend on it)")->check(CLI::Range(1u, 256u));
    app.add_option("-o,--out", o.out_dir, "directory for runs.csv, summary.csv, summary.json");
    app.add_option("--trace", o.trace_path, "write one run's slot-by-slot trace (docs/trace-format.md) to this CSV");
    app.add_option("--trace-run", o.trace_run, "run index of the trace");
    app.add_option("--ids", o.ids,
                   "the trace's robots in the order it lists them, ID:GN each (robot ID is group G's N-th, 0 = the "
                   "queue's head), e.g. 7:W0,3:E0,12:E1; default 1..n, E then W");
    app.add_flag("--bench", o.bench, "print one-vs-one runs per second on 1 and on all threads");
    app.add_flag("-q,--quiet", o.quiet, "no progress on stderr");
}

// The checks CLI11 cannot do on its own (throws CLI::ValidationError); sets o.tau2 and o.w2.
model::Config make_config(Options& o) {
    model::Config c;
    c.params = game::default_params(game::Policy::kRandom, int16_t(o.L));
    c.params.k = int16_t(o.k);
    c.params.D = int16_t(o.D);
    o.tau2 = parse_half_slots(o.utility_end, o.L, "--utility-end");
    o.w2 = parse_half_slots(o.utility_width, o.L, "--utility-width");
    if (o.tau2 > game::kMaxTau2) throw CLI::ValidationError("--utility-end", "too large");
    if (o.w2 < 1 || o.w2 > game::kMaxW2)
        throw CLI::ValidationError("--utility-width", fmt::format("must be 0.5 .. {} slots", game::kMaxW2 / 2));
    if (o.D > o.L) throw CLI::ValidationError("--range", "must not exceed the alley length");
    if (o.east + o.west < 1 || o.east + o.west > game::kMaxVehicles)
        throw CLI::ValidationError("--east/--west", fmt::format("1 .. {} vehicles in total", game::kMaxVehicles));
    c.readings.stall_rule = o.stall_rule == "on";
    c.readings.commit_rule = o.commit_rule == "on";
    c.readings.collision_in_elapsed = o.collision_cost_in == "elapsed";
    c.params.tau2 = int16_t(o.tau2);
    c.params.w2 = int16_t(o.w2);
    c.east = uint8_t(o.east);
    c.west = uint8_t(o.west);
    c.seed = o.seed;
    c.runs = o.runs;
    c.cap = uint16_t(o.cap);
    return c;
}

std::vector<game::Policy> parse_policies(const std::string& list) {
    std::vector<game::Policy> policies;
    std::stringstream ss(list == "all" ? "random,random-c,nocomm,types,state,central" : list);
    for (std::string name; std::getline(ss, name, ',');) {
        game::Policy pol;
        if (!model::parse_policy(name, pol)) throw CLI::ValidationError("--policy", "unknown policy '" + name + "'");
        policies.push_back(pol);
    }
    if (policies.empty()) throw CLI::ValidationError("--policy", "no policy given");
    return policies;
}

// The runs of one policy, with progress on stderr once it takes more than 2 s (unless quiet).
std::vector<model::RunResult> run_policy(const model::Config& c, game::Policy pol, unsigned threads, bool quiet) {
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](uint32_t done) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!quiet && s > 2) fmt::print(stderr, "\ralley-model: {} {}/{} runs", model::policy_name(pol), done, c.runs);
    };
    auto runs = model::run_batch(c, pol, threads, progress);
    if (!quiet && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > 2)
        fmt::print(stderr, "\n");
    return runs;
}

void print_summaries(const Options& o, const model::Config& c, const std::vector<model::Summary>& summaries) {
    fmt::print("L={} k={} D={} tau={} w={} east={} west={} seed={} runs={} cap={}{}\n", c.params.L, c.params.k,
               c.params.D, fmt_half(o.tau2), fmt_half(o.w2), o.east, o.west, o.seed, o.runs, o.cap,
               readings_text(c.readings));
    fmt::print("{:<9} {:>18} {:>18} {:>11} {:>9}\n", "policy", "mean elapsed", "makespan", "collisions",
               "deadlocks");
    for (const auto& s : summaries)
        fmt::print("{:<9} {:>10.3f} ±{:>6.3f} {:>10.3f} ±{:>6.3f} {:>11.3f} {:>9}\n", model::policy_name(s.policy),
                   s.mean_elapsed.mean, s.mean_elapsed.ci95, s.makespan.mean, s.makespan.ci95,
                   s.collisions.mean, s.deadlocks);
}

void write_runs_csv(std::ostream& rc, const std::vector<game::Policy>& policies,
                    const std::vector<std::vector<model::RunResult>>& all) {
    fmt::print(rc, "policy,run,run_seed,mean_elapsed,makespan,collisions,slots,deadlock\n");
    for (size_t i = 0; i < policies.size(); ++i)
        for (const auto& r : all[i])
            fmt::print(rc, "{},{},{},{:.6f},{},{},{},{}\n", model::policy_name(policies[i]), r.run, r.run_seed,
                       r.mean_elapsed, r.makespan, r.collisions, r.slots, r.deadlock ? 1 : 0);
}

void write_summary_csv(std::ostream& sc, const Options& o, const std::vector<model::Summary>& summaries) {
    fmt::print(sc, "policy,L,k,D,tau,w,east,west,seed,runs,cap,mean_elapsed,mean_elapsed_ci95,makespan,"
                   "makespan_ci95,collisions,collisions_ci95,deadlocks\n");
    for (const auto& s : summaries)
        fmt::print(sc, "{},{},{},{},{},{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{}\n",
                   model::policy_name(s.policy), o.L, o.k, o.D, fmt_half(o.tau2), fmt_half(o.w2), o.east, o.west,
                   o.seed, o.runs, o.cap, s.mean_elapsed.mean, s.mean_elapsed.ci95, s.makespan.mean, s.makespan.ci95,
                   s.collisions.mean, s.collisions.ci95, s.deadlocks);
}

void write_summary_json(std::ostream& js, const model::Config& c, unsigned threads,
                        const std::vector<model::Summary>& summaries) {
    sim::Json policies = sim::Json::array();
    for (const auto& s : summaries)
        policies.push_back({{"policy", model::policy_name(s.policy)},
                            {"runs", s.runs},
                            {"mean_elapsed", stat_json(s.mean_elapsed)},
                            {"makespan", stat_json(s.makespan)},
                            {"collisions", stat_json(s.collisions)},
                            {"slots", stat_json(s.slots)},
                            {"deadlocks", s.deadlocks}});
    js << sim::json_text({{"tool", "alley-model"}, {"params", params_json(c, threads)}, {"policies", policies}});
}

// The batch mode: every policy's runs, the summary table on stdout, the files into -o.
int run_batches(const Options& o, const model::Config& c, const std::vector<game::Policy>& policies) {
    std::ofstream rc, sc, js;   // opened before the runs: an -o that cannot be written fails at once
    if (!o.out_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.out_dir, ec);
        if (ec) throw std::runtime_error("cannot create the output directory '" + o.out_dir + "': " + ec.message());
        rc.open(o.out_dir + "/runs.csv");
        sc.open(o.out_dir + "/summary.csv");
        js.open(o.out_dir + "/summary.json");
        if (!rc || !sc || !js) throw std::runtime_error("cannot write into " + o.out_dir);
    }
    std::vector<model::Summary> summaries;
    std::vector<std::vector<model::RunResult>> all;
    for (const auto pol : policies) {
        all.push_back(run_policy(c, pol, o.threads, o.quiet));
        summaries.push_back(model::summarize(pol, all.back()));
    }
    print_summaries(o, c, summaries);
    if (o.out_dir.empty()) return 0;
    write_runs_csv(rc, policies, all);
    write_summary_csv(sc, o, summaries);
    write_summary_json(js, c, o.threads, summaries);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {   // nothing escapes main: a throw anywhere, option set-up included, is a message and exit 1
        CLI::App app{"alley-model: Monte Carlo runs of the narrow-alley game (docs/game-model.md)", "alley-model"};
        app.footer(cli::exit_status_footer());
        cli::add_version_flag(app);
        Options o;
        add_options(app, o);
        try {
            app.parse(argc, argv);
            const model::Config c = make_config(o);
            const std::vector<game::Policy> policies = parse_policies(o.policy_list);
            const std::vector<ListedRobot> robots = listed_robots(o.ids, o.east, o.west);
            if (!o.trace_path.empty()) return run_trace(c, policies.front(), o.trace_run, o.trace_path, robots);
            if (o.bench) return run_bench(c, policies, o.threads);
            return run_batches(o, c, policies);
        } catch (const CLI::ParseError& e) {   // also make_config's and parse_policies' checks
            return cli::exit_code(app, e);
        }
    } catch (const std::exception& e) {   // e.g. an -o directory that cannot be written
        fmt::print(stderr, "alley-model: {}\n", e.what());
    } catch (...) {
        std::fputs("alley-model: unexpected error\n", stderr);
    }
    return 1;
}
