#!/usr/bin/env python3
"""alley sweep: one scenario over seeds, information levels and parameter grids, one alley-sim
run per job, merged into one table.

  ./alley sweep --scenario scenarios/1v1.toml --seeds 1-20 --levels NOCOMM,STATE --set game.k=2,5,10
      plans the jobs (the product of seeds x runs x levels x every --set list), checks every
      parameter combination with alley-sim --check, runs the jobs on this machine's cores (-j,
      default: all) with an N/M progress line and ETA on stderr, then merges.
  ./alley sweep --scenario scenarios/1v1.toml [--sweep FILE]
      the same grid from a TOML [sweep] table (seeds, runs, levels, "game.k" = [2, 5, 10]) in the
      scenario or in FILE (sweep_table.py): FILE's keys replace the scenario's, the flags replace
      both key by key, and a --set of another key extends the grid.
  ./alley sweep ... --emit-jobs | parallel --bar --sshlogin 8/host1,8/host2,:
      plans the same jobs and prints one shell command line per job instead of running them,
      for GNU parallel to spread over the cores of several machines (every host needs this
      checkout and build at the same path, and the output directory shared, e.g. over NFS;
      see docs/sweep.md for a set-up without a shared directory).
  ./alley sweep ... --slurm [--slurm-chunk N] [--partition P] [--time T] [--submit]
      plans the same jobs and writes a Slurm job array (DIR/sweep.sbatch, N jobs per task) and its
      merge (DIR/merge.sbatch, a job that runs once the array has ended), then prints the two
      sbatch commands or, with --submit, submits them (slurm.py).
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
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from progress import Progress  # noqa: E402
from sweep_table import OWN_KEYS, UsageError, read_sweep_table  # noqa: E402
import slurm  # noqa: E402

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
            raise UsageError(f"{what}: '{part}' is not a number or a range A-B (e.g. 1-20 or 1,4,9)")
    if any(v < 0 for v in out):
        raise UsageError(f"{what}: negative values")
    return out


def flag_spec(a):
    """The grid the flags give (only what they give): --seeds, --runs, --levels, each --set."""
    spec = {"grid": []}
    for key in ("seeds", "runs"):
        if getattr(a, key) is not None:
            spec[key] = getattr(a, key)
    if a.levels is not None:
        spec["levels"] = [l.strip() for l in a.levels.split(",")]
    for s in a.set or []:
        k, _, v = s.partition("=")
        if "=" not in s or not k:
            raise UsageError(f"--set {s}: expected KEY=V1,V2,... (e.g. --set game.k=2,5,10)")
        values = v.split(",")
        if "" in values:
            raise UsageError(f"--set {s}: an empty value (expected KEY=V1,V2,..., e.g. --set game.k=2,5,10)")
        spec["grid"].append((k, values))
    return spec


def sweep_spec(a):
    """The sweep's seeds, runs, levels and grid: the scenario's [sweep] table, replaced key by key
    by --sweep FILE's, then by the flags (a --set of a key the tables do not have extends the grid)."""
    spec = {"seeds": "1-10", "runs": "0", "levels": [""], "grid": [], "from": {}}
    layers = [(a.scenario, read_sweep_table(a.scenario))]
    if a.sweep:
        layers.append((a.sweep, read_sweep_table(a.sweep)))
        if not layers[-1][1]:
            raise UsageError(f"{a.sweep}: no [sweep] table (docs/sweep.md)")
    layers.append(("flags", flag_spec(a)))
    for source, layer in layers:
        for key in OWN_KEYS:
            if key in layer:
                spec[key] = layer[key]
                spec["from"][key] = source
        grid = dict(spec["grid"])   # a key given again keeps its place in the grid
        grid.update(layer.get("grid", []))
        spec["grid"] = list(grid.items())
    return spec


def plan(a):
    if not os.path.isfile(a.scenario):
        raise UsageError(f"{a.scenario}: no such scenario file")
    spec = sweep_spec(a)

    def where(key):   # for a message: the flag (or its default), or the [sweep] table's file
        source = spec["from"].get(key, "flags")
        return f"--{key}" if source == "flags" else f"{source}: sweep.{key}"
    levels = spec["levels"]
    for l in levels:
        if l and l not in LEVELS:
            raise UsageError(f"{where('levels')}: '{l}' is not one of {', '.join(LEVELS)}")
    seeds = int_list(spec["seeds"], where("seeds"))
    runs = int_list(spec["runs"], where("runs"))
    jobs = []
    for combo in itertools.product(*[[(k, v) for v in vals] for k, vals in spec["grid"]]):
        for level in levels:
            for seed in seeds:
                for run in runs:
                    jobs.append({"job": f"j{len(jobs) + 1:05d}", "level": level or "scenario", "seed": seed,
                                 "run": run, "params": " ".join(f"{k}={v}" for k, v in combo),
                                 "sets": [f"{k}={v}" for k, v in combo]})
    return jobs


def check_grid(a, jobs):
    """Every parameter combination read by alley-sim --check before any job runs: a key the
    scenario does not have or a bad value is alley-sim's own message (file, key, problem), exit 2."""
    seen = set()
    for j in jobs:
        if j["params"] in seen:
            continue
        seen.add(j["params"])
        cmd, _ = command(a, "unused", j)
        cmd = cmd[:cmd.index("-q")] + ["--check"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode == 0:
            continue
        what = f" with {j['params']}" if j["params"] else ""
        said = [l for l in r.stderr.splitlines() if l.startswith("alley-sim: ")]
        problem = said[0] if said else f"alley-sim --check exit {r.returncode}"
        problem = problem.removeprefix("alley-sim: ").removeprefix(os.path.abspath(a.scenario) + ": ")
        if r.returncode != 2:   # not the input: alley-sim could not check it
            raise SystemExit(f"alley sweep: {a.scenario}{what}: alley-sim --check failed ({r.returncode}): {problem}")
        raise UsageError(f"{a.scenario}{what}: {problem} (the scenario keys: docs/scenarios.md)")


def command(a, out, job):
    cmd = [os.path.abspath(a.sim), "--scenario", os.path.abspath(a.scenario), "--seed", str(job["seed"]),
           "--run", str(job["run"])]
    if job["level"] != "scenario":
        cmd += ["--level", job["level"]]
    for p in job["sets"]:
        cmd += ["--set", p]
    if a.native:
        cmd.append("--native")
    run_dir = os.path.join(os.path.abspath(out), "runs", job["job"])
    cmd += ["-q", "--out", run_dir]
    return cmd, run_dir


def write_plan(a, out, jobs):
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    with open(os.path.join(out, PLAN), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["job", "level", "seed", "run", "params", "command"], extrasaction="ignore")
        w.writeheader()
        for j in jobs:
            cmd, run_dir = command(a, out, j)
            w.writerow(dict(j, command=shell_line(cmd, run_dir)))


def shell_line(cmd, run_dir):
    # The per-robot table and any error go next to the run directory; exit 3 (a robot did not
    # escape) is a result, so GNU parallel does not count it as a failed job.
    return (" ".join(shlex.quote(c) for c in cmd) + f" > {shlex.quote(run_dir + '.txt')} 2>&1"
            f" || test $? -eq {NOT_FINISHED}")


def job_lines(a, out, jobs):
    """The shell command line of each job (with --resume: of each job without a summary.json)."""
    lines = []
    for j in jobs:
        cmd, run_dir = command(a, out, j)
        if not (a.resume and os.path.exists(os.path.join(run_dir, "summary.json"))):
            lines.append(shell_line(cmd, run_dir))
    return lines


def run_local(a, out, jobs):
    todo = []
    for j in jobs:
        cmd, run_dir = command(a, out, j)
        if a.resume and os.path.exists(os.path.join(run_dir, "summary.json")):
            continue
        todo.append((j, cmd, run_dir))
    n, failed, stuck = len(todo), 0, 0
    sim_s = 0.0

    def one(item):
        j, cmd, run_dir = item
        with open(run_dir + ".txt", "w") as log:
            r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
        return j, r.returncode, run_dir

    if n < len(jobs):
        print(f"alley sweep: {len(jobs) - n} of {len(jobs)} jobs already done (--resume)", file=sys.stderr)
    progress = Progress("alley sweep", n, "jobs", quiet=a.quiet)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for j, rc, run_dir in _as_done(pool, one, todo):
            if rc not in (0, NOT_FINISHED):
                failed += 1
                progress.print(f"alley sweep: job {j['job']} failed ({rc}): see {run_dir}.txt", file=sys.stderr)
            else:
                stuck += rc == NOT_FINISHED
                try:
                    with open(os.path.join(run_dir, "summary.json")) as f:
                        sim_s += json.load(f)["simulated_s"]
                except (OSError, ValueError, KeyError):
                    pass
            wall = progress.elapsed()
            progress.step(f"{failed} failed, {stuck} not finished",
                          f"{sim_s / wall if wall > 0 else 0:.0f} simulated s per wall s ({a.jobs} at a time)")
    progress.finish()
    return failed, progress.elapsed(), sim_s, n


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
        raise UsageError(f"{out}: no {PLAN} (not a sweep directory)")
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
    ap.add_argument("--sweep", metavar="FILE",
                    help="a TOML file whose [sweep] table gives the grid (replaces the scenario's [sweep] key by key)")
    ap.add_argument("--seeds", help="seeds: 1-20 or 1,4,9 (default: [sweep] seeds, else 1-10)")
    ap.add_argument("--runs", help="the model's run indices per seed (default: [sweep] runs, else 0)")
    ap.add_argument("--levels", help="RANDOM,RANDOM-C,NOCOMM,TYPES,STATE (default: [sweep] levels, else the scenario's)")
    ap.add_argument("--set", action="append", metavar="KEY=V1,V2",
                    help="a scenario key and its values (repeatable: the grid is their product), e.g. game.k=2,5,10; "
                         "replaces the [sweep] table's list of the same key, else extends the grid")
    ap.add_argument("--native", action="store_true", help="every node native (the host build of the firmware)")
    ap.add_argument("-o", "--out", help="sweep directory (default runs/sweep-TIME)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="jobs at a time (default: cores)")
    ap.add_argument("--resume", action="store_true", help="skip jobs whose summary.json exists")
    ap.add_argument("--emit-jobs", action="store_true", help="write the plan, print one command per job, run none")
    ap.add_argument("--slurm", action="store_true",
                    help="write the plan as a Slurm job array and its merge job (DIR/sweep.sbatch, DIR/merge.sbatch), run none")
    ap.add_argument("--slurm-chunk", type=int, metavar="N", help=f"jobs per array task (default {slurm.DEFAULT_CHUNK})")
    ap.add_argument("--partition", metavar="P", help="the Slurm partition (default: the cluster's)")
    ap.add_argument("--time", metavar="T", help="the Slurm time limit of each task and the merge, e.g. 30 or 2:00:00")
    ap.add_argument("--submit", action="store_true", help="with --slurm: submit both with sbatch and print the ids")
    ap.add_argument("--merge", metavar="DIR", help="merge the finished jobs of a sweep directory")
    ap.add_argument("--quiet", action="store_true", help="no progress line on stderr")
    version.add_argument(ap, "alley sweep")
    a = ap.parse_args()
    try:
        return sweep(ap, a)
    except UsageError as e:
        print(f"alley sweep: {e}", file=sys.stderr)
        return 2
    except slurm.SlurmError as e:
        print(f"alley sweep: {e}", file=sys.stderr)
        return 1


def sweep(ap, a):
    if a.merge:
        return 1 if merge(a.merge) else 0
    if not a.sim or not a.scenario:
        ap.error("--sim and --scenario are needed (or --merge DIR)")
    if not os.access(a.sim, os.X_OK):
        raise SystemExit(f"alley sweep: {a.sim}: not an executable (build first: ./alley build)")
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    out = a.out or os.path.join("runs", time.strftime("sweep-%Y%m%d-%H%M%S"))
    slurm.check_options(a, out)
    jobs = plan(a)
    check_grid(a, jobs)
    write_plan(a, out, jobs)
    if a.emit_jobs:
        for j in jobs:
            cmd, run_dir = command(a, out, j)
            print(shell_line(cmd, run_dir))
        print(f"alley sweep: {len(jobs)} jobs planned in {out}/{PLAN}; merge with: ./alley sweep --merge {out}",
              file=sys.stderr)
        return 0
    if a.slurm:
        return slurm.run(a, out, job_lines(a, out, jobs))
    print(f"alley sweep: {len(jobs)} jobs into {out}, {a.jobs} at a time", file=sys.stderr)
    failed, wall, sim_s, ran = run_local(a, out, jobs)
    missing = merge(out)
    if wall > 0 and sim_s > 0:
        print(f"throughput: {sim_s:.0f} simulated s in {wall:.1f} wall s = {sim_s / wall:.1f} simulated s per wall s, "
              f"{ran / wall * 60:.1f} jobs per minute, {a.jobs} jobs at a time")
    return 1 if failed or missing else 0


if __name__ == "__main__":
    sys.exit(main())
