#!/usr/bin/env python3
"""alley faults: the fleet under faults (./alley faults --help for the options)."""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import time
import tomllib

# (name, alley-sim --fault spec, what it does): ROBOT and BEACON are replaced by the ids.
FAULTS = [
    ("hang-40", "kind=hang,node=BEACON,at=40", "assistance node hangs at 40 s (watchdog reset)"),
    ("reset-move", "kind=reset,node=ROBOT,at=42.5", "a robot reset in the middle of a move"),
    ("beacon-off-30", "kind=power,node=BEACON,at=30", "assistance node off from 30 s on"),
    ("loss-30", "kind=loss,p=0.3", "30 % of the frames lost, every link"),
    ("gilbert", "kind=loss,model=gilbert,p_bad=0.05,p_good=0.3", "bursty channel (Gilbert-Elliott)"),
    ("crystal+200", "kind=crystal,node=ROBOT,ppm=200", "a robot's clock 200 ppm fast"),
    ("crystal-200", "kind=crystal,node=ROBOT,ppm=-200", "a robot's clock 200 ppm slow"),
    ("ir-stuck", "kind=ir,node=ROBOT,mode=stuck,mv=400,at=30", "a robot's IR ranger reads 400 mV from 30 s"),
    ("wheel-slip", "kind=wheel,node=ROBOT,mode=slip,slip=0.3,side=both,at=30", "a robot's wheels slip 30 %"),
    ("bumper-stuck", "kind=bumper,node=ROBOT,end=front,pressed=true,at=30", "a robot's front bumper pressed"),
]

DOC = """alley faults: the fleet under faults, as a matrix of faults x information levels x seeds.

  ./alley faults                       the default matrix on the test-bed, native nodes, all cores
  ./alley faults --simavr -j 2         the same under simavr (the AVR images), two runs at a time
  ./alley faults --quick --out F.md    one fault x one level x two seeds (the CI test)
  ./alley faults --faults hang-40,loss-30 --levels STATE --seeds 1-5

Each cell is one `alley-sim --scenario FILE --level L --seed S -q --out DIR --fault SPEC` run
(--native unless --simavr), and every level and seed also runs fault-free (the reference).
Exit 3 from alley-sim (the fleet did not finish) is a result; any other failure fails the
matrix (its log is kept). Progress and an ETA go to stderr. The report (--out, default
docs/faults.md) is a table per fault and level: robots escaped, mean elapsed time (slots,
collisions priced at k, over the robots that escaped), collisions, game slots lost to re-sync
(skipped or repeated slot records) and radio frames the robots sent, per run, each beside the
fault-free run's figure; and a figure of the same (FILE.svg next to the report, matplotlib).
Every number comes from the runs' summary.json (work directory: --work, default
runs/faults-TIME; results.csv there holds one row per run).

Fault specs (alley-sim --fault, key=value,...): ROBOT stands for the scenario's first robot's
id and BEACON for its assistance node's id. The default matrix:
""" + "\n".join(f"  {n:<14} {s:<57} {w}" for n, s, w in FAULTS) + """

Exit status: 0 the report is written; 1 a run failed or an output cannot be written; 2 usage."""

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import faults_report  # noqa: E402
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

LEVELS = ["RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"]
NOT_FINISHED = 3   # alley-sim: a robot did not escape (time limit or slot cap): a result


class Usage(Exception):
    pass


def int_list(text, what):
    """'1-5,8' -> [1, 2, 3, 4, 5, 8]"""
    out = []
    for part in text.split(","):
        try:
            a, _, b = part.strip().partition("-")
            lo, hi = int(a), int(b) if b else int(a)
        except ValueError:
            raise Usage(f"{what}: '{part}' is not a number or a range A-B (e.g. 1-10 or 1,4,9)") from None
        if lo < 0 or hi < lo:
            raise Usage(f"{what}: '{part}' is not a range of whole numbers >= 0")
        out += range(lo, hi + 1)
    return out


def scenario_ids(path):
    try:
        with open(path, "rb") as f:
            s = tomllib.load(f)
    except OSError as e:
        raise Usage(f"--scenario {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise Usage(f"--scenario {path}: not valid TOML ({e}); alley-sim names the line") from None
    robots = s.get("robot", [])
    if not robots or "id" not in robots[0]:
        raise Usage(f"--scenario {path}: no [[robot]] with an id")
    return robots[0]["id"], s.get("network", {}).get("beacon_id", 254)


def plan(a):
    """The faults (name, spec) and the runs: (fault name, spec or '', level, seed)."""
    if a.quick:
        a.faults, a.levels, a.seeds = a.faults or FAULTS[0][0], a.levels or "STATE", "1-2"
    known = {n: s for n, s, _ in FAULTS}
    faults = []
    for name in (a.faults.split(",") if a.faults else [n for n, _, _ in FAULTS]):
        name = name.strip()
        if name not in known:
            raise Usage(f"--faults: no fault '{name}' (one of: {', '.join(known)}; or --fault NAME=SPEC)")
        faults.append((name, known[name]))
    for f in a.fault or []:
        name, eq, spec = f.partition("=")
        if not eq or not name or "kind=" not in spec:
            raise Usage(f"--fault {f}: expected NAME=SPEC, e.g. --fault slow=kind=crystal,node=ROBOT,ppm=500")
        faults.append((name, spec))
    levels = [l.strip() for l in (a.levels or "NOCOMM,STATE").split(",")]
    for l in levels:
        if l not in LEVELS:
            raise Usage(f"--levels: '{l}' is not one of {', '.join(LEVELS)}")
    seeds = int_list(a.seeds or "1-10", "--seeds")
    robot, beacon = scenario_ids(a.scenario)
    faults = [(n, s.replace("ROBOT", str(robot)).replace("BEACON", str(beacon))) for n, s in faults]
    runs = [(name, spec, level, seed) for name, spec in [("none", "")] + faults for level in levels for seed in seeds]
    return faults, levels, seeds, runs


def command(a, work, run):
    name, spec, level, seed = run
    out = os.path.join(work, "runs", f"{name}-{level}-s{seed}")
    cmd = [a.sim, "--scenario", a.scenario, "--level", level, "--seed", str(seed), "-q", "--out", out]
    cmd += [] if a.simavr else ["--native"]
    cmd += ["--fault", spec] if spec else []
    return cmd, out


def one(a, work, run):
    cmd, out = command(a, work, run)
    with open(out + ".txt", "w") as log:
        log.write(" ".join(cmd) + "\n")
        log.flush()
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL).returncode
    return run, rc, out


def has_fault_option(sim):
    """Whether this alley-sim takes --fault (its --help lists it)."""
    r = subprocess.run([sim, "--help"], capture_output=True, text=True)
    return r.returncode == 0 and "--fault" in r.stdout


def run_all(a, work, runs):
    os.makedirs(os.path.join(work, "runs"), exist_ok=True)
    results, failed, t0, tty = [], [], time.time(), sys.stderr.isatty()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(one, a, work, r) for r in runs]
        for done, f in enumerate(concurrent.futures.as_completed(futures), 1):
            run, rc, out = f.result()
            summary = os.path.join(out, "summary.json")
            if rc in (0, NOT_FINISHED) and os.path.isfile(summary):
                with open(summary) as fh:
                    results.append(faults_report.run_row(run, rc, json.load(fh)))
            else:
                failed.append((run, rc, out + ".txt"))
                print(f"{chr(10) if tty else ''}alley faults: {run[0]} {run[2]} seed {run[3]} failed (exit {rc}): "
                      f"see {out}.txt", file=sys.stderr)
            wall = time.time() - t0
            line = (f"alley faults: {done}/{len(runs)} runs, {len(failed)} failed, {wall:.0f} s, "
                    f"ETA {wall / done * (len(runs) - done):.0f} s ({a.jobs} at a time)")
            if tty:
                print(f"\r{line}   ", end="", file=sys.stderr, flush=True)
            elif done == len(runs) or done % max(1, len(runs) // 10) == 0:
                print(line, file=sys.stderr, flush=True)
    if tty:
        print(file=sys.stderr)
    return results, failed


def write_results(work, results):
    path = os.path.join(work, "results.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=faults_report.ROW_FIELDS)
        w.writeheader()
        w.writerows(results)
    return path


def shown_options(args):
    """The command line as ./alley faults takes it: without --sim (./alley passes it)."""
    out, skip = [], False
    for x in args:
        if skip:
            skip = False
        elif x == "--sim":
            skip = True
        elif not x.startswith("--sim="):
            out.append(x)
    return out


def options():
    ap = argparse.ArgumentParser(prog="alley faults", description=DOC,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", help="alley-sim binary (./alley faults passes it)")
    ap.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "testbed-3.toml"),
                    help="scenario TOML (default scenarios/testbed-3.toml)")
    ap.add_argument("--faults", help="fault names of the default matrix, comma-separated (default: all)")
    ap.add_argument("--fault", action="append", metavar="NAME=SPEC",
                    help="a fault of your own (repeatable), e.g. slow=kind=crystal,node=ROBOT,ppm=500")
    ap.add_argument("--levels", help="information levels (default NOCOMM,STATE)")
    ap.add_argument("--seeds", help="seeds: 1-10 or 1,4,9 (default 1-10)")
    ap.add_argument("--simavr", action="store_true", help="every node under simavr (default: native nodes)")
    ap.add_argument("--quick", action="store_true", help="one fault (the first) x one level (STATE) x seeds 1-2")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="runs at a time (default: cores)")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "faults.md"),
                    help="the report (default docs/faults.md); the figure goes next to it as NAME.svg")
    ap.add_argument("--work", help="the runs' directory (default runs/faults-TIME)")
    return ap


def main():
    ap = options()
    version.add_argument(ap, "alley faults")
    a = ap.parse_args()
    try:
        if not a.sim:
            raise Usage("--sim is needed (./alley faults passes it)")
        if not os.access(a.sim, os.X_OK):
            raise Usage(f"--sim {a.sim}: not an executable (build first: ./alley build)")
        if a.jobs < 1:
            raise Usage("--jobs must be at least 1")
        faults, levels, seeds, runs = plan(a)
    except Usage as e:
        ap.print_usage(sys.stderr)
        print(f"alley faults: {e}", file=sys.stderr)
        return 2
    if faults and not has_fault_option(a.sim):
        print(f"alley faults: {a.sim} has no --fault option (an alley-sim without fault injection)", file=sys.stderr)
        return 1
    work = a.work or os.path.join(ROOT, "runs", time.strftime("faults-%Y%m%d-%H%M%S"))
    print(f"alley faults: {len(runs)} runs ({len(faults)} faults + fault-free, levels {','.join(levels)}, "
          f"{len(seeds)} seeds, {'simavr' if a.simavr else 'native'}) into {work}, {a.jobs} at a time",
          file=sys.stderr)
    results, failed = run_all(a, work, runs)
    write_results(work, results)
    if failed:
        print(f"alley faults: {len(failed)} of {len(runs)} runs failed; no report written "
              f"(the logs: {failed[0][2]} ...)", file=sys.stderr)
        return 1
    argv = ["./alley", "faults"] + shown_options(sys.argv[1:])
    try:
        faults_report.write(a.out, argv, a, faults, levels, seeds, results)
    except OSError as e:
        print(f"alley faults: cannot write {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
    print(f"alley faults: {a.out} written", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
