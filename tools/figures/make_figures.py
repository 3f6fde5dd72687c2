#!/usr/bin/env python3
"""Plots, markdown tables and docs/reproduction.md from the alley-model results of
`./alley figures` (runs/figures/*/summary.json and the trace CSVs).

Every number written here is read from the result files; the paper's numbers are the only
constants. Debian's python3-matplotlib, Agg backend (no display needed)."""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

PAPER_REDUCTIONS = {"nocomm": 37.8, "types": 54.0, "state": 62.4}
POLICIES = ["random", "random-c", "nocomm", "types", "state", "central"]
LABEL = {"random": "RANDOM", "random-c": "RANDOM-C", "nocomm": "NOCOMM", "types": "TYPES",
         "state": "STATE", "central": "CENTRAL"}
GAME = ["nocomm", "types", "state"]


def load(results, name):
    path = os.path.join(results, name, "summary.json")
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"make_figures: cannot read {path}: {e}")
    data["by"] = {p["policy"]: p for p in data["policies"]}
    return data


def reduction(policy, baseline):
    """1 - a/b in %, with a delta-method 95 % half width (a, b taken as independent)."""
    a, ca = policy["mean_elapsed"]["mean"], policy["mean_elapsed"]["ci95"]
    b, cb = baseline["mean_elapsed"]["mean"], baseline["mean_elapsed"]["ci95"]
    r = a / b
    half = r * math.sqrt((ca / a) ** 2 + (cb / b) ** 2)
    return 100 * (1 - r), 100 * half


def params_line(d):
    p = d["params"]
    return (f"L={p['L']}, k={p['k']}, D={p['D']}, tau={p['tau']}, w={p['w']}, "
            f"{p['east']} vs {p['west']}, seed={p['seed']}, runs={p['runs']} per policy, cap={p['cap']}")


def fig5(results, out, v):
    d = load(results, "fig5")
    by = d["by"]
    rows = ["| policy | mean elapsed time per vehicle (95 % CI) | makespan | collisions per run | runs at the cap |",
            "|---|---|---|---|---|"]
    for p in POLICIES:
        s = by[p]
        rows.append(f"| {LABEL[p]} | {s['mean_elapsed']['mean']:.2f} ± {s['mean_elapsed']['ci95']:.2f} | "
                    f"{s['makespan']['mean']:.2f} ± {s['makespan']['ci95']:.2f} | {s['collisions']['mean']:.2f} | "
                    f"{s['deadlocks']} |")
    red = ["| policy | reduction vs RANDOM | reduction vs RANDOM-C | paper (vs its random baseline) |",
           "|---|---|---|---|"]
    for p in GAME + ["central"]:
        r1, h1 = reduction(by[p], by["random"])
        r2, h2 = reduction(by[p], by["random-c"])
        paper = f"{PAPER_REDUCTIONS[p]:.1f} %" if p in PAPER_REDUCTIONS else "—"
        red.append(f"| {LABEL[p]} | {r1:.1f} ± {h1:.1f} % | {r2:.1f} ± {h2:.1f} % | {paper} |")
        v[f"red_{p}_random"] = f"{r1:.1f} %"
        v[f"red_{p}_randomc"] = f"{r2:.1f} %"
    for p in POLICIES:
        v[f"fig5_{p}"] = f"{by[p]['mean_elapsed']['mean']:.2f}"
        v[f"fig5_{p}_deadlocks"] = str(by[p]["deadlocks"])
        v[f"fig5_{p}_max_makespan"] = f"{by[p]['makespan']['max']:.0f}"
    v["fig5_runs"] = str(d["params"]["runs"])
    v["fig5_cap"] = str(d["params"]["cap"])
    v["fig5_params"] = params_line(d)
    st, ce = by["state"]["mean_elapsed"], by["central"]["mean_elapsed"]
    v["state_vs_central"] = ("identical to CENTRAL in every run (same mean, zero spread)"
                             if st["mean"] == ce["mean"] and st["ci95"] == 0 and ce["ci95"] == 0
                             else f"{st['mean']:.2f} against CENTRAL's {ce['mean']:.2f}")
    central, randc = by["central"]["mean_elapsed"]["mean"], by["random-c"]["mean_elapsed"]["mean"]
    v["bound_randomc"] = f"{100 * (1 - central / randc):.1f} %"
    v["randomc_needed"] = f"{central / (1 - PAPER_REDUCTIONS['state'] / 100):.1f}"
    v["paper_random_implied"] = f"{by['nocomm']['mean_elapsed']['mean'] / (1 - PAPER_REDUCTIONS['nocomm'] / 100):.1f}"
    table = "\n".join(rows) + "\n\n" + "\n".join(red) + "\n\nParameters: " + params_line(d) + "\n"
    with open(os.path.join(out, "fig5.md"), "w") as f:
        f.write("# Fig. 5: mean elapsed time per vehicle, one vs one\n\n" + table)
    v["fig5_table"] = table

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for i, (sub, pols) in enumerate([(ax[0], POLICIES), (ax[1], POLICIES[1:])]):
        means = [by[p]["mean_elapsed"]["mean"] for p in pols]
        cis = [by[p]["mean_elapsed"]["ci95"] for p in pols]
        sub.bar([LABEL[p] for p in pols], means, yerr=cis, capsize=4,
                color=["#999999", "#bbbbbb", "#d62728", "#1f77b4", "#2ca02c", "#000000"][i:])
        sub.set_ylabel("mean elapsed time per vehicle (slots)")
        sub.tick_params(axis="x", labelrotation=30)
        sub.set_title("all policies" if i == 0 else "without RANDOM (scale)")
    fig.suptitle("Fig. 5 reproduced: " + params_line(d), fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5.png"), dpi=110)
    plt.close(fig)


def fig6(results, out, v):
    ns = [1, 2, 3, 4, 5]
    data = {shape: [load(results, f"fig6-{n}v{n if shape == 'nvn' else 1}") for n in ns] for shape in ("nvn", "nv1")}
    rows = ["| configuration | " + " | ".join(f"PoA {LABEL[p]} (makespan)" for p in GAME) + " | " +
            " | ".join(f"PoA {LABEL[p]} (mean elapsed)" for p in GAME) + " | CENTRAL makespan | runs at the cap |",
            "|---|" + "---|" * (2 * len(GAME) + 2)]
    poa = {}
    for shape in ("nvn", "nv1"):
        for n, d in zip(ns, data[shape]):
            by = d["by"]
            cm, ce = by["central"]["makespan"]["mean"], by["central"]["mean_elapsed"]["mean"]
            cells, cells2 = [], []
            for p in GAME:
                m = by[p]["makespan"]
                e = by[p]["mean_elapsed"]
                poa[(shape, n, p)] = m["mean"] / cm
                poa[(shape, n, p, "e")] = e["mean"] / ce
                cells.append(f"{m['mean'] / cm:.2f} ± {m['ci95'] / cm:.2f}")
                cells2.append(f"{e['mean'] / ce:.2f} ± {e['ci95'] / ce:.2f}")
            dead = sum(by[p]["deadlocks"] for p in by)
            label = f"{n} vs {n}" if shape == "nvn" else f"{n} vs 1"
            rows.append(f"| {label} | " + " | ".join(cells) + " | " + " | ".join(cells2) + f" | {cm:.0f} | {dead} |")
    table = "\n".join(rows) + "\n\nParameters: " + params_line(data["nvn"][0]).replace("1 vs 1, ", "") + "\n"
    with open(os.path.join(out, "fig6.md"), "w") as f:
        f.write("# Fig. 6: price of anarchy against group size\n\nPoA = mean(policy) / CENTRAL.\n\n" + table)
    v["fig6_table"] = table
    v["fig6_runs"] = str(data["nvn"][0]["params"]["runs"])
    for shape in ("nvn", "nv1"):
        for p in GAME:
            vals = [poa[(shape, n, p)] for n in ns]
            v[f"poa_{shape}_{p}_max"] = f"{max(vals):.2f}"
            v[f"poa_{shape}_{p}_max_n"] = str(ns[vals.index(max(vals))])
            v[f"poa_{shape}_{p}_upto4"] = f"{max(vals[:4]):.2f}"
            v[f"poa_{shape}_{p}_1"] = f"{vals[0]:.2f}"
            v[f"poa_{shape}_{p}_5"] = f"{vals[-1]:.2f}"
            ve = [poa[(shape, n, p, 'e')] for n in ns]
            v[f"poae_{shape}_{p}_max"] = f"{max(ve):.2f}"

    fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    colors = {"nocomm": "#d62728", "types": "#1f77b4", "state": "#2ca02c"}
    for sub, shape, title in ((ax[0], "nvn", "n vs n"), (ax[1], "nv1", "n vs 1")):
        for p in GAME:
            sub.plot(ns, [poa[(shape, n, p)] for n in ns], "o-", color=colors[p], label=f"{LABEL[p]} (makespan)")
            sub.plot(ns, [poa[(shape, n, p, 'e')] for n in ns], "s--", color=colors[p], alpha=0.6,
                     label=f"{LABEL[p]} (mean elapsed)")
        sub.axhline(1, color="black", lw=0.8)
        sub.set_xlabel("group size n")
        sub.set_xticks(ns)
        sub.set_title(title)
        sub.grid(alpha=0.3)
    ax[0].set_ylabel("price of anarchy (policy / CENTRAL)")
    ax[1].legend(fontsize=7)
    fig.suptitle("Fig. 6 reproduced: " + params_line(data["nvn"][0]).split(", 1 vs 1")[0] +
                 f", {data['nvn'][0]['params']['runs']} runs per point", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6.png"), dpi=110)
    plt.close(fig)


def sensitivity(results, out, v):
    sweeps = [("tau", ["1L", "1.5L", "2L", "3L", "4L"]), ("w", ["1L", "2L", "4L"]), ("k", ["2", "5", "10", "20"])]
    rows = ["| parameter | value | " + " | ".join(f"{LABEL[p]} vs RANDOM" for p in GAME) + " | " +
            " | ".join(f"{LABEL[p]} vs RANDOM-C" for p in GAME) + " | runs at the cap (RANDOM, others) |",
            "|---|---|" + "---|" * (2 * len(GAME) + 1)]
    fig, ax = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    colors = {"nocomm": "#d62728", "types": "#1f77b4", "state": "#2ca02c"}
    for sub, (name, values) in zip(ax, sweeps):
        series = {(p, b): [] for p in GAME for b in ("random", "random-c")}
        for val in values:
            d = load(results, f"sens-{name}-{val}")
            by = d["by"]
            c1, c2 = [], []
            for p in GAME:
                r1, _ = reduction(by[p], by["random"])
                r2, _ = reduction(by[p], by["random-c"])
                series[(p, "random")].append(r1)
                series[(p, "random-c")].append(r2)
                c1.append(f"{r1:.1f} %")
                c2.append(f"{r2:.1f} %")
            others = sum(by[p]["deadlocks"] for p in by if p != "random")
            shown = {"tau": d["params"]["tau"], "w": d["params"]["w"], "k": d["params"]["k"]}[name]
            rows.append(f"| {name} | {val} ({shown}) | " + " | ".join(c1) + " | " + " | ".join(c2) +
                        f" | {by['random']['deadlocks']}, {others} |")
            for p in GAME:
                v[f"sens_{name}_{val}_{p}_randomc"] = f"{series[(p, 'random-c')][-1]:.1f} %"
            v[f"sens_{name}_{val}_others_deadlocks"] = str(others)
        xs = list(range(len(values)))
        for p in GAME:
            sub.plot(xs, series[(p, "random-c")], "o-", color=colors[p], label=f"{LABEL[p]} vs RANDOM-C")
            sub.plot(xs, series[(p, "random")], "s--", color=colors[p], alpha=0.5, label=f"{LABEL[p]} vs RANDOM")
        for p, r in PAPER_REDUCTIONS.items():
            sub.axhline(r, color=colors[p], lw=0.6, ls=":")
        sub.set_xticks(xs)
        sub.set_xticklabels(values)
        sub.set_xlabel(name)
        sub.grid(alpha=0.3)
    ax[0].set_ylabel("reduction of mean elapsed time (%)")
    ax[2].legend(fontsize=6)
    d0 = load(results, "sens-k-10")
    fig.suptitle("Sensitivity (one parameter varied, others at the defaults; dotted: the paper's 37.8/54.0/62.4 %), "
                 f"{d0['params']['runs']} runs per point, seed {d0['params']['seed']}", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sensitivity.png"), dpi=110)
    plt.close(fig)
    table = "\n".join(rows) + "\n\nParameters: 1 vs 1, defaults L=20, k=10, D=2, tau=3L, w=2L; " + \
        f"{d0['params']['runs']} runs per policy, seed {d0['params']['seed']}, cap {d0['params']['cap']}.\n"
    with open(os.path.join(out, "sensitivity.md"), "w") as f:
        f.write("# Sensitivity of the reductions\n\n" + table)
    v["sens_table"] = table


def readings_section(figures):
    """docs/figures/readings.md (./alley readings) without its title, for the template's {{readings}}."""
    path = os.path.join(figures, "readings.md")
    try:
        with open(path) as f:
            return f.read().split("\n", 2)[2]
    except (OSError, IndexError) as e:
        sys.exit(f"make_figures: cannot read {path} ({e}); hint: ./alley readings writes it")


def spacetime(trace_path, png_path):
    with open(trace_path) as f:
        header = f.readline().strip()
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    meta = dict(kv.split("=", 1) for kv in header.lstrip("# ").split(": ", 1)[1].split())
    L = int(meta["L"])
    tracks = {}
    for r in rows:
        rid, g, x = int(r["robot"]), r["group"], int(r["x"])
        # cell, with queued robots stacked outside their entrance
        cell = x if g == "E" else L - 1 - x
        tracks.setdefault(rid, {"g": g, "t": [], "c": [], "col": []})   # in the trace's order
        tr = tracks[rid]
        tr["t"].append(int(r["slot"]))
        tr["c"].append(cell)
        tr["col"].append(int(r["collision"]))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    east = [i for i, t in tracks.items() if t["g"] == "E"]
    west = [i for i, t in tracks.items() if t["g"] == "W"]
    for rid, tr in tracks.items():
        group = east if tr["g"] == "E" else west
        shade = 0.45 + 0.5 * group.index(rid) / max(1, len(group) - 1) if len(group) > 1 else 0.8
        color = plt.cm.Blues(shade) if tr["g"] == "E" else plt.cm.Reds(shade)
        ax.step(tr["t"], tr["c"], where="post", color=color, lw=1.2, alpha=0.85,
                label=f"robot {rid} ({'east' if tr['g'] == 'E' else 'west'}bound)")
        ct = [t for t, c in zip(tr["t"], tr["col"]) if c]
        cc = [c for c, k in zip(tr["c"], tr["col"]) if k]
        ax.plot(ct, cc, "x", color="black", ms=7)
    ax.axhspan(-0.5, L - 0.5, color="#f0f0f0", zorder=0)
    ax.set_ylim(min(-1.5, min(min(t["c"]) for t in tracks.values()) - 0.5),
                max(L + 0.5, max(max(t["c"]) for t in tracks.values()) + 0.5))
    ax.set_xlabel("time slot")
    ax.set_ylabel("cell (shaded: the alley; outside: the queues)")
    ax.set_title(f"space-time diagram: {meta['policy']} {meta['east']} vs {meta['west']}, L={L}, k={meta['k']}, "
                 f"seed={meta['seed']} run={meta['run']} (x = collision)", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--results", required=True)
    ap.add_argument("--figures", required=True)
    ap.add_argument("--doc-template", required=True)
    ap.add_argument("--doc", required=True)
    version.add_argument(ap, "alley figures")
    a = ap.parse_args()
    os.makedirs(a.figures, exist_ok=True)
    v = {}
    fig5(a.results, a.figures, v)
    fig6(a.results, a.figures, v)
    sensitivity(a.results, a.figures, v)
    traces = sorted(t for t in os.listdir(a.results) if t.startswith("trace-") and t.endswith(".csv"))
    for t in traces:
        spacetime(os.path.join(a.results, t), os.path.join(a.figures, t.replace(".csv", ".png").replace("trace-", "spacetime-")))
    v["readings"] = readings_section(a.figures)
    with open(a.doc_template) as f:
        text = f.read()
    missing = set()

    def fill(m):
        key = m.group(1)
        if key not in v:
            missing.add(key)
            return m.group(0)
        return v[key]

    text = re.sub(r"\{\{(\w[\w.\-]*)\}\}", fill, text)
    if missing:
        sys.exit(f"make_figures: the template uses unknown keys: {sorted(missing)}")
    with open(a.doc, "w") as f:
        f.write(text)
    print(f"make_figures: wrote {a.figures}/fig5.*, fig6.*, sensitivity.*, {len(traces)} space-time diagrams, {a.doc}")


if __name__ == "__main__":
    main()
