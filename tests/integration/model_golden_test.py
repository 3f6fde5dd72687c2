#!/usr/bin/env python3
"""alley-model's results stay the same bit for bit by seed: every per-run row (runs.csv) and
slot-by-slot traces of a set of configurations (group sizes 1v1 .. 5v5, every policy, other
L, k, D, tau, w, several seeds) are hashed and compared with model_golden.json, which holds the
hashes and the printed summary tables of the same runs made by an earlier build. The runs are
made on 1 and on 3 threads (the results must not depend on the thread count).

usage: model_golden_test.py MODEL WORK_DIR [--write]   (--write: make model_golden.json anew)"""
import hashlib
import json
import os
import subprocess
import sys

GOLDEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "model_golden.json")

# name: alley-model options of a batch (runs.csv is hashed)
BATCHES = {
    "1v1-all-s1": "-e 1 -w 1 -p all -r 20000 -s 1",
    "1v1-nocomm-s77": "-e 1 -w 1 -p nocomm -r 50000 -s 77",
    "2v1-all-s7": "-e 2 -w 1 -p all -r 5000 -s 7",
    "2v2-all-s3": "-e 2 -w 2 -p all -r 3000 -s 3",
    "3v3-all-s12345": "-e 3 -w 3 -p all -r 1000 -s 12345",
    "5v5-s5": "-e 5 -w 5 -p nocomm,types,state,central,random-c -r 1000 -s 5",
    "5v1-s6": "-e 5 -w 1 -p nocomm,types,state,central -r 1000 -s 6",
    "1v1-L10-k2-D3-s42": "-L 10 -k 2 -D 3 --utility-end 1.5L --utility-width 1L -p all -r 5000 -s 42",
    "2v2-L30-k20-tau2L-w4L": "-L 30 -k 20 --utility-end 2L --utility-width 4L -e 2 -w 2 -p all -r 1000 -s 8",
    "4v1-D1-s9": "-D 1 -e 4 -w 1 -p all -r 300 -s 9",
    "1v1-k0-tau60-w30.5": "-k 0 --utility-end 60 --utility-width 30.5 -p all -r 5000 -s 2",
}

# name: alley-model options of one run's trace (the trace file is hashed)
TRACES = {f"trace-{size}-{pol}-run{run}": f"-e {size[0]} -w {size[2]} -p {pol} -s 3 --trace-run {run}"
          for size in ("1v1", "3v3") for pol in ("random", "random-c", "nocomm", "types", "state", "central")
          for run in (0, 5)}


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run(model, args):
    p = subprocess.run([model, "-q"] + args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"alley-model {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def results(model, work, threads, traces=True):
    out = {}
    for name, opts in BATCHES.items():
        d = os.path.join(work, f"{name}-j{threads}")
        table = run(model, opts.split() + ["-j", str(threads), "-o", d])
        out[name] = {"runs.csv": sha256(os.path.join(d, "runs.csv")), "table": table.splitlines()}
    for name, opts in TRACES.items() if traces else ():
        path = os.path.join(work, f"{name}.csv")
        run(model, opts.split() + ["--trace", path])
        out[name] = {"trace": sha256(path)}
    return out


def main():
    args = [a for a in sys.argv[1:] if a != "--write"]
    if len(args) != 2:
        sys.exit(__doc__)
    model, work = args
    os.makedirs(work, exist_ok=True)
    one = results(model, work, 1)
    if "--write" in sys.argv:
        with open(GOLDEN, "w") as f:
            json.dump(one, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"wrote {GOLDEN}")
        return 0
    with open(GOLDEN) as f:
        golden = json.load(f)
    three = results(model, work, 3, traces=False)
    bad = 0
    for name in sorted(golden):
        for threads, got in ((1, one), (3, three)):
            if name in TRACES and threads == 3:
                continue   # a trace is one run, on one thread
            if got.get(name) != golden[name]:
                bad += 1
                print(f"DIFFERENT: {name} on {threads} thread(s)\n  golden: {golden[name]}\n  now:    {got.get(name)}")
    if set(one) != set(golden):
        bad += 1
        print(f"the configurations differ from the golden file's: {sorted(set(one) ^ set(golden))}")
    print(f"{len(golden)} configurations, {bad} different")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
