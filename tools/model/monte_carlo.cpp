#include "monte_carlo.hpp"

#include "memo_decision.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace model {

namespace {
struct PolicyName {
    game::Policy policy;
    const char* name;
};
constexpr PolicyName kPolicyNames[] = {
    {game::Policy::kRandom, "random"}, {game::Policy::kRandomC, "random-c"}, {game::Policy::kNoComm, "nocomm"},
    {game::Policy::kTypes, "types"},   {game::Policy::kState, "state"},      {game::Policy::kCentral, "central"},
};
}  // namespace

const char* policy_name(game::Policy p) {
    for (const auto& pn : kPolicyNames)
        if (pn.policy == p) return pn.name;
    return "?";
}

bool parse_policy(const std::string& name, game::Policy& out) {
    for (const auto& pn : kPolicyNames)
        if (name == pn.name) {
            out = pn.policy;
            return true;
        }
    return false;
}

RunResult run_one(const Config& c, game::Policy policy, uint32_t run,
                  const std::function<void(const game::World&)>& trace) {
    game::Params p = c.params;
    p.policy = policy;
    RunResult r;
    r.run = run;
    r.run_seed = run_seed(c.seed, run);
    game::World w;
    w.set_decider(&game::memo_decide);  // decide()'s decisions, its solutions memoized
    if (!w.reset(p, c.east, c.west, r.run_seed)) return r;
    w.set_readings(c.readings);
    if (trace) {
        trace(w);
        while (!w.done() && w.slot() < c.cap) {
            w.step();
            trace(w);
        }
    } else {
        w.step_many(uint16_t(c.cap - w.slot()));  // free-flow stretches in one go
    }
    r.slots = w.slot();
    r.deadlock = !w.done();
    r.collisions = w.collision_events();
    double sum = 0;
    for (uint8_t i = 0; i < w.size(); ++i) {
        const int32_t t = w.vehicle(i).t_e;
        sum += t;
        r.makespan = std::max(r.makespan, t);
    }
    r.mean_elapsed = sum / w.size();
    return r;
}

namespace {
// The runs of a batch over `threads` threads, handed in chunks of consecutive runs to
// sink(results, count) (from the worker threads, several at once): nothing of batch size is
// allocated or zeroed here, so a batch that only sums its runs touches no memory per run.
template <class Sink>
void for_each_chunk(const Config& c, game::Policy policy, unsigned threads,
                    const std::function<void(uint32_t)>& progress, Sink&& sink) {
    std::atomic<uint32_t> next{0}, done{0};
    constexpr uint32_t kChunk = 256;
    auto worker = [&] {
        RunResult chunk[kChunk];
        for (;;) {
            const uint32_t begin = next.fetch_add(kChunk);
            if (begin >= c.runs) return;
            const uint32_t end = std::min(c.runs, begin + kChunk);
            for (uint32_t r = begin; r < end; ++r) chunk[r - begin] = run_one(c, policy, r);
            sink(static_cast<const RunResult*>(chunk), end - begin);
            done.fetch_add(end - begin);
        }
    };
    threads = std::max(1u, threads);
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    if (!progress) {
        worker();
    } else {
        std::thread last(worker);
        while (done.load() < c.runs) {
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
            progress(done.load());
        }
        last.join();
    }
    for (auto& t : pool) t.join();
}
}  // namespace

std::vector<RunResult> run_batch(const Config& c, game::Policy policy, unsigned threads,
                                 const std::function<void(uint32_t)>& progress) {
    std::vector<RunResult> out(c.runs);
    for_each_chunk(c, policy, threads, progress, [&](const RunResult* runs, uint32_t n) {
        std::copy(runs, runs + n, out.begin() + runs[0].run);
    });
    return out;
}

BatchTotals run_batch_totals(const Config& c, game::Policy policy, unsigned threads) {
    std::atomic<uint64_t> slots{0};
    for_each_chunk(c, policy, threads, {}, [&](const RunResult* runs, uint32_t n) {
        uint64_t sum = 0;
        for (uint32_t i = 0; i < n; ++i) sum += runs[i].slots;
        slots.fetch_add(sum);
    });
    BatchTotals t;
    t.runs = c.runs;
    t.slots = slots.load();
    return t;
}

namespace {
template <class F>
Stat stat_of(const std::vector<RunResult>& runs, F value) {
    Stat s;
    if (runs.empty()) return s;
    double sum = 0;
    s.min = s.max = value(runs[0]);
    for (const auto& r : runs) {
        const double v = value(r);
        sum += v;
        s.min = std::min(s.min, v);
        s.max = std::max(s.max, v);
    }
    s.mean = sum / runs.size();
    if (runs.size() > 1) {
        double sq = 0;
        for (const auto& r : runs) sq += (value(r) - s.mean) * (value(r) - s.mean);
        s.ci95 = 1.96 * std::sqrt(sq / (runs.size() - 1)) / std::sqrt(double(runs.size()));
    }
    return s;
}
}  // namespace

Summary summarize(game::Policy policy, const std::vector<RunResult>& runs) {
    Summary s;
    s.policy = policy;
    s.runs = uint32_t(runs.size());
    s.mean_elapsed = stat_of(runs, [](const RunResult& r) { return r.mean_elapsed; });
    s.makespan = stat_of(runs, [](const RunResult& r) { return double(r.makespan); });
    s.collisions = stat_of(runs, [](const RunResult& r) { return double(r.collisions); });
    s.slots = stat_of(runs, [](const RunResult& r) { return double(r.slots); });
    for (const auto& r : runs) s.deadlocks += r.deadlock ? 1 : 0;
    return s;
}

}  // namespace model
