"""The report of ./alley faults (tools/faults/alley_faults.py): one row per run from its
summary.json, the means per fault and level beside the fault-free runs', the Markdown page
and its figure (matplotlib, Agg: no display needed)."""
import os
import sys

ROW_FIELDS = ["fault", "spec", "level", "seed", "exit", "robots", "escaped", "elapsed_sum", "collisions",
              "slots_lost", "frames", "resets"]


def run_row(run, rc, summary):
    """One run's figures from its summary.json (run: fault name, spec, level, seed)."""
    name, spec, level, seed = run
    robots = summary.get("robots", [])
    escaped = [r for r in robots if r.get("escaped")]
    resets = sum(max(0, len(r.get("resets", [])) - 1) for r in robots)
    resets += max(0, len(summary.get("assistance", {}).get("resets", [])) - 1)
    return {"fault": name, "spec": spec, "level": level, "seed": seed, "exit": rc, "robots": len(robots),
            "escaped": len(escaped), "elapsed_sum": sum(r["elapsed"] for r in escaped),
            "collisions": sum(r.get("collisions", 0) for r in robots),
            "slots_lost": sum(r.get("slots_lost", 0) for r in robots),
            "frames": sum(r.get("radio", {}).get("tx_frames", 0) for r in robots), "resets": resets}


def cell(rows):
    """The means of one fault and level over its runs."""
    n = len(rows)
    robots = sum(r["robots"] for r in rows)
    escaped = sum(r["escaped"] for r in rows)
    per_run = lambda k: sum(r[k] for r in rows) / n if n else float("nan")
    return {"runs": n, "finished": sum(1 for r in rows if r["exit"] == 0),
            "escaped_pct": 100.0 * escaped / robots if robots else float("nan"),
            "elapsed": sum(r["elapsed_sum"] for r in rows) / escaped if escaped else float("nan"),
            "collisions": per_run("collisions"), "slots_lost": per_run("slots_lost"), "frames": per_run("frames"),
            "resets": per_run("resets")}


def cells(results, faults, levels):
    """{(fault, level): cell} for the fault-free runs and every fault."""
    out = {}
    for name in ["none"] + [n for n, _ in faults]:
        for level in levels:
            out[(name, level)] = cell([r for r in results if r["fault"] == name and r["level"] == level])
    return out


def fmt(v, unit=""):
    return "-" if v != v else f"{v:.1f}{unit}"


def table(c, faults, levels):
    lines = ["| fault | level | runs (finished) | robots escaped | mean elapsed (slots) | collisions per run | "
             "slots lost per run | frames sent per run | resets per run |",
             "|---|---|---|---|---|---|---|---|---|"]
    for level in levels:
        b = c[("none", level)]
        lines.append(f"| none (fault-free) | {level} | {b['runs']} ({b['finished']}) | {fmt(b['escaped_pct'], ' %')} | "
                     f"{fmt(b['elapsed'])} | {fmt(b['collisions'])} | {fmt(b['slots_lost'])} | {fmt(b['frames'])} | "
                     f"{fmt(b['resets'])} |")
    for name, _ in faults:
        for level in levels:
            x, b = c[(name, level)], c[("none", level)]
            both = lambda k, unit="": f"{fmt(x[k], unit)} ({fmt(b[k], unit)})"
            lines.append(f"| `{name}` | {level} | {x['runs']} ({x['finished']}) | {both('escaped_pct', ' %')} | "
                         f"{both('elapsed')} | {both('collisions')} | {both('slots_lost')} | {both('frames')} | "
                         f"{both('resets')} |")
    return "\n".join(lines)


def figure(path, c, faults, levels):
    """Two panels per fault and level: robots escaped (%), mean elapsed time against fault-free."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "common"))
    import figure_style as style   # tools/common/figure_style.py: the one figure style
    plt = style.use()
    names = ["none"] + [n for n, _ in faults]
    fig, axes = plt.subplots(1, 2, figsize=(min(style.MAX_WIDTH_IN, max(7.0, 1.1 * len(names) + 3)),
                                            style.HEIGHT_IN + 0.2))
    width = 0.8 / max(1, len(levels))
    for j, level in enumerate(levels):
        xs = [i + (j - (len(levels) - 1) / 2) * width for i in range(len(names))]
        colour = style.LEVEL.get(level.lower(), style.SERIES[j % len(style.SERIES)])
        axes[0].bar(xs, [c[(n, level)]["escaped_pct"] for n in names], width, label=level, color=colour)
        base = c[("none", level)]["elapsed"]
        axes[1].bar(xs, [c[(n, level)]["elapsed"] / base if base == base and base else float("nan")
                         for n in names], width, label=level, color=colour)
    axes[0].set_ylabel("robots escaped (%)")
    axes[0].set_ylim(0, 105)
    axes[1].set_ylabel("mean elapsed time / fault-free")
    axes[1].axhline(1.0, color=style.NEUTRAL["reference"], linewidth=style.LINE["axis"])
    for ax in axes:
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=40, ha="right")
        ax.grid(axis="y")
        ax.set_axisbelow(True)
    axes[1].legend(title="level", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    style.save(fig, path)


PAGE = """# The fleet under faults

This page is written by `./alley faults` (`tools/faults/alley_faults.py`): do not edit it by hand,
run the command again. It ran:

<!-- doc-test: skip: the page's own run, {runs} runs of 12 s to minutes on 2 cores (README's ./alley faults examples run in the doc test) -->
```sh
{command}
```

that is {runs} runs of `{scenario}` ({runner}): every fault below at the levels {levels} and seeds
{seeds}, each `alley-sim --scenario {scenario} --level L --seed S --fault SPEC -q --out DIR`, and the
same levels and seeds without a fault (the reference, in brackets in each row). {failed}

| fault | `--fault` spec (alley-sim) |
|---|---|
{specs}

Per fault and level, over its runs: the robots that escaped (of all robots of all runs); the mean
elapsed time of those that escaped (slots, collisions priced at k, as the game counts them);
collisions, game slots lost to re-sync (a robot's slot records that skipped or repeated a slot
before its escape: `slots_lost` in summary.json) and radio frames the robots sent, per run; and
the resets per run (boots after the power-on, robots and assistance node: `resets` in
summary.json). "finished": runs in which every robot escaped (alley-sim exit 0; exit 3 is a run
that did not finish, counted as a result).

{table}

![robots escaped and mean elapsed time per fault and level]({figure})

The runs and their outputs are in the work directory (`results.csv`: one row per run).
"""


def write(out, argv, a, faults, levels, seeds, results):
    c = cells(results, faults, levels)
    fig_path = os.path.splitext(out)[0] + ".svg"
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    figure(fig_path, c, faults, levels)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    rel = os.path.relpath(os.path.abspath(a.scenario), root)
    scenario = a.scenario if rel.startswith("..") else rel
    not_done = sum(1 for r in results if r["exit"] != 0)
    failed = (f"{not_done} of the {len(results)} runs did not finish (a robot had not escaped at the time limit or the slot cap)."
              if not_done else f"Every one of the {len(results)} runs finished.")
    seed_text = f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ",".join(map(str, seeds))
    page = PAGE.format(command=" ".join(argv), runs=len(results), scenario=scenario,
                       runner="under simavr" if a.simavr else "native nodes", levels=", ".join(levels),
                       seeds=seed_text, failed=failed, specs="\n".join(f"| `{n}` | `{s}` |" for n, s in faults),
                       table=table(c, faults, levels), figure=os.path.basename(fig_path))
    with open(out, "w") as f:
        f.write(page)
