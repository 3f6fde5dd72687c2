#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "board.hpp"
#include "core/event_loop.hpp"
#include "core/timers.hpp"

using hal::host::Device;
using B = board::Host;
using Loop = core::EventLoop<B>;

namespace {
struct RecordingApp {
    using Timers = core::SoftTimers<4>;
    Timers t;
    std::vector<std::string> seen;
    Timers& timers() { return t; }
    void on_events(uint8_t bits) { seen.push_back("ev" + std::to_string(bits)); }
    void on_timer(uint8_t id) {
        seen.push_back("t" + std::to_string(id) + "@" + std::to_string(B::Clock::now()));
        if (id == 0) t.arm_at(0, t.deadline(0) + 100);  // periodic
    }
};

// Timers that re-arm each other, in ties and out of order, and events that arm and cancel.
struct BusyApp {
    using Timers = core::SoftTimers<4>;
    Timers t;
    std::vector<std::string> seen;
    uint32_t step = 0;
    Timers& timers() { return t; }
    void on_events(uint8_t bits) {
        seen.push_back("ev" + std::to_string(bits) + "@" + std::to_string(B::Clock::now()));
        if (bits & hal::kEventRadio) t.arm_at(uint8_t(step % 4), B::Clock::now() + step % 7);
        else t.cancel(uint8_t(step % 4));
    }
    void on_timer(uint8_t id) {
        seen.push_back("t" + std::to_string(id) + "@" + std::to_string(B::Clock::now()));
        ++step;
        t.arm_at(id, t.deadline(id) + 3 + (step * 7 + id) % 11);
        if (step % 5 == 0) t.arm_at(uint8_t((id + 1) % 4), B::Clock::now() + step % 3);
    }
};

// The tickless loop as run_forever has it, to `end`: sleep to the alarm or to an event at
// each of `events` (tick, bits), then dispatch; with the first timer kept between dispatches
// or a fresh pass each time.
std::vector<std::string> run_loop(Device& d, BusyApp& app, bool keep_first, uint32_t end,
                                  const std::vector<std::pair<uint32_t, uint8_t>>& events) {
    uint8_t first = Loop::kNotKnown;
    size_t e = 0;
    while (B::Clock::now() < end) {
        uint32_t next;
        if (keep_first) Loop::dispatch(app, next, first);
        else Loop::dispatch(app, next);
        const uint32_t wake = d.alarm_armed() ? d.alarm_at() : end;
        if (e < events.size() && events[e].first <= wake) {
            d.advance_to(std::max<uint64_t>(events[e].first, B::Clock::now()));
            d.raise(events[e++].second);
        } else {
            B::Power::idle();
        }
    }
    return app.seen;
}
}  // namespace

TEST(SoftTimers, EarliestAndExpiryOrder) {
    core::SoftTimers<4> t;
    uint32_t d;
    EXPECT_FALSE(t.earliest(0, d));
    t.arm_at(2, 50);
    t.arm_at(1, 30);
    ASSERT_TRUE(t.earliest(0, d));
    EXPECT_EQ(d, 30u);
    EXPECT_EQ(t.pop_expired(29), t.kNone);
    t.arm_at(3, 30);
    EXPECT_EQ(t.pop_expired(60), 1);  // most overdue first, lowest id on ties
    EXPECT_EQ(t.pop_expired(60), 3);
    EXPECT_EQ(t.pop_expired(60), 2);
    EXPECT_EQ(t.pop_expired(60), t.kNone);
}

TEST(SoftTimers, DeadlinesAcrossTheWrap) {
    core::SoftTimers<2> t;
    t.arm_at(0, 0x00000010u);
    t.arm_at(1, 0xFFFFFFF0u);
    uint32_t d;
    ASSERT_TRUE(t.earliest(0xFFFFFF00u, d));
    EXPECT_EQ(d, 0xFFFFFFF0u);  // before the wrap comes first
    EXPECT_EQ(t.pop_expired(0xFFFFFFF8u), 1);
    EXPECT_EQ(t.pop_expired(0xFFFFFFF8u), t.kNone);
    EXPECT_EQ(t.pop_expired(0x20u), 0);
}

TEST(SoftTimers, FirstDueIsTheNextToRunOrToSleepTo) {
    core::SoftTimers<4> t;
    int32_t late = 7;
    EXPECT_EQ(t.first_due(0, late), t.kNone);
    t.arm_at(2, 50);
    t.arm_at(3, 30);
    t.arm_at(1, 30);
    EXPECT_EQ(t.first_due(20, late), 1);   // earliest deadline, lowest id on ties
    EXPECT_EQ(late, -10);                  // not yet due: sleep to it
    EXPECT_EQ(t.first_due(45, late), 1);
    EXPECT_EQ(late, 15);
    t.cancel(1);
    EXPECT_EQ(t.first_due(45, late), 3);
    t.arm_at(0, 0xFFFFFFF0u);              // before the wrap: due first
    EXPECT_EQ(t.first_due(0xFFFFFFE0u, late), 0);
    EXPECT_EQ(late, -16);
}

TEST(EventLoop, DispatchesEventsThenTimersAndProgramsTheAlarm) {
    Device d;
    Device::Scope s(d);
    RecordingApp app;
    app.t.arm_at(0, 100);
    app.t.arm_at(1, 250);
    d.raise(hal::kEventUartRx | hal::kEventAlarm);
    EXPECT_EQ(Loop::dispatch(app), 1);
    EXPECT_EQ(app.seen, (std::vector<std::string>{"ev2"}));  // the alarm bit is the loop's, not the app's
    ASSERT_TRUE(d.alarm_armed());
    EXPECT_EQ(d.alarm_at(), 100u);

    // Tickless: run the loop as main() does, sleeping to each deadline.
    for (int i = 0; i < 4; ++i) {
        B::Power::idle();
        Loop::dispatch(app);
    }
    EXPECT_EQ(app.seen, (std::vector<std::string>{"ev2", "t0@100", "t0@200", "t1@250", "t0@300"}));
    EXPECT_EQ(d.alarm_at(), 400u);
}

TEST(EventLoop, NoTimersMeansNoAlarm) {
    Device d;
    Device::Scope s(d);
    RecordingApp app;
    d.set_alarm(5);
    Loop::dispatch(app);
    EXPECT_FALSE(d.alarm_armed());
}

// dispatch(app, next, first), as run_forever calls it, runs what a fresh pass at each wake-up
// runs, in the same order at the same times.
TEST(EventLoop, TheFirstTimerKeptBetweenDispatchesRunsWhatAFreshPassRuns) {
    std::vector<std::pair<uint32_t, uint8_t>> events;
    for (uint32_t k = 1; k < 400; ++k) events.emplace_back(k * 37 + k % 5, k % 3 ? hal::kEventRadio : hal::kEventUartRx);
    std::vector<std::string> runs[2];
    for (int keep = 0; keep < 2; ++keep) {
        Device d;
        Device::Scope s(d);
        BusyApp app;
        app.t.arm_at(0, 5);
        app.t.arm_at(1, 5);
        app.t.arm_at(3, 2);
        runs[keep] = run_loop(d, app, keep == 1, 15000, events);
    }
    EXPECT_GT(runs[0].size(), 1500u);
    EXPECT_EQ(runs[1], runs[0]);
}

TEST(EventLoop, SeveralOverdueTimersRunInOnePass) {
    Device d;
    Device::Scope s(d);
    RecordingApp app;
    app.t.arm_at(2, 10);
    app.t.arm_at(3, 20);
    d.advance_to(50);
    EXPECT_EQ(Loop::dispatch(app), 2);
    EXPECT_EQ(app.seen, (std::vector<std::string>{"t2@50", "t3@50"}));
}
