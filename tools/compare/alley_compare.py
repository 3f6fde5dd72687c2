#!/usr/bin/env python3
"""alley compare: the real firmware under simavr (alley-sim --scenario) against the game model
(alley-model --trace), slot by slot, for the same configuration and seed, at every level.

Each case runs alley-sim on a scenario with an ideal radio and noise-free sensors, writes its
trace.csv (the model runner's format, docs/trace-format.md), runs alley-model --trace with the
same L, k, D, tau, w, group sizes, seed and run, and compares the two files row by row. The cases
run -j N at a time (default: the machine's cores) with an N/M progress line and ETA on stderr
(--quiet: none); prints one line per case, in case order, and the first differing row; exits 1
if any case differs.

With --matrix: the shapes 1v1..5v5 and 2v1..5v1, every level, seeds 1-10, under simavr and
native (matrix.py), with a table per shape and runner and the share of byte-identical traces.

With --stat (one scenario, with sensor noise and/or radio loss): the firmware's mean elapsed time
over many seeds against the model's confidence interval, per level (alley_stat.py)."""
import argparse
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import alley_stat  # noqa: E402
import matrix  # noqa: E402
from progress import Progress  # noqa: E402
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

LEVELS = ["RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"]
# RANDOM is left out of --stat by default: its runs last ~750 slots (50 min simulated) each.
STAT_LEVELS = ["RANDOM-C", "NOCOMM", "TYPES", "STATE"]


def scenario_params(path, cap=0):
    """The scenario's game and fleet; cap (if not 0) replaces its slot cap: the firmware's run
    time (4 s a slot) and the model's slot cap, both."""
    import tomllib
    with open(path, "rb") as f:
        s = tomllib.load(f)
    L = s.get("alley", {}).get("cells", 20)
    g = s.get("game", {})
    robots = s.get("robot", [])
    east = sum(1 for r in robots if r.get("group") == "E")
    return dict(L=L, k=g.get("k", 10), D=g.get("D", 2), tau=g.get("tau", 3 * L), w=g.get("w", 2 * L),
                east=east, west=len(robots) - east, ids=alley_stat.model_ids(robots), seed=s.get("seed", 1),
                cap=cap or s.get("slot_cap", 2000),
                ideal=s.get("radio", {}).get("ideal", True), noise=s.get("sensors", {}).get("ir_noise_mv", 0),
                extra_loss=s.get("radio", {}).get("extra_loss", 0))


def run_case(a, scenario, level, seed, work, runner="simavr"):
    p = scenario_params(scenario, a.cap)
    out = os.path.join(work, f"{os.path.basename(scenario)[:-5]}-{level}-s{seed}" + ("-native" if runner == "native" else ""))
    sim = [a.sim, "--scenario", scenario, "--level", level, "--seed", str(seed), "--run", str(a.run), "-q",
           "--out", out, "--duration", str(4 * (p["cap"] + 4))] + (["--native"] if runner == "native" else [])
    r = subprocess.run(sim, capture_output=True, text=True)
    # Exit 3: a robot did not escape by the slot cap; the model caps its run there too, so the
    # traces are still compared (a run that ends early would differ from the model's).
    if r.returncode not in (0, 3):
        return False, f"alley-sim failed ({r.returncode}): {r.stderr.strip()[-400:]}", None
    model_trace = os.path.join(out, "model-trace.csv")
    m = [a.model, *alley_stat.model_args(p), "-s", str(seed), "--cap", str(p["cap"]), "-p", level.lower(),
         "--trace", model_trace, "--trace-run", str(a.run)]
    r2 = subprocess.run(m, capture_output=True, text=True)
    if r2.returncode != 0:
        return False, f"alley-model failed: {r2.stderr.strip()}", None
    fw = open(os.path.join(out, "trace.csv")).read().splitlines()
    mo = open(model_trace).read().splitlines()
    if a.cap:   # the first cap slots of each (the firmware runs on for the slot clock's last slots)
        fw, mo = ([re.sub(r" cap=\d+", "", l) if j == 0 else l
                   for j, l in enumerate(t) if j < 2 or int(l.split(",")[0]) <= a.cap] for t in (fw, mo))
    slots = max((int(l.split(",")[0]) for l in mo[2:]), default=0)

    def elapsed(lines):   # t_e of each robot's last row (its escape time once escaped), in trace order
        last = {}
        for l in lines[2:]:
            f = l.split(",")
            last[int(f[1])] = int(f[6])
        return " ".join(f"{r}:{t}" for r, t in last.items())
    times = f"elapsed per robot: firmware {elapsed(fw)} / model {elapsed(mo)}"
    for i in range(max(len(fw), len(mo))):
        lf = fw[i] if i < len(fw) else "(end)"
        lm = mo[i] if i < len(mo) else "(end)"
        if lf != lm:
            return False, f"differs at line {i + 1}: firmware '{lf}' model '{lm}'; {times} ({out})", slots
    return True, f"{slots} slots identical; {times}", slots


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True, help="alley-sim binary")
    ap.add_argument("--model", required=True, help="alley-model binary")
    ap.add_argument("--scenario", action="append", help="scenario TOML (repeatable)")
    ap.add_argument("--levels", help=f"comma list (default {','.join(LEVELS)}; with --stat {','.join(STAT_LEVELS)})")
    ap.add_argument("--seeds", default=None, help="seeds: 1,2,3 or a range 1-30 (default 1,2,3; with --stat 1-30)")
    ap.add_argument("--run", type=int, default=0)
    ap.add_argument("--work", help="keep the runs in this directory (default: a temporary one)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                    help="cases (with --stat: simulations) at a time (default: the machine's cores)")
    ap.add_argument("--quiet", action="store_true", help="no progress line on stderr")
    mx = ap.add_argument_group("--matrix: group shapes x levels x seeds x runners")
    mx.add_argument("--matrix", action="store_true",
                    help="every shape (1v1..5v5, 2v1..5v1), level and seed (default 1-10), simavr and native")
    mx.add_argument("--shapes", help=f"comma list of EvW shapes (default {','.join(matrix.SHAPES)})")
    mx.add_argument("--runners", help="simavr,native (default: both with --matrix, simavr with --scenario)")
    st = ap.add_argument_group("--stat: noise and loss against the model's confidence intervals")
    st.add_argument("--stat", action="store_true", help="firmware means over the seeds against the model's CI")
    st.add_argument("--model-runs", type=int, default=10000, help="the model's Monte Carlo runs per level")
    st.add_argument("--model-seed", type=int, default=20260101, help="the model's base seed")
    ap.add_argument("--cap", type=int, default=0,
                    help="compare the first CAP slots: the slot cap for both the firmware (run time 4 s a slot) "
                         "and the model (default: the scenario's)")
    st.add_argument("--report-only", action="store_true",
                    help="make the report again from the runs already in --work (no simulation)")
    version.add_argument(ap, "alley compare")
    a = ap.parse_args()
    if not a.scenario and not a.matrix:
        if a.stat:
            ap.error("--stat takes one --scenario")
        # The default cases: one against one, the test-bed and three against three.
        scenarios = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scenarios")
        a.scenario = [os.path.normpath(os.path.join(scenarios, f)) for f in ("1v1.toml", "testbed-3.toml", "3v3.toml")]
    if a.matrix and (a.scenario or a.stat):
        ap.error("--matrix makes its own scenarios: give no --scenario or --stat with it")
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    if a.cap < 0:
        ap.error("--cap must be a slot count (0: the scenario's cap)")
    a.work_given = bool(a.work)
    work = a.work or tempfile.mkdtemp(prefix="alley-compare-")
    os.makedirs(work, exist_ok=True)
    try:
        seeds = alley_stat.parse_seeds(a.seeds or ("1-30" if a.stat else "1-10" if a.matrix else "1,2,3"))
    except ValueError as e:
        ap.error(f"--seeds: {e}")
    if a.stat:
        if len(a.scenario) != 1:
            ap.error("--stat takes one --scenario")
        a.scenario = a.scenario[0]
        a.levels = a.levels or ",".join(STAT_LEVELS)
        a.seeds = ",".join(map(str, seeds))
        a.work = work
        if a.report_only and not a.work_given:
            ap.error("--report-only needs --work DIR (the runs of an earlier --stat)")
        for lv in a.levels.split(","):
            if lv.strip().upper() not in LEVELS:
                ap.error(f"--levels: unknown level '{lv}' (one of {', '.join(LEVELS)})")
        try:
            return alley_stat.run_stat(a, scenario_params)
        except (RuntimeError, OSError, ValueError, KeyError) as e:
            print(f"alley compare --stat: {e}", file=sys.stderr)
            return 1
    a.levels = a.levels or ",".join(LEVELS)
    for lv in a.levels.split(","):
        if lv not in LEVELS:
            ap.error(f"--levels: unknown level '{lv}' (one of {', '.join(LEVELS)})")
    for r in (a.runners or "").split(","):
        if r.strip() and r.strip() not in matrix.RUNNERS:
            ap.error(f"--runners: unknown runner '{r.strip()}' (simavr, native)")
    if a.matrix:
        try:
            cases = matrix.plan(a, seeds, work)
        except ValueError as e:
            ap.error(str(e))
        return matrix_run(a, cases, work)
    return slot_by_slot(a, seeds, work)


def run_all(a, cases, work):
    """Yields (case, ok, msg) in case order, a.jobs cases at a time, with the progress line."""
    progress = Progress("alley compare", len(cases), "cases", quiet=a.quiet)

    def one(case):
        try:
            return run_case(a, *case[:3], work, *case[3:])
        finally:
            progress.step(" ".join([os.path.basename(case[0]), case[1], f"seed {case[2]}", *case[3:]]))

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for case, future in zip(cases, [pool.submit(one, c) for c in cases]):
            ok, msg, _ = future.result()
            yield case, ok, msg, progress
    progress.finish()


def matrix_run(a, cases, work):
    results = []
    for case, ok, msg, progress in run_all(a, cases, work):
        scen, level, seed, runner = case
        progress.print(f"{os.path.basename(scen)[:-5]:5} {runner:6} {level:9} seed {seed:>3}: "
                       f"{'MATCH' if ok else 'DIFFERS'}  {msg}")
        results.append((case, ok, msg))
    for line in matrix.report(results):
        print(line)
    print(f"(runs in {work})")
    return 0 if all(ok for _c, ok, _m in results) else 1


def slot_by_slot(a, seeds, work):
    """Every (scenario, level, seed) case, a.jobs at a time, its line printed in case order."""
    plan = []   # a scenario that does not apply (its line), or a case
    runners = [r.strip() for r in (a.runners or "simavr").split(",") if r.strip()]
    for scen in a.scenario:
        p = scenario_params(scen)
        if not p["ideal"] or p["noise"]:
            plan.append(f"{scen}: not an ideal-radio, noise-free scenario: the slot-by-slot match does not apply")
            continue
        plan += [(scen, level, int(seed), r) for level in a.levels.split(",") for seed in seeds for r in runners]
    cases = [c for c in plan if not isinstance(c, str)]
    skipped = differ = 0
    for item in plan:
        if isinstance(item, str):
            print(item)
            skipped += 1
    for (scen, level, seed, runner), ok, msg, progress in run_all(a, cases, work):
        name = os.path.basename(scen) + ("" if runner == "simavr" else f" {runner}")
        progress.print(f"{name:14} {level:9} seed {seed:>3}: {'MATCH' if ok else 'DIFFERS'}  {msg}")
        differ += 0 if ok else 1
    print(f"{len(cases) - differ}/{len(cases)} cases match the model slot by slot (runs in {work})")
    return 1 if skipped or differ else 0


if __name__ == "__main__":
    sys.exit(main())
