#!/usr/bin/env python3
"""The simulated fleet at scale: simulated seconds per wall second against the robot count, from
10 to 1,000 native robots (the firmware built for the host HAL) and 10 to 100 simavr robots, in
alleys of 5 E vs 5 W side by side (alley-sim --alleys N: one process, one timeline, one radio
medium; alleys 1 km apart on channels 11-26 in turn), at STATE, ideal radio, a fixed stretch of
simulated time from power-on while every alley is still playing (default 100 s: boot, the slot
clock and some 23 slots of play; the first 10 s are mostly boot and run about twice as fast, so a
short stretch overstates the speed of a fleet at play). Prints one row per robot count,
the goals (1,000 native robots >= 20x real time, 100 simavr robots >= 10x: met / NOT met) and, with
--plot, draws the growth curve. --core N pins every run to one core (taskset -c N).
Usage: scale_bench.py BUILD_DIR [--duration S] [--core N] [--plot PNG]"""
import argparse
import atexit
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "common"))
import robots_bench  # noqa: E402  (the 5 vs 5 scenario and one alley-sim run)
import version  # noqa: E402  (tools/version.py: --version)

NATIVE_ROBOTS = (10, 30, 100, 300, 1000)
SIMAVR_ROBOTS = (10, 30, 100)
GOALS = {"native": (1000, 20.0), "simavr": (100, 10.0)}   # runner: (robots, simulated s per wall s)


def measure(sim, scenario, duration, runners):
    """{runner: [(robots, nodes, speed, cpu speed)]} for the robot counts of each runner."""
    rows = {}
    for runner, counts in runners:
        rows[runner] = []
        for robots in counts:
            nodes, simulated, wall, speed, _ = robots_bench.run(sim, scenario, robots // 10, runner == "native",
                                                                duration)
            rows[runner].append((robots, nodes, speed, wall))
            print(f"{runner:<7} {robots:>6} {nodes:>6} {speed:>10.1f}x {wall:>9.2f}", flush=True)
    return rows


def goal_lines(rows):
    out = []
    for runner, (robots, goal) in GOALS.items():
        got = [s for r, _, s, _ in rows.get(runner, []) if r == robots]
        if not got:
            continue
        out.append(f"goal: {robots} {runner} robots >= {goal:.0f}x real time: "
                   f"{'met' if got[0] >= goal else 'NOT met'} ({got[0]:.1f}x)")
    return out


def plot(rows, path, title):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "common"))
    import figure_style  # noqa: E402
    plt = figure_style.use()
    fig, ax = plt.subplots(figsize=figure_style.figsize(1))
    for k, (runner, pts) in enumerate(rows.items()):
        colour = figure_style.SERIES[k % len(figure_style.SERIES)]
        ax.plot([p[0] for p in pts], [p[2] for p in pts], marker="o", color=colour, label=runner)
        robots, goal = GOALS[runner]
        ax.plot([robots], [goal], marker="_", markersize=18, color=colour, linestyle="none")
        ax.annotate(f"goal {goal:.0f}x", (robots, goal), textcoords="offset points", xytext=(6, -4), color=colour,
                    fontsize=figure_style.FONT["small"])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("robots (alleys of 5 vs 5 side by side)")
    ax.set_ylabel("simulated s per wall s")
    ax.set_title(title)
    ax.grid(True, which="major")
    ax.legend()
    figure_style.save(fig, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--duration", type=float, default=100.0, help="simulated seconds per run (default 100)")
    ap.add_argument("--core", type=int, help="pin every run to this core (taskset -c N)")
    ap.add_argument("--plot", help="draw the growth curve into this PNG")
    ap.add_argument("--native-only", action="store_true", help="the native rows alone")
    version.add_argument(ap, "alley bench scale")
    a = ap.parse_args()
    if a.duration <= 0:
        ap.error(f"--duration {a.duration}: must be above 0 (try --duration 100)")
    if a.core is not None:
        try:
            os.sched_setaffinity(0, {a.core})   # inherited by every alley-sim run
        except (OSError, ValueError) as e:
            ap.error(f"--core {a.core}: {e} (cores here: {sorted(os.sched_getaffinity(0))})")
    sim = os.path.join(a.build, "host-sim", "alley-sim")
    if not os.access(sim, os.X_OK):
        print(f"scale bench: {sim} is not built (./alley build)", file=sys.stderr)
        return 1
    tmp = tempfile.mkdtemp(prefix="alley-scale-bench-")
    atexit.register(shutil.rmtree, tmp, True)   # the scenario written here, gone at exit
    scenario = os.path.join(tmp, "5v5.toml")
    with open(scenario, "w") as f:
        f.write(robots_bench.five_v_five())
    pinned = f"pinned to core {a.core}" if a.core is not None else "not pinned"
    print(f"== the fleet at scale: alleys of 5 E vs 5 W (STATE, ideal radio), {a.duration:g} simulated s "
          f"from power-on per run, {pinned}")
    print(f"{'runner':<7} {'robots':>6} {'nodes':>6} {'speed':>11} {'wall s':>9}")
    runners = [("native", NATIVE_ROBOTS)] + ([] if a.native_only else [("simavr", SIMAVR_ROBOTS)])
    rows = measure(sim, scenario, a.duration, runners)
    for line in goal_lines(rows):
        print(line)
    if a.plot:
        plot(rows, a.plot, f"alley-sim at scale ({a.duration:g} simulated s, {pinned})")
        print(f"wrote {a.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
