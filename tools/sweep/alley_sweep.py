#!/usr/bin/env python3
"""alley sweep: one scenario over seeds, information levels and parameter grids, one alley-sim
run per job, merged into one table.

  ./alley sweep --scenario scenarios/1v1.toml --seeds 1-20 --levels NOCOMM,STATE --set game.k=2,5,10
      plans the jobs (the product of seeds x runs x levels x every --set list), runs them on
      this machine's cores (-j, default: all) with progress, then merges.
  ./alley sweep ... --emit-jobs | parallel --bar --sshlogin 8/host1,8/host2,:
      plans the same jobs and prints one shell command line per job instead of running them,
      for GNU parallel to spread over the cores of several machines (every host needs this
      checkout and build at the same path, and the output directory shared, e.g. over NFS;
      see docs/sweep.md for a set-up without a shared directory).
  ./alley sweep --merge DIR
      merges the finished jobs of DIR (after parallel, or to look at a sweep still running).

A job is `alley-sim --scenario FILE --seed S --run R [--level L] [--set KEY=VALUE ...] -q --out
DIR/runs/JOB`; its results are that run's summary.json and trace.csv. The plan is DIR/jobs.csv.
The merge writes DIR/results.csv (one row per job) and DIR/summary.csv (one row per level and
parameter combination: runs, runs with every robot escaped, mean elapsed time per robot with a
95% confidence interval over the runs, makespan, collisions, slots, simulated and wall time),
and prints the summary."""
import argparse
import concurrent.futures
import csv
import itertools
import json
import math
import os
import shlex
import subprocess
import sys
import time

LEVELS = ["RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"]
PLAN = "jobs.csv"
# alley-sim's exit code when a robot did not escape (time limit or slot cap): a result of the
# sweep (results.csv's all_escaped = 0), not a failed job.
NOT_FINISHED = 3

# Two-sided 95% Student t quantiles by degrees of freedom (beyond 30: interpolated to 1.96).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093,
       20: 2.086, 21: 2.080, 22: 2.074, 23: 2.069, 24: 2.064, 25: 2.060, 26: 2.056, 27: 2.052, 28: 2.048,
       29: 2.045, 30: 2.042, 40: 2.021, 60: 2.000, 120: 1.980}


def t95(df):
    if df in T95:
        return T95[df]
    keys = sorted(T95)
    if df > keys[-1]:
        return 1.960 + (T95[120] - 1.960) * 120 / df
    lo = max(k for k in keys if k < df)
    hi = min(k for k in keys if k > df)
    return T95[lo] + (T95[hi] - T95[lo]) * (df - lo) / (hi - lo)


def mean_ci(values):
    """Mean and the half width of its 95% confidence interval (Student t over the runs)."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    m = sum(values) / n
    if n == 1:
        return m, float("nan")
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, t95(n - 1) * sd / math.sqrt(n)


def int_list(text, what):
    """'1-5,8,10-11' -> [1, 2, 3, 4, 5, 8, 10, 11]"""
    out = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                a, b = part.split("-", 1)
                a, b = int(a), int(b)
                if b < a:
                    raise ValueError
                out += list(range(a, b + 1))
            else:
                out.append(int(part))
        except ValueError:
            raise SystemExit(f"alley sweep: {what}: '{part}' is not a number or a range A-B")
    if any(v < 0 for v in out):
        raise SystemExit(f"alley sweep: {what}: negative values")
    return out


def plan(a):
    if not os.path.isfile(a.scenario):
        raise SystemExit(f"alley sweep: {a.scenario}: no such scenario file")
    levels = [l.strip() for l in a.levels.split(",")] if a.levels else [""]
    for l in levels:
        if l and l not in LEVELS:
            raise SystemExit(f"alley sweep: --levels: '{l}' is not one of {', '.join(LEVELS)}")
    grid = []   # [(key, [values])]
    for s in a.set or []:
        if "=" not in s or s.startswith("="):
            raise SystemExit(f"alley sweep: --set {s}: expected KEY=V1,V2,...")
        k, v = s.split("=", 1)
        grid.append((k, [x for x in v.split(",") if x != ""]))
    seeds = int_list(a.seeds, "--seeds")
    runs = int_list(a.runs, "--runs")
    jobs = []
    for combo in itertools.product(*[[(k, v) for v in vals] for k, vals in grid]):
        for level in levels:
            for seed in seeds:
                for run in runs:
                    jobs.append({"job": f"j{len(jobs) + 1:05d}", "level": level or "scenario", "seed": seed,
                                 "run": run, "params": " ".join(f"{k}={v}" for k, v in combo)})
    return jobs


def command(a, out, job):
    cmd = [os.path.abspath(a.sim), "--scenario", os.path.abspath(a.scenario), "--seed", str(job["seed"]),
           "--run", str(job["run"])]
    if job["level"] != "scenario":
        cmd += ["--level", job["level"]]
    for p in job["params"].split():
        cmd += ["--set", p]
    if a.native:
        cmd.append("--native")
    run_dir = os.path.join(os.path.abspath(out), "runs", job["job"])
    cmd += ["-q", "--out", run_dir]
    return cmd, run_dir


def write_plan(a, out, jobs):
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    with open(os.path.join(out, PLAN), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["job", "level", "seed", "run", "params", "command"])
        w.writeheader()
        for j in jobs:
            cmd, run_dir = command(a, out, j)
            w.writerow(dict(j, command=shell_line(cmd, run_dir)))


def shell_line(cmd, run_dir):
    # The per-robot table and any error go next to the run directory; exit 3 (a robot did not
    # escape) is a result, so GNU parallel does not count it as a failed job.
    return (" ".join(shlex.quote(c) for c in cmd) + f" > {shlex.quote(run_dir + '.txt')} 2>&1"
            f" || test $? -eq {NOT_FINISHED}")


def run_local(a, out, jobs):
    todo = []
    for j in jobs:
        cmd, run_dir = command(a, out, j)
        if a.resume and os.path.exists(os.path.join(run_dir, "summary.json")):
            continue
        todo.append((j, cmd, run_dir))
    n, done, failed, stuck = len(todo), 0, 0, 0
    tty = sys.stderr.isatty()
    t0 = time.time()
    sim_s = 0.0

    def one(item):
        j, cmd, run_dir = item
        with open(run_dir + ".txt", "w") as log:
            r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
        return j, r.returncode, run_dir

    if n < len(jobs):
        print(f"alley sweep: {len(jobs) - n} of {len(jobs)} jobs already done (--resume)", file=sys.stderr)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for j, rc, run_dir in _as_done(pool, one, todo):
            done += 1
            if rc not in (0, NOT_FINISHED):
                failed += 1
                print(f"\nalley sweep: job {j['job']} failed ({rc}): see {run_dir}.txt", file=sys.stderr)
            else:
                stuck += rc == NOT_FINISHED
                try:
                    with open(os.path.join(run_dir, "summary.json")) as f:
                        sim_s += json.load(f)["simulated_s"]
                except (OSError, ValueError, KeyError):
                    pass
            wall = time.time() - t0
            eta = wall / done * (n - done)
            line = (f"alley sweep: {done}/{n} jobs, {failed} failed, {stuck} not finished, {wall:.0f} s, ETA {eta:.0f} s, "
                    f"{sim_s / wall if wall > 0 else 0:.0f} simulated s per wall s ({a.jobs} at a time)")
            if tty:
                print(f"\r{line}   ", end="", file=sys.stderr, flush=True)
            elif done == n or done % max(1, n // 10) == 0:
                print(line, file=sys.stderr, flush=True)
    if n and tty:
        print(file=sys.stderr)
    wall = time.time() - t0
    return failed, wall, sim_s, n


def _as_done(pool, fn, items):
    futures = [pool.submit(fn, it) for it in items]
    for f in concurrent.futures.as_completed(futures):
        yield f.result()


def per_robot_elapsed(trace_path):
    """robot id -> t_e of its last row of trace.csv (its escape time once escaped)."""
    last = {}
    with open(trace_path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("slot,"):
                continue
            p = line.strip().split(",")
            if len(p) == 7:
                last[int(p[1])] = int(p[6])
    return last


def merge(out, quiet=False):
    path = os.path.join(out, PLAN)
    if not os.path.isfile(path):
        raise SystemExit(f"alley sweep: {out}: no {PLAN} (not a sweep directory)")
    with open(path, newline="") as f:
        jobs = list(csv.DictReader(f))
    rows, missing = [], []
    for j in jobs:
        run_dir = os.path.join(out, "runs", j["job"])
        try:
            with open(os.path.join(run_dir, "summary.json")) as f:
                s = json.load(f)
            te = per_robot_elapsed(os.path.join(run_dir, "trace.csv"))
        except (OSError, ValueError) as e:
            missing.append(j["job"])
            continue
        robots = s.get("robots", [])
        elapsed = list(te.values()) if te else [r["elapsed"] for r in robots]
        rows.append({"job": j["job"], "level": j["level"], "params": j["params"], "seed": j["seed"], "run": j["run"],
                     "all_escaped": int(bool(s["all_escaped"])), "robots": len(robots),
                     "mean_elapsed": sum(elapsed) / len(elapsed) if elapsed else float("nan"),
                     "makespan": max(elapsed) if elapsed else float("nan"),
                     "collisions": sum(r["collisions"] for r in robots), "slots": s["slots"],
                     "simulated_s": s["simulated_s"], "wall_s": s["wall_s"],
                     "position_mismatches": s.get("position_mismatches", 0)})
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        fields = ["job", "level", "params", "seed", "run", "all_escaped", "robots", "mean_elapsed", "makespan",
                  "collisions", "slots", "simulated_s", "wall_s", "position_mismatches"]
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    groups = {}   # in the plan's order: parameter combinations, then levels
    for r in rows:
        groups.setdefault((r["params"], r["level"]), []).append(r)
    summary = []
    for (params, level), rs in groups.items():
        me, me_ci = mean_ci([r["mean_elapsed"] for r in rs])
        ms, ms_ci = mean_ci([r["makespan"] for r in rs])
        co, co_ci = mean_ci([r["collisions"] for r in rs])
        sl, _ = mean_ci([r["slots"] for r in rs])
        summary.append({"params": params, "level": level, "runs": len(rs),
                        "all_escaped": sum(r["all_escaped"] for r in rs),
                        "mean_elapsed": me, "mean_elapsed_ci95": me_ci, "makespan": ms, "makespan_ci95": ms_ci,
                        "collisions": co, "collisions_ci95": co_ci, "slots": sl,
                        "simulated_s": sum(r["simulated_s"] for r in rs), "wall_s": sum(r["wall_s"] for r in rs)})
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(summary[0].keys()) if summary else ["params", "level"])
        w.writeheader()
        for s in summary:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in s.items()})
    if not quiet:
        print(f"sweep {out}: {len(rows)} of {len(jobs)} jobs merged"
              + (f", {len(missing)} without results ({', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''})"
                 if missing else ""))
        pw = max([len("params")] + [len(s["params"]) for s in summary])
        print(f"{'params':<{pw}}  {'level':<9} {'runs':>4} {'escaped':>7}  {'mean elapsed (95% CI)':>24}  "
              f"{'makespan':>8}  {'collisions':>10}  {'slots':>6}")
        for s in summary:
            ci = "" if math.isnan(s["mean_elapsed_ci95"]) else f" +- {s['mean_elapsed_ci95']:.2f}"
            print(f"{s['params'] or '-':<{pw}}  {s['level']:<9} {s['runs']:>4} {s['all_escaped']:>7}  "
                  f"{s['mean_elapsed']:>14.2f}{ci:<10}  {s['makespan']:>8.1f}  {s['collisions']:>10.2f}  "
                  f"{s['slots']:>6.1f}")
        print(f"tables: {os.path.join(out, 'summary.csv')}, {os.path.join(out, 'results.csv')}")
    return len(missing)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", help="alley-sim binary (./alley sweep passes it)")
    ap.add_argument("--scenario", help="scenario TOML")
    ap.add_argument("--seeds", default="1-10", help="seeds: 1-20 or 1,4,9 (default 1-10)")
    ap.add_argument("--runs", default="0", help="the model's run indices per seed (default 0)")
    ap.add_argument("--levels", help="RANDOM,RANDOM-C,NOCOMM,TYPES,STATE (default: as the scenario says)")
    ap.add_argument("--set", action="append", metavar="KEY=V1,V2",
                    help="a scenario key and its values (repeatable: the grid is their product), e.g. game.k=2,5,10")
    ap.add_argument("--native", action="store_true", help="every node native (the host build of the firmware)")
    ap.add_argument("-o", "--out", help="sweep directory (default runs/sweep-TIME)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="jobs at a time (default: cores)")
    ap.add_argument("--resume", action="store_true", help="skip jobs whose summary.json exists")
    ap.add_argument("--emit-jobs", action="store_true", help="write the plan, print one command per job, run none")
    ap.add_argument("--merge", metavar="DIR", help="merge the finished jobs of a sweep directory")
    a = ap.parse_args()
    if a.merge:
        return 1 if merge(a.merge) else 0
    if not a.sim or not a.scenario:
        ap.error("--sim and --scenario are needed (or --merge DIR)")
    if not os.access(a.sim, os.X_OK):
        raise SystemExit(f"alley sweep: {a.sim}: not an executable (build first: ./alley build)")
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    out = a.out or os.path.join("runs", time.strftime("sweep-%Y%m%d-%H%M%S"))
    jobs = plan(a)
    write_plan(a, out, jobs)
    if a.emit_jobs:
        for j in jobs:
            cmd, run_dir = command(a, out, j)
            print(shell_line(cmd, run_dir))
        print(f"alley sweep: {len(jobs)} jobs planned in {out}/{PLAN}; merge with: ./alley sweep --merge {out}",
              file=sys.stderr)
        return 0
    print(f"alley sweep: {len(jobs)} jobs into {out}, {a.jobs} at a time", file=sys.stderr)
    failed, wall, sim_s, ran = run_local(a, out, jobs)
    missing = merge(out)
    if wall > 0 and sim_s > 0:
        print(f"throughput: {sim_s:.0f} simulated s in {wall:.1f} wall s = {sim_s / wall:.1f} simulated s per wall s, "
              f"{ran / wall * 60:.1f} jobs per minute, {a.jobs} jobs at a time")
    return 1 if failed or missing else 0


if __name__ == "__main__":
    sys.exit(main())
