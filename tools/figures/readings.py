#!/usr/bin/env python3
"""Which reading of the paper gives its numbers: alley-model over the readings of the model
(the baseline, tau, w, the stall rule R1, the commit rule R2, the collision cost k and whether a
collision costs k in elapsed time or only in the payoffs), one factor at a time from the
contract (docs/game-model.md), and the best combination of a grid per headline number. Writes
the table (readings.md), the figure (readings.png) and every row's command and values
(readings.json) into --figures; docs/reproduction.md includes readings.md (./alley figures).

  readings.py --model build/tools/model/alley-model            the sweep, into docs/figures/
  readings.py --model ... --quick --figures DIR                 few runs, a small grid (the test)
  readings.py --model ... --check NAME                          reruns one committed row, compares

Per row: the reductions of NOCOMM, TYPES and STATE against the row's baseline in 1 vs 1 (mean
elapsed time per vehicle, 95 % CI by the delta method as in make_figures.py) beside the paper's
37.8 / 54.0 / 62.4 %, and the price of anarchy (mean makespan over CENTRAL's) of NOCOMM at 5 vs
5 (the paper: almost 6) and of TYPES at 4 vs 4 (the paper: close to 1).
Exit 0: done (--check: the row reproduced); 1: a run failed or the row did not reproduce; 2: usage."""
import argparse
import concurrent.futures
import itertools
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, os.pardir))
sys.path.append(os.path.join(HERE, os.pardir, "common"))
import version  # noqa: E402  (tools/version.py: --version)

PAPER = {"nocomm": 37.8, "types": 54.0, "state": 62.4}
PAPER_POA_NOCOMM_5V5 = 6.0   # "almost up to six times"
GAME = ["nocomm", "types", "state"]
LABEL = {"nocomm": "NOCOMM", "types": "TYPES", "state": "STATE", "random": "RANDOM", "random-c": "RANDOM-C"}
SEED = 20260101

# One factor at a time from the contract: (name, alley-model arguments, baseline).
ONE_FACTOR = [
    ("the contract", [], "random-c"),
    ("baseline RANDOM (no R2)", [], "random"),
    ("tau = 2.5L", ["--utility-end", "2.5L"], "random-c"),
    ("tau = 3.5L", ["--utility-end", "3.5L"], "random-c"),
    ("tau = 4L", ["--utility-end", "4L"], "random-c"),
    ("w = L", ["--utility-width", "1L"], "random-c"),
    ("w = 4L", ["--utility-width", "4L"], "random-c"),
    ("R1 (stall rule) off", ["--stall-rule", "off"], "random-c"),
    ("R2 (commit rule) off for the game", ["--commit-rule", "off"], "random-c"),
    ("k = 2", ["-k", "2"], "random-c"),
    ("k = 5", ["-k", "5"], "random-c"),
    ("k = 20", ["-k", "20"], "random-c"),
    ("k only in the payoffs", ["--collision-cost-in", "utility"], "random-c"),
]
# The grid searched for the best combination per headline number (--quick: a corner of it).
GRID = {"tau": ["2.5L", "3L", "3.5L", "4L"], "w": ["1L", "2L", "4L"], "k": ["2", "5", "10", "20", "30", "40"],
        "stall": ["on", "off"], "cost": ["elapsed", "utility"]}
QUICK_GRID = {"tau": ["3L", "4L"], "w": ["2L"], "k": ["10", "20"], "stall": ["on"], "cost": ["elapsed"]}
DEFAULTS = {"tau": "3L", "w": "2L", "k": "10", "stall": "on", "cost": "elapsed"}
OPTION = {"tau": "--utility-end", "w": "--utility-width", "k": "-k", "stall": "--stall-rule",
          "cost": "--collision-cost-in"}


def grid_args(point):
    """alley-model arguments of a grid point (only the factors that differ from the contract)."""
    return [a for f in GRID for a in ((OPTION[f], point[f]) if point[f] != DEFAULTS[f] else ())]


def grid_name(point):
    parts = [f"{f} = {point[f]}" for f in ("tau", "w", "k") if point[f] != DEFAULTS[f]]
    if point["stall"] == "off":
        parts.append("R1 off")
    if point["cost"] == "utility":
        parts.append("k only in the payoffs")
    return ", ".join(parts) or "the contract's game"


class Runner:
    """Runs alley-model batches (one thread each, several at a time) and keeps their summaries."""

    def __init__(self, model, work, jobs):
        self.model, self.work, self.jobs = model, work, jobs
        self.count = 0

    def batch(self, args, east, west, policies, runs, seed):
        """{policy: summary entry} of one alley-model batch."""
        self.count += 1
        out = os.path.join(self.work, f"batch-{self.count}")
        cmd = [self.model, "-q", "-j", "1", "-e", str(east), "-w", str(west), "-r", str(runs), "-s", str(seed),
               "-p", ",".join(policies), "-o", out] + list(args)
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {done.returncode}: {done.stderr.strip()}")
        with open(os.path.join(out, "summary.json")) as f:
            return {p["policy"]: p for p in json.load(f)["policies"]}

    def many(self, calls):
        """The batches of `calls` (lists of batch() arguments) in parallel, results in order."""
        with concurrent.futures.ThreadPoolExecutor(self.jobs) as pool:
            return list(pool.map(lambda c: self.batch(*c), calls))


def reduction(policy, baseline):
    """1 - a/b in %, with a delta-method 95 % half width (a, b independent)."""
    a, ca = policy["mean_elapsed"]["mean"], policy["mean_elapsed"]["ci95"]
    b, cb = baseline["mean_elapsed"]["mean"], baseline["mean_elapsed"]["ci95"]
    r = a / b
    return 100 * (1 - r), 100 * r * math.sqrt((ca / a) ** 2 + (cb / b) ** 2)


def poa(runs, policy):
    central = runs["central"]["makespan"]["mean"]
    return runs[policy]["makespan"]["mean"] / central, runs[policy]["makespan"]["ci95"] / central


def distance(values):
    """Root mean square of the three reductions' differences to the paper, percentage points."""
    return math.sqrt(sum((values[p][0] - PAPER[p]) ** 2 for p in GAME) / len(GAME))


def measure_rows(runner, rows, sizes, seed):
    """Every row's reductions and PoA: rows are (name, args, baseline); sizes (1v1 runs, nvn runs)."""
    calls = []
    for _, args, baseline in rows:
        calls.append((args, 1, 1, [baseline] + GAME, sizes[0], seed))
        calls.append((args, 5, 5, ["nocomm", "central"], sizes[1], seed))
        calls.append((args, 4, 4, ["types", "central"], sizes[1], seed))
    results = runner.many(calls)
    out = []
    for i, (name, args, baseline) in enumerate(rows):
        one, five, four = results[3 * i: 3 * i + 3]
        values = {p: reduction(one[p], one[baseline]) for p in GAME}
        out.append({"name": name, "args": list(args), "baseline": baseline, "seed": seed,
                    "runs_1v1": sizes[0], "runs_nvn": sizes[1],
                    "reduction": {p: [round(v, 3) for v in values[p]] for p in GAME},
                    "mean_elapsed": {p: round(one[p]["mean_elapsed"]["mean"], 3) for p in [baseline] + GAME},
                    "deadlocks": sum(one[p]["deadlocks"] for p in one),
                    "poa_nocomm_5v5": [round(v, 3) for v in poa(five, "nocomm")],
                    "poa_types_4v4": [round(v, 3) for v in poa(four, "types")],
                    "distance": round(distance(values), 3)})
    return out


def search(runner, grid, runs, seed):
    """Every grid point with both baselines, 1 vs 1 only: [(point, baseline, reductions)]."""
    points = [dict(zip(grid, combo)) for combo in itertools.product(*grid.values())]
    calls = [(grid_args(p), 1, 1, ["random-c"] + GAME, runs, seed) for p in points]
    # RANDOM draws without the game: only k and where a collision costs matter to it
    base_keys = sorted({(p["k"], p["cost"]) for p in points})
    calls += [(grid_args(dict(DEFAULTS, k=k, cost=c)), 1, 1, ["random"], runs, seed) for k, c in base_keys]
    results = runner.many(calls)
    randoms = dict(zip(base_keys, results[len(points):]))
    found = []
    for p, res in zip(points, results[:len(points)]):
        for baseline in ("random-c", "random"):
            b = res["random-c"] if baseline == "random-c" else randoms[(p["k"], p["cost"])]["random"]
            found.append((p, baseline, {q: reduction(res[q], b) for q in GAME}))
    return found


def miss(values, target):
    """How far reductions are from the paper: for one headline number, or (all) the distance."""
    return distance(values) if target == "all" else abs(values[target][0] - PAPER[target])


def candidates(found, per_target=3):
    """The grid points closest per headline number and to all three in the search, as rows to rerun."""
    rows = []
    for target in GAME + ["all"]:
        # ties (STATE does not depend on tau, w or R1): the point with the fewest changes first
        for p, baseline, _ in sorted(found, key=lambda e: (miss(e[2], target), len(grid_args(e[0]))))[:per_target]:
            row = (f"{grid_name(p)}, baseline {LABEL[baseline]}", grid_args(p), baseline)
            if row not in rows:
                rows.append(row)
    return rows


def closest(reruns):
    """Of the rerun candidates, the closest per headline number and to all three at once."""
    rows = []
    for target in GAME + ["all"]:
        best = min(reruns, key=lambda r: (miss({p: r["reduction"][p] for p in GAME}, target), len(r["args"])))
        what = "all three" if target == "all" else LABEL[target]
        rows.append(dict(best, name=f"closest for {what}: {best['name']}"))
    return rows


def cell(value, paper=None):
    text = f"{value[0]:.1f} ± {value[1]:.1f}"
    return text + (f" ({value[0] - paper:+.1f})" if paper is not None else "")


def table(rows, meta):
    head = ("| reading | baseline | NOCOMM (paper 37.8 %) | TYPES (paper 54.0 %) | STATE (paper 62.4 %) | "
            "distance to the paper (pp) | PoA NOCOMM 5 vs 5 (paper ≈ 6) | PoA TYPES 4 vs 4 (paper ≈ 1) |")
    lines = [head, "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        red = " | ".join(cell(r["reduction"][p], PAPER[p]) + " %" for p in GAME)
        lines.append(f"| {r['name']} | {LABEL[r['baseline']]} | {red} | {r['distance']:.1f} | "
                     f"{cell(r['poa_nocomm_5v5'])} | {cell(r['poa_types_4v4'])} |")
    return "\n".join(lines) + "\n\n" + meta + "\n"


def closest_text(rows):
    """Per headline number: the closest one-factor reading and the closest grid combination."""
    single = rows[:len(ONE_FACTOR)]
    lines = []
    for p in GAME:
        s = min(single, key=lambda r: abs(r["reduction"][p][0] - PAPER[p]))
        g = next(r for r in rows[len(ONE_FACTOR):] if r["name"].startswith(f"closest for {LABEL[p]}:"))
        lines.append(f"- **{LABEL[p]}** (paper {PAPER[p]:.1f} %, contract {cell(rows[0]['reduction'][p])} %): "
                     f"of the single readings *{s['name']}* comes closest, {cell(s['reduction'][p])} %; "
                     f"of the grid, *{g['name'].split(': ', 1)[1]}*, {cell(g['reduction'][p])} %.")
    poa_row = min(single, key=lambda r: abs(r["poa_nocomm_5v5"][0] - PAPER_POA_NOCOMM_5V5))
    types_row = min(single, key=lambda r: abs(r["poa_types_4v4"][0] - 1))
    lines.append(f"- **PoA** (paper: NOCOMM almost 6 at 5 vs 5, with communication close to 1): NOCOMM at 5 vs 5 is "
                 f"{cell(rows[0]['poa_nocomm_5v5'])} under the contract and comes closest to 6 under *{poa_row['name']}*, "
                 f"{cell(poa_row['poa_nocomm_5v5'])}; TYPES at 4 vs 4 is {cell(rows[0]['poa_types_4v4'])} under the contract "
                 f"and closest to 1 under *{types_row['name']}*, {cell(types_row['poa_types_4v4'])}.")
    lines.append(summary_text(rows))
    return "\n".join(lines) + "\n"


def summary_text(rows):
    """What holds across the rows: how close any reading gets to all three, and STATE's bound."""
    best = min(rows, key=lambda r: (r["distance"], not r["name"].startswith("closest for all three")))
    text = (f"- **All three at once**: the closest row is *{best['name']}*, {best['distance']:.1f} pp from the paper "
            f"(root mean square over the three; the contract {rows[0]['distance']:.1f} pp).")
    c = rows[0]["mean_elapsed"]
    implied = ", ".join(f"{LABEL[p]} {c[p] / (1 - PAPER[p] / 100):.1f}" for p in GAME)
    text += (f" With the contract's game, the paper's three reductions would each need another baseline "
             f"(mean elapsed time per vehicle: {implied} slots, against RANDOM-C's {c[rows[0]['baseline']]:.1f}), "
             "so no definition of the baseline alone gives all three.")
    game_only = [r for r in rows[:len(ONE_FACTOR)] if r["baseline"] == rows[0]["baseline"] and
                 not any(a in ("-k", "--collision-cost-in") for a in r["args"])]
    if len({r["mean_elapsed"]["state"] for r in game_only}) == 1:
        text += (" STATE's mean elapsed time is the same under every reading of the game that leaves the "
                 f"baseline alone ({', '.join(r['name'] for r in game_only[1:])}), {game_only[0]['mean_elapsed']['state']:.2f} "
                 "slots per vehicle: only the baseline (the collision cost k and where it is paid) moves its reduction.")
    return text


def moves_text(rows):
    """What each single reading moves each number by, against the contract's row."""
    base = rows[0]["reduction"]
    lines = ["| reading | moves NOCOMM by | TYPES by | STATE by | PoA NOCOMM 5 vs 5 by | PoA TYPES 4 vs 4 by |",
             "|---|---|---|---|---|---|"]
    for r in rows[1:len(ONE_FACTOR)]:
        d = " | ".join(f"{r['reduction'][p][0] - base[p][0]:+.1f} pp" for p in GAME)
        lines.append(f"| {r['name']} | {d} | {r['poa_nocomm_5v5'][0] - rows[0]['poa_nocomm_5v5'][0]:+.2f} | "
                     f"{r['poa_types_4v4'][0] - rows[0]['poa_types_4v4'][0]:+.2f} |")
    return "\n".join(lines) + "\n"


def panel(ax, values, ys, paper, level, span, fs, floor=None):
    """One number across the readings: dots with CIs inside the window `span` around the paper's and
    the contract's values, an arrow with its value at the edge for a reading outside it."""
    lo = min(paper, values[0][0]) - span
    lo = lo if floor is None else max(lo, floor)
    hi = max(paper, values[0][0]) + span
    inside = [(v, y) for v, y in zip(values, ys) if lo <= v[0] <= hi]
    colour = fs.LEVEL[level]
    ax.errorbar([v[0] for v, _ in inside], [y for _, y in inside], xerr=[v[1] for v, _ in inside],
                marker=fs.LEVEL_MARKER[level], linestyle="none", color=colour, capsize=3)
    for v, y in zip(values, ys):
        if not lo <= v[0] <= hi:
            edge = hi if v[0] > hi else lo
            ax.annotate(f"{v[0]:.1f}", (edge, y), xytext=(-4 if v[0] > hi else 4, 0), textcoords="offset points",
                        ha="right" if v[0] > hi else "left", va="center", fontsize=fs.FONT["small"], color=colour)
            ax.plot([edge], [y], ">" if v[0] > hi else "<", color=colour)
    ax.set_xlim(lo, hi)
    ax.axvline(values[0][0], color=fs.NEUTRAL["axis"], lw=0.8, ls="--", label="the contract")
    ax.axvline(paper, color=fs.NEUTRAL["reference"], lw=1.2, label="the paper")
    ax.grid(axis="x")


def figure(rows, path):
    import figure_style as fs
    plt = fs.use()
    fig, axes = plt.subplots(2, 2, figsize=fs.figsize(2, height=2.0 + 0.3 * len(rows)), sharey=True)
    names = [r["name"].split(": ")[0] for r in rows]   # "closest for X": the combination is in the table
    ys = list(range(len(rows)))[::-1]
    panels = [(f"{LABEL[p]}: reduction (%)", PAPER[p], [r["reduction"][p] for r in rows], p, 25, None)
              for p in GAME]
    panels.append(("NOCOMM: PoA at 5 vs 5 (makespan)", PAPER_POA_NOCOMM_5V5, [r["poa_nocomm_5v5"] for r in rows],
                   "nocomm", 8, 0))
    for ax, (title, paper, values, colour, span, floor) in zip(axes.flat, panels):
        panel(ax, values, ys, paper, colour, span, fs, floor)
        ax.set_title(title)
    for ax in axes[:, 0]:
        ax.set_yticks(ys)
        ax.set_yticklabels(names, fontsize=fs.FONT["small"])
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2)
    fig.tight_layout()
    fs.save(fig, path)


def write(rows, figures, meta):
    os.makedirs(figures, exist_ok=True)
    with open(os.path.join(figures, "readings.json"), "w") as f:
        json.dump({"tool": "tools/figures/readings.py", "meta": meta, "rows": rows}, f, indent=1)
        f.write("\n")
    text = ("# Which reading gives the paper's numbers\n\n" + table(rows, meta) +
            "\nPer headline number:\n\n" + closest_text(rows) +
            "\nWhat each single reading moves, against the contract's row:\n\n" + moves_text(rows))
    with open(os.path.join(figures, "readings.md"), "w") as f:
        f.write(text)
    figure(rows, os.path.join(figures, "readings.png"))


def check(runner, figures, name):
    """Reruns one committed row with its committed command; the printed cells must be the same."""
    with open(os.path.join(figures, "readings.json")) as f:
        committed = json.load(f)["rows"]
    row = next((r for r in committed if r["name"] == name), None)
    if row is None:
        sys.exit(f"readings: no row '{name}' in {figures}/readings.json; rows: " + "; ".join(r["name"] for r in committed))
    again = measure_rows(runner, [(row["name"], row["args"], row["baseline"])],
                         (row["runs_1v1"], row["runs_nvn"]), row["seed"])[0]
    same = table([again], "") == table([row], "")
    print(table([row], "committed") + "\n" + table([again], "rerun now"))
    print("readings: the row reproduced" if same else "readings: the row did NOT reproduce")
    return 0 if same else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True, help="the alley-model program")
    ap.add_argument("--figures", default=os.path.normpath(os.path.join(HERE, os.pardir, os.pardir, "docs", "figures")),
                    help="where readings.md, .png and .json go (default: docs/figures)")
    ap.add_argument("--quick", action="store_true", help="few runs and a corner of the grid (seconds)")
    ap.add_argument("--check", metavar="NAME", help="rerun the committed row NAME of --figures/readings.json")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="alley-model runs at a time")
    version.add_argument(ap, "alley readings")
    a = ap.parse_args()
    if not os.access(a.model, os.X_OK):
        ap.error(f"--model {a.model}: not an executable; hint: cmake --build build --target alley-model")
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    with tempfile.TemporaryDirectory(prefix="alley-readings-") as work:
        runner = Runner(os.path.abspath(a.model), work, a.jobs)
        try:
            if a.check:
                return check(runner, a.figures, a.check)
            sizes, grid_runs, grid = ((400, 100), 200, QUICK_GRID) if a.quick else ((20000, 2000), 5000, GRID)
            found = search(runner, grid, grid_runs, SEED + 1)
            picked = candidates(found)
            measured = measure_rows(runner, ONE_FACTOR + picked, sizes, SEED)
            rows = measured[:len(ONE_FACTOR)] + closest(measured[len(ONE_FACTOR):])
        except (RuntimeError, OSError, ValueError, KeyError) as e:
            print(f"readings: {e}", file=sys.stderr)
            return 1
    points = math.prod(len(v) for v in grid.values())
    meta = (f"1 vs 1, L = 20, D = 2, cap 2000; {sizes[0]} runs per policy (seed {SEED}); PoA from {sizes[1]} runs "
            f"per policy. The grid ({points} points: tau {', '.join(grid['tau'])}; w {', '.join(grid['w'])}; "
            f"k {', '.join(grid['k'])}; R1 {'/'.join(grid['stall'])}; collision cost in {'/'.join(grid['cost'])}; "
            f"each with both baselines) was searched with {grid_runs} runs per policy and seed {SEED + 1}; its "
            f"{len(picked)} best points (three per headline number and for all three) were rerun as above and the "
            f"closest of those reruns is shown. Reductions ± 95 % CI; in parentheses the difference to the paper.")
    write(rows, a.figures, meta)
    print(f"readings: {len(rows)} rows, {runner.count} alley-model batches -> {a.figures}/readings.md, .png, .json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
