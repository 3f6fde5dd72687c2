"""alley compare --stat: with sensor noise and radio loss, the firmware's mean elapsed time over
many seeds against the game model's Monte Carlo estimate, per information level.

For each level and seed it runs the robot firmware under simavr (alley-sim --scenario F --level L
--seed S, run 0: the game's random streams are those of alley-model's run with the same run seed
splitmix64(S)) and reads its trace.csv, summary.json and node logs. The model (alley-model) has no
sensor noise or radio loss: it is the ideal game, so it is run twice: once over many independent
runs (--model-runs, seed --model-seed) for its mean and 95 % CI, and once per firmware seed with
the same run seed (--trace), the "same-seed ideal model": where the firmware's trace differs from
it, noise or loss changed the course of that run. The report says, per level: the firmware's mean
+- 95 % CI (Student t), the model's mean +- CI, whether the two intervals overlap, the same-seed
model's mean and the paired difference, how many runs took another course, and what the
imperfections did (sensed distances misread, frames lost, slot messages missed), as a short
explanation. Output: a Markdown table on stdout, report.md and report.json in the work directory.
"""
import json
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from progress import Progress  # noqa: E402

# Two-sided 95 % Student t quantiles by degrees of freedom (beyond the table: the normal 1.96).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262,
       10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110,
       18: 2.101, 19: 2.093, 20: 2.086, 21: 2.080, 22: 2.074, 23: 2.069, 24: 2.064, 25: 2.060,
       26: 2.056, 27: 2.052, 28: 2.048, 29: 2.045, 30: 2.042, 40: 2.021, 60: 2.000, 120: 1.980}


def t95(df):
    if df <= 0:
        return float("nan")
    if df in T95:
        return T95[df]
    keys = sorted(T95)
    for lo, hi in zip(keys, keys[1:]):
        if lo < df < hi:
            return T95[lo] + (T95[hi] - T95[lo]) * (df - lo) / (hi - lo)
    return 1.96


def mean_ci(xs):
    n = len(xs)
    if n == 0:
        return dict(n=0, mean=None, ci95=None)
    m = sum(xs) / n
    if n == 1:
        return dict(n=1, mean=m, ci95=None)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return dict(n=n, mean=m, ci95=t95(n - 1) * sd / math.sqrt(n))


def parse_seeds(text):
    """'1-30', '1,2,5' or '1-3,7' -> [1, 2, 3, 7]."""
    seeds = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        m = re.fullmatch(r"(\d+)-(\d+)", part)
        if m:
            a, b = int(m.group(1)), int(m.group(2))
            if b < a:
                raise ValueError(f"seed range {part}: the end is below the start")
            seeds.extend(range(a, b + 1))
        elif part.isdigit():
            seeds.append(int(part))
        else:
            raise ValueError(f"'{part}' is neither a seed nor a range A-B")
    if not seeds:
        raise ValueError("no seeds")
    return seeds


def model_ids(robots):
    """alley-model --ids for a scenario's [[robot]] tables: each robot in scenario order as ID:GN,
    N its place in its group's queue (its `order`, by default the next of its group, as alley-sim
    numbers them), so the model's trace names and lists the robots as the firmware's trace.csv."""
    listed, next_place = [], {"E": 0, "W": 0}
    for r in robots:
        g = r.get("group", "E")
        listed.append(f"{r.get('id')}:{g}{r.get('order', next_place[g])}")
        next_place[g] += 1
    return ",".join(listed)


def model_args(p):
    """The alley-model options of a scenario's game: L, k, D, tau, w, the group sizes and --ids."""
    return ["-L", str(p["L"]), "-k", str(p["k"]), "-D", str(p["D"]), "--utility-end", str(p["tau"]),
            "--utility-width", str(p["w"]), "-e", str(p["east"]), "-w", str(p["west"]), "--ids", p["ids"]]


def read_trace(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("slot,"):
                continue
            s, rid, g, x, a, c, te = line.strip().split(",")
            rows.append((int(s), int(rid), g, int(x), int(a), int(c), int(te)))
    return rows


def per_robot_elapsed(rows):
    """t_e of each robot's last row: its escape time, or t_e so far if it did not escape."""
    last = {}
    for s, rid, g, x, a, c, te in rows:
        last[rid] = te
    return list(last.values())


def true_distances(rows, L, D):
    """What a noise-free ranger senses at the start of each slot, from the trace's own positions:
    {(slot, robot id): d}, d = cells to the nearest body ahead in the alley if within D, else 0."""
    by_slot = {}
    for s, v, g, x, a, c, te in rows:
        by_slot.setdefault(s, {})[v] = (g, x)
    out = {}
    for s, state in by_slot.items():
        cells = {v: (g, x if g == "E" else L - 1 - x) for v, (g, x) in state.items() if 0 <= x < L}
        for v, (g, x) in state.items():
            if x >= L or x < -1:
                continue   # escaped, or queued behind the head: no decision to check
            here = x if g == "E" else L - 1 - x   # the queue head stands in the virtual cell -1 / L
            ahead = [(c - here) if g == "E" else (here - c) for u, (gu, c) in cells.items() if u != v]
            ahead = [d for d in ahead if d > 0]
            d = min(ahead) if ahead else 0
            out[(s + 1, v)] = d if d <= D else 0
    return out


LOG_SLOT = re.compile(r"\bslot (\d+) x=(-?\d+) d=(\d+) a=(-?\d+) res=(\w+) te=(\d+)")


def firmware_run(a, p, level, seed, work):
    out = os.path.join(work, f"{level}-s{seed}")
    model_trace = os.path.join(out, "model-trace.csv")
    if a.report_only:   # the report again from the runs already in the work directory
        for f in ("trace.csv", "summary.json", "model-trace.csv"):
            if not os.path.isfile(os.path.join(out, f)):
                raise RuntimeError(f"--report-only: {out}/{f} is missing: run without --report-only first")
        return analyse_run(out, p, seed, model_trace)
    sim = [a.sim, "--scenario", a.scenario, "--level", level, "--seed", str(seed), "--run", "0", "-q",
           "--out", out, "--duration", str(4 * (p["cap"] + 4))]
    r = subprocess.run(sim, capture_output=True, text=True)
    # Exit 3: a robot did not escape by the slot cap (e.g. testbed-3-noisy, RANDOM-C, seed 9): a
    # run of the sample like any other (the model caps its runs too), not a failure.
    if r.returncode not in (0, 3):
        raise RuntimeError(f"alley-sim {level} seed {seed} failed ({r.returncode}): {r.stderr.strip()[-300:]}")
    m = [a.model, "-q", *model_args(p), "-s", str(seed), "-r", "1", "--cap", str(p["cap"]), "-p", level.lower(),
         "--trace", model_trace, "--trace-run", "0"]
    r2 = subprocess.run(m, capture_output=True, text=True)
    if r2.returncode != 0:
        raise RuntimeError(f"alley-model {level} seed {seed} failed: {r2.stderr.strip()}")
    return analyse_run(out, p, seed, model_trace)


def first_divergence(fw_rows, mo_rows, misread_at):
    """Why a run left the same-seed ideal model's course, from its first differing row:
    'misread' (the firmware sensed another distance than the bodies' positions give),
    'collision' (same move, other collision accounting: one robot counted a bump as a collision,
    the other as blocked: the known col/blk fragility of robot_behavior.hpp), 'decision' (another
    action from the same state: a state message or slot message missing, at the radio levels),
    'slot' (the robot's game slot count left the assistance node's: a slot skipped, its row
    missing), 'move' (same action, another position). None if the runs are identical."""
    for i in range(max(len(fw_rows), len(mo_rows))):
        f = fw_rows[i] if i < len(fw_rows) else None
        m = mo_rows[i] if i < len(mo_rows) else None
        if f == m:
            continue
        if f is None or m is None or f[:2] != m[:2]:
            return "slot", f or m
        if (f[0], f[1]) in misread_at:
            return "misread", f
        if f[4] != m[4]:
            return "decision", f
        if f[5] != m[5]:
            return "collision", f
        return "move", f
    return None, None


def analyse_run(out, p, seed, model_trace):
    fw_rows = read_trace(os.path.join(out, "trace.csv"))
    mo_rows = read_trace(model_trace)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    # Sensed distances the firmware logged against what a noise-free ranger would have read.
    truth = true_distances(fw_rows, p["L"], p["D"])
    decisions = slot_missed = 0
    misread_at = set()
    for rid in (r["id"] for r in summary["robots"]):
        with open(os.path.join(out, f"node-{rid}.log")) as f:
            for line in f:
                m_ = LOG_SLOT.search(line)
                if m_:
                    key = (int(m_.group(1)), rid)
                    if key in truth:
                        decisions += 1
                        if int(m_.group(3)) != truth[key]:
                            misread_at.add(key)
                elif "sync lost" in line:
                    slot_missed += 1
    rx_ok = sum(r["radio"]["rx_ok"] for r in summary["robots"])
    air = sum(r["radio"]["collisions"] for r in summary["robots"])   # frames lost to interference
    lost = sum(r["radio"]["link_losses"] + r["radio"]["below_sensitivity"] + r["radio"]["rx_crc_bad"]
               for r in summary["robots"])
    fw_el = per_robot_elapsed(fw_rows)
    mo_el = per_robot_elapsed(mo_rows)
    n_v = max(1, len(fw_el))
    cause, row = first_divergence(fw_rows, mo_rows, misread_at)
    # The true distances come from the robots' own x: once a robot's x left the world's
    # (position_mismatches), they are not the world's and the misread count means nothing.
    lost_track = summary.get("position_mismatches", 0) > 0
    return dict(seed=seed, dir=out, all_escaped=summary["all_escaped"],
                position_mismatches=summary.get("position_mismatches", 0),
                fw_mean=sum(fw_el) / n_v, model_mean=sum(mo_el) / max(1, len(mo_el)),
                same_course=fw_rows == mo_rows, divergence=cause,
                first_differing_row=",".join(map(str, row)) if row else None,
                fw_collisions=sum(r[5] for r in fw_rows) / n_v, model_collisions=sum(r[5] for r in mo_rows) / n_v,
                decisions=0 if lost_track else decisions, misread=0 if lost_track else len(misread_at), slot_missed=slot_missed, rx_ok=rx_ok, frames_lost=lost,
                air_collisions=air)


def model_batch(a, p, level, work):
    out = os.path.join(work, f"model-{level}")
    if a.report_only:
        if not os.path.isfile(os.path.join(out, "summary.json")):
            raise RuntimeError(f"--report-only: {out}/summary.json is missing")
        with open(os.path.join(out, "summary.json")) as f:
            got = json.load(f)["params"]
        want = dict(runs=a.model_runs, seed=a.model_seed, cap=p["cap"])
        if any(got[k] != v for k, v in want.items()):
            raise RuntimeError(f"--report-only: {out} was run with runs={got['runs']} seed={got['seed']} "
                               f"cap={got['cap']}, not {want}: give the same --model-runs/--model-seed/--cap")
        return read_batch(out)
    m = [a.model, "-q", *model_args(p), "-s", str(a.model_seed), "-r", str(a.model_runs), "--cap", str(p["cap"]),
         "-p", level.lower(), "-o", out, "-j", "1"]
    r = subprocess.run(m, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"alley-model batch {level} failed: {r.stderr.strip()}")
    return read_batch(out)


def read_batch(out):
    with open(os.path.join(out, "summary.json")) as f:
        pol = json.load(f)["policies"][0]
    return dict(runs=pol["runs"], mean=pol["mean_elapsed"]["mean"], ci95=pol["mean_elapsed"]["ci95"],
                deadlocks=pol["deadlocks"])


def fmt_ci(s, digits=1):
    if s["mean"] is None:
        return "-"
    ci = "?" if s["ci95"] is None else f"{s['ci95']:.{digits}f}"
    return f"{s['mean']:.{digits}f} ± {ci}"


def explain(level, fw, model, overlap, paired, runs, noise):
    n = len(runs)
    differ = sum(not r["same_course"] for r in runs)
    dec = sum(r["decisions"] for r in runs)
    mis = sum(r["misread"] for r in runs)
    lost = sum(r["frames_lost"] for r in runs)
    air = sum(r["air_collisions"] for r in runs)
    rx = sum(r["rx_ok"] for r in runs)
    missed = sum(r["slot_missed"] for r in runs)
    unfinished = sum(not r["all_escaped"] for r in runs)
    causes = [f"{differ}/{n} runs took another course than the same-seed ideal model"]
    if differ:
        tally = {}
        for r in runs:
            if r["divergence"]:
                tally[r["divergence"]] = tally.get(r["divergence"], 0) + 1
        causes[0] += " (first difference: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items())) + ")"
    if noise["ir_noise_mv"] > 0:
        causes.append(f"d misread in {mis} of {dec} decisions"
                      + (" (runs that kept their positions)" if any(r["position_mismatches"] for r in runs) else ""))
    if not noise["radio_ideal"] or noise["extra_loss"] > 0:
        causes.append(f"{100 * lost / max(1, lost + rx + air):.1f} % of frames lost on the links and "
                      f"{100 * air / max(1, lost + rx + air):.1f} % to collisions on air, {missed} slot messages missed")
    if level in ("RANDOM", "RANDOM-C", "NOCOMM"):
        causes.append("no state messages at this level: only the ranger and the slot clock matter")
    lost_track = sum(r["position_mismatches"] > 0 for r in runs)
    if lost_track:
        causes.append(f"in {lost_track} runs a robot's own x left the world's")
    if unfinished:
        causes.append(f"{unfinished} firmware runs did not finish (t_e at the end counted)")
    if model.get("deadlocks"):
        causes.append(f"{model['deadlocks']} model runs reached the cap")
    if overlap:
        head = "CIs overlap"
    elif fw["mean"] is None or model["mean"] is None:
        head = "no comparison"
    else:
        d = fw["mean"] - model["mean"]
        head = (f"firmware {'slower' if d > 0 else 'faster'} by {abs(d):.1f}; "
                f"paired difference to the same seeds {fmt_ci(paired)}")
        if differ == 0:
            head += "; every run matches its ideal-model run: the seeds sample the model's distribution unevenly"
    return "; ".join([head] + causes)


def run_stat(a, scenario_params):
    p = scenario_params(a.scenario, a.cap)   # with --cap: both sides' slot cap
    seeds = parse_seeds(a.seeds)
    levels = [l.strip().upper() for l in a.levels.split(",") if l.strip()]
    work = a.work
    os.makedirs(work, exist_ok=True)
    noise = dict(ir_noise_mv=p["noise"], radio_ideal=p["ideal"], extra_loss=p["extra_loss"])
    jobs = [(lv, s) for lv in levels for s in seeds]
    results = {lv: [] for lv in levels}
    batches = {}
    progress = Progress("alley compare --stat", len(jobs), "firmware runs", quiet=a.quiet)

    def one_run(lv, s):
        try:
            return firmware_run(a, p, lv, s, work)
        finally:
            progress.step(f"{lv} seed {s}")

    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = [(lv, pool.submit(model_batch, a, p, lv, work)) for lv in levels]
        runs = [(lv, pool.submit(one_run, lv, s)) for lv, s in jobs]
        for lv, f in futures:
            batches[lv] = f.result()
        for lv, f in runs:
            results[lv].append(f.result())
    progress.finish()
    report = dict(scenario=a.scenario, params={k: p[k] for k in ("L", "k", "D", "tau", "w", "east", "west", "cap")},
                  noise=noise, seeds=seeds, model_runs=a.model_runs, model_seed=a.model_seed,
                  metric="mean elapsed time per vehicle and run (slots, collisions priced at k)", levels=[])
    for lv in levels:
        rs = sorted(results[lv], key=lambda r: r["seed"])
        fw = mean_ci([r["fw_mean"] for r in rs])
        same = mean_ci([r["model_mean"] for r in rs])
        paired = mean_ci([r["fw_mean"] - r["model_mean"] for r in rs])
        mo = batches[lv]
        overlap = (fw["mean"] is not None and fw["ci95"] is not None and
                   abs(fw["mean"] - mo["mean"]) <= fw["ci95"] + mo["ci95"])
        report["levels"].append(dict(
            level=lv, firmware=fw, model=dict(n=mo["runs"], mean=mo["mean"], ci95=mo["ci95"], deadlocks=mo["deadlocks"]),
            overlap=overlap, same_seed_model=same, paired_difference=paired,
            runs_other_course=sum(not r["same_course"] for r in rs), runs_unfinished=sum(not r["all_escaped"] for r in rs),
            collisions_per_vehicle=dict(firmware=sum(r["fw_collisions"] for r in rs) / len(rs),
                                        same_seed_model=sum(r["model_collisions"] for r in rs) / len(rs)),
            decisions=sum(r["decisions"] for r in rs), d_misread=sum(r["misread"] for r in rs),
            frames_lost=sum(r["frames_lost"] for r in rs), frames_received=sum(r["rx_ok"] for r in rs),
            frames_lost_to_collisions=sum(r["air_collisions"] for r in rs),
            slot_messages_missed=sum(r["slot_missed"] for r in rs),
            runs_position_mismatch=sum(r["position_mismatches"] > 0 for r in rs),
            explanation=explain(lv, fw, mo, overlap, paired, rs, noise),
            first_divergence={c: sum(r["divergence"] == c for r in rs) for c in ("misread", "collision", "decision", "slot", "move")},
            runs=[{k: r[k] for k in ("seed", "fw_mean", "model_mean", "same_course", "divergence", "first_differing_row",
                                     "all_escaped", "position_mismatches", "misread", "frames_lost", "slot_missed")}
                  for r in rs]))
    md = markdown(report)
    with open(os.path.join(work, "report.json"), "w") as f:
        json.dump(report, f, indent=1)
    with open(os.path.join(work, "report.md"), "w") as f:
        f.write(md)
    print(md, end="")
    print(f"(report.md, report.json and the runs in {work})")
    return 0


def markdown(rep):
    n = rep["noise"]
    lines = [f"Scenario {os.path.basename(rep['scenario'])}: L={rep['params']['L']}, k={rep['params']['k']}, "
             f"{rep['params']['east']} E vs {rep['params']['west']} W; IR noise {n['ir_noise_mv']:g} mV, radio "
             f"{'ideal' if n['radio_ideal'] else 'non-ideal: a line of nodes, flooding'} (extra loss {n['extra_loss']:g}); firmware seeds "
             f"{rep['seeds'][0]}..{rep['seeds'][-1]} ({len(rep['seeds'])}), model {rep['model_runs']} runs "
             f"(seed {rep['model_seed']}), cap {rep['params']['cap']} slots. Mean elapsed time per vehicle (slots) ± 95 % CI.",
             "",
             "| level | firmware | model (ideal) | overlap | same-seed ideal model | firmware − same-seed | "
             "collisions/vehicle fw / model | explanation |",
             "|---|---|---|---|---|---|---|---|"]
    for l in rep["levels"]:
        c = l["collisions_per_vehicle"]
        lines.append(f"| {l['level']} | {fmt_ci(l['firmware'])} | {fmt_ci(l['model'], 2)} | "
                     f"{'yes' if l['overlap'] else 'NO'} | {fmt_ci(l['same_seed_model'])} | "
                     f"{fmt_ci(l['paired_difference'])} | {c['firmware']:.2f} / {c['same_seed_model']:.2f} | "
                     f"{l['explanation']} |")
    return "\n".join(lines) + "\n"
