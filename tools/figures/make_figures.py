#!/usr/bin/env python3
"""Plots, markdown tables and docs/reproduction.md from the alley-model results of
`./alley figures` (runs/figures/*/summary.json and the trace CSVs).

Every number written here is read from the result files; the paper's numbers are the only
constants. Debian's python3-matplotlib, Agg backend (no display needed), drawn in the one figure
style (tools/common/figure_style.py: colours, markers, fonts and sizes)."""
import argparse
import csv
import json
import math
import os
import re
import sys

sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
import version  # noqa: E402  (tools/version.py: --version)
import figure_style as style  # noqa: E402  (tools/common/figure_style.py)

plt = style.use()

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

    fig5_plot(by, params_line(d), os.path.join(out, "fig5.png"))


def fig5_plot(by, params, path):
    fig, ax = plt.subplots(1, 2, figsize=style.figsize(2))
    for i, (sub, pols) in enumerate([(ax[0], POLICIES), (ax[1], POLICIES[1:])]):
        means = [by[p]["mean_elapsed"]["mean"] for p in pols]
        cis = [by[p]["mean_elapsed"]["ci95"] for p in pols]
        sub.bar([LABEL[p] for p in pols], means, yerr=cis, capsize=4, color=[style.LEVEL[p] for p in pols],
                error_kw={"ecolor": style.NEUTRAL["axis"], "elinewidth": style.LINE["axis"]})
        sub.set_ylabel("mean elapsed time per vehicle (slots)")
        sub.tick_params(axis="x", labelrotation=30)
        sub.set_title("all policies" if i == 0 else "without RANDOM (scale)")
        sub.grid(axis="y")
        sub.set_axisbelow(True)
    fig.suptitle("Fig. 5 reproduced: " + params, fontsize=style.FONT["small"])
    fig.tight_layout()
    style.save(fig, path)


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

    title = ("Fig. 6 reproduced: " + params_line(data["nvn"][0]).split(", 1 vs 1")[0] +
             f", {data['nvn'][0]['params']['runs']} runs per point")
    fig6_plot(ns, poa, title, os.path.join(out, "fig6.png"))


def fig6_plot(ns, poa, title, path):
    """PoA against n, n vs n and n vs 1: makespan filled markers, mean elapsed hollow and dotted."""
    fig, ax = plt.subplots(1, 2, figsize=style.figsize(2), sharey=True)
    for sub, shape, name in ((ax[0], "nvn", "n vs n"), (ax[1], "nv1", "n vs 1")):
        for p in GAME:
            sub.plot(ns, [poa[(shape, n, p)] for n in ns], **style.level_style(p), label=f"{LABEL[p]} (makespan)")
            sub.plot(ns, [poa[(shape, n, p, 'e')] for n in ns], color=style.LEVEL[p], marker=style.LEVEL_MARKER[p],
                     markerfacecolor="white", linestyle=":", label=f"{LABEL[p]} (mean elapsed)")
        sub.axhline(1, color=style.NEUTRAL["reference"], lw=style.LINE["axis"])
        sub.set_xlabel("group size n")
        sub.set_xticks(ns)
        sub.set_title(name)
        sub.grid()
    ax[0].set_ylabel("price of anarchy (policy / CENTRAL)")
    handles, labels = ax[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=3)
    fig.suptitle(title, fontsize=style.FONT["small"])
    fig.tight_layout()
    style.save(fig, path)


SENS_SWEEPS = [("tau", ["1L", "1.5L", "2L", "3L", "4L"], "3L"), ("w", ["1L", "2L", "4L"], "2L"),
               ("k", ["2", "5", "10", "20"], "10")]   # (parameter, values, the default)


def sensitivity(results, out, v):
    rows = ["| parameter | value | " + " | ".join(f"{LABEL[p]} vs RANDOM" for p in GAME) + " | " +
            " | ".join(f"{LABEL[p]} vs RANDOM-C" for p in GAME) + " | runs at the cap (RANDOM, others) |",
            "|---|---|" + "---|" * (2 * len(GAME) + 1)]
    curves = {}   # (parameter, policy, baseline) -> reductions in % over the parameter's values
    for name, values, _ in SENS_SWEEPS:
        for val in values:
            d = load(results, f"sens-{name}-{val}")
            by = d["by"]
            c1, c2 = [], []
            for p in GAME:
                r1, _ = reduction(by[p], by["random"])
                r2, _ = reduction(by[p], by["random-c"])
                curves.setdefault((name, p, "random"), []).append(r1)
                curves.setdefault((name, p, "random-c"), []).append(r2)
                c1.append(f"{r1:.1f} %")
                c2.append(f"{r2:.1f} %")
                v[f"sens_{name}_{val}_{p}_randomc"] = f"{r2:.1f} %"
            others = sum(by[p]["deadlocks"] for p in by if p != "random")
            shown = {"tau": d["params"]["tau"], "w": d["params"]["w"], "k": d["params"]["k"]}[name]
            rows.append(f"| {name} | {val} ({shown}) | " + " | ".join(c1) + " | " + " | ".join(c2) +
                        f" | {by['random']['deadlocks']}, {others} |")
            v[f"sens_{name}_{val}_others_deadlocks"] = str(others)
    d0 = load(results, "sens-k-10")
    sensitivity_plot(curves, f"{d0['params']['runs']} runs per point, seed {d0['params']['seed']}",
                     os.path.join(out, "sensitivity.png"))
    table = "\n".join(rows) + "\n\nParameters: 1 vs 1, defaults L=20, k=10, D=2, tau=3L, w=2L; " + \
        f"{d0['params']['runs']} runs per policy, seed {d0['params']['seed']}, cap {d0['params']['cap']}.\n"
    with open(os.path.join(out, "sensitivity.md"), "w") as f:
        f.write("# Sensitivity of the reductions\n\n" + table)
    v["sens_table"] = table


def sensitivity_plot(curves, runs, path):
    """One row per baseline, one panel per parameter; the levels a little apart along x so equal
    values stay visible; the paper's value a labelled star at the default (shaded)."""
    fig, ax = plt.subplots(2, 3, figsize=style.figsize(3, 6.4), sharey="row",
                           gridspec_kw={"width_ratios": [len(vals) + 1 for _, vals, _ in SENS_SWEEPS]})
    for r, base in enumerate(("random-c", "random")):
        for c, (name, values, default) in enumerate(SENS_SWEEPS):
            sub, xs = ax[r][c], range(len(values))
            at = values.index(default)
            sub.axvspan(at - 0.4, at + 0.4, color=style.NEUTRAL["alley"], zorder=0)
            for i, p in enumerate(GAME):
                dodge = (i - 1) * 0.09
                sub.plot([x + dodge for x in xs], curves[(name, p, base)], **style.level_style(p), label=LABEL[p])
                paper = PAPER_REDUCTIONS[p]   # at the right edge of the default's band, clear of the series
                sub.plot([at + 0.28], [paper], marker="*", markersize=11, color=style.LEVEL[p],
                         markeredgecolor=style.NEUTRAL["reference"], linestyle="none")
                sub.annotate(f"{paper:.1f}", (at + 0.28, paper), xytext=(7, -3), textcoords="offset points",
                             fontsize=style.FONT["small"], color=style.LEVEL[p])
            sub.set_xticks(list(xs))
            sub.set_xticklabels(values)
            sub.set_xlim(-0.5, len(values) - 0.5)
            sub.grid(axis="y")
            if r == 1:
                sub.set_xlabel(f"{name} (shaded: the default, {default})")
            if c == 0:
                sub.set_ylabel(f"reduction vs {LABEL[base]} (%)")
            sub.set_title(f"{name}, against {LABEL[base]}")
    handles, labels = ax[0][0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="*", markersize=11, color=style.NEUTRAL["alley"],
                              markeredgecolor=style.NEUTRAL["reference"], linestyle="none"))
    labels.append("the paper's value (at the defaults, against its random baseline), in the level's colour")
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=4)
    fig.suptitle("Sensitivity of the reduction of mean elapsed time: one parameter varied, the others at the "
                 f"defaults (1 vs 1, {runs})")
    fig.tight_layout()
    style.save(fig, path)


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
        tracks.setdefault(rid, {"g": g, "t": [], "c": [], "col": [], "te": []})   # in the trace's order
        tr = tracks[rid]
        tr["t"].append(int(r["slot"]))
        tr["c"].append(cell)
        tr["col"].append(int(r["collision"]))
        tr["te"].append(int(r["t_e"]))
    fig, ax = plt.subplots(figsize=style.figsize(2, 4.5))
    in_group = {"E": 0, "W": 0}
    for rid, tr in tracks.items():
        g = tr["g"]
        escaped = tr["c"][-1] == (L if g == "E" else -1)
        ax.step(tr["t"], tr["c"], where="post", color=style.group_colour(g, in_group[g]),
                linestyle="-" if g == "E" else style.WEST_DASH,
                label=f"robot {rid} ({g}, {'t_e ' + str(tr['te'][-1]) if escaped else 'not escaped'})")
        in_group[g] += 1
        ct = [t for t, c in zip(tr["t"], tr["col"]) if c]
        cc = [c for c, k in zip(tr["c"], tr["col"]) if k]
        ax.plot(ct, cc, "x", color=style.NEUTRAL["marker"], ms=7, zorder=3)
    ax.plot([], [], "x", color=style.NEUTRAL["marker"], ms=7, linestyle="none",
            label=f"collision ({sum(sum(1 for k in t['col'] if k) for t in tracks.values())})")
    ax.axhspan(-0.5, L - 0.5, color=style.NEUTRAL["alley"], zorder=0)
    ax.set_ylim(min(-1.5, min(min(t["c"]) for t in tracks.values()) - 0.5),
                max(L + 0.5, max(max(t["c"]) for t in tracks.values()) + 0.5))
    ax.set_xlim(0, max(max(t["t"]) for t in tracks.values()) + 1)
    cells = [c for c in range(L) if c % 5 == 0 or c == L - 1]   # as the SVG diagrams: the queues named
    ax.set_yticks([-1] + cells + [L])
    ax.set_yticklabels(["E queue, W out"] + [str(c) for c in cells] + ["W queue, E out"])
    ax.spines[["top", "right"]].set_visible(True)
    ax.set_xlabel("time slot")
    ax.set_ylabel("cell (shaded: the alley)")
    ax.set_title(f"space-time diagram: {meta['policy']} {meta['east']} vs {meta['west']}, L={L}, k={meta['k']}, "
                 f"seed={meta['seed']} run={meta['run']} (x = collision)", loc="left")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    style.save(fig, png_path)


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
