#!/usr/bin/env python3
"""alley-view: one run directory as one self-contained page, RUN_DIR/view.html (data inline, no
network: it opens from disk in any browser).

  ./alley view RUN_DIR [-o FILE]        (./alley sim --view: the run's view.html after the run)

On one time axis by slot (zoom with the wheel or the buttons, drag to pan, the slider or a click
to move the cursor, play/pause): the space-time diagram (cells against slots, one line per robot,
x = collision); the bodies in the alley at the cursor; a row per node with its radio (RF on, CCA
busy, frames sent: click one for its decoded fields and who received it), LED changes and UART
lines; per robot at the cursor: its information level, sensed distance, decision, elapsed time,
CPU awake and radio on up to the cursor. It reads summary.json, trace.csv, positions.csv,
uart.log, radio.csv, radio.pcap, cpu.csv and any node-ID.leds.csv (docs/view.md).

Exit status: 0 written; 1 the page cannot be written; 2 usage or a bad run directory (the file
and line named)."""
import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.append(os.path.join(HERE, os.pardir))
import radio_data  # noqa: E402
import run_data  # noqa: E402
from run_data import RunDirError  # noqa: E402
import version  # noqa: E402  (tools/version.py: --version)


def node_rows(summary, uart):
    """The page's rows: the robots in scenario order, the assistance node, any other node seen."""
    rows = [{"id": r["id"], "kind": "robot", "group": r.get("group", "?"), "level": r.get("level", "?"),
             "escaped": bool(r.get("escaped")), "escape_slot": r.get("escape_slot"), "elapsed": r.get("elapsed"), "collisions": r.get("collisions"),
             "cpu_awake": r.get("cpu_awake"), "radio_on": r.get("radio_on"), "runner": r.get("runner")}
            for r in summary["robots"]]
    beacon = summary.get("assistance", {}).get("id")
    if beacon is not None:
        rows.append({"id": beacon, "kind": "assistance"})
    seen = {r["id"] for r in rows}
    rows += [{"id": nid, "kind": "node"} for nid in sorted(uart) if nid not in seen]
    return rows


def collect(run_dir):
    """Everything the page shows, as one JSON-able object."""
    summary = run_data.read_summary(run_dir)
    ids = [r["id"] for r in summary["robots"]]
    params, trace = run_data.read_trace(run_dir, ids)
    positions, bumps = run_data.read_positions(run_dir, ids)
    uart = run_data.read_uart(run_dir)
    rows = node_rows(summary, uart)
    index = {str(r["id"]): k for k, r in enumerate(rows)}
    t_end = float(summary.get("simulated_s", 0)) or max((line[0] for n in uart.values() for line in n["lines"]),
                                                         default=0.0)
    radio = radio_data.radio_view(run_dir, index, t_end)
    rows += [{"id": name, "kind": "attacker"} for name in radio.pop("extra_nodes")]
    leds = run_data.read_leds(run_dir)
    cpu = run_data.read_cpu(run_dir)
    for r in rows:
        u = uart.get(r["id"], {"lines": [], "slots": {}, "degraded": {}, "chatty": 0})
        r["uart"], r["slots"], r["degraded"], r["chatty"] = u["lines"], u["slots"], u["degraded"], u["chatty"]
        r["leds"] = leds.get(r["id"], [])
        if r["kind"] == "robot":
            r["trace"], r["pos"], r["cpu"] = trace[r["id"]], positions[r["id"]], cpu.get(r["id"], [])
    return {"meta": {"name": summary.get("scenario", os.path.basename(run_dir)), "seed": summary.get("seed"),
                     "run": summary.get("run"), "slots": summary.get("slots"), "t_end": t_end,
                     "slot_s": run_data.SLOT_S, "cell_mm": run_data.CELL_MM, "L": int(params.get("L", 20)),
                     "k": params.get("k"), "policy": params.get("policy"), "security": summary.get("security"),
                     "all_escaped": summary.get("all_escaped"), "offset": run_data.game_slot_offset(uart, ids)},
            "rows": rows, "bumps": bumps, **radio}


def render(data):
    """The page: view.html.in with view.css, view.js and the data inlined."""
    def read(name):
        with open(os.path.join(HERE, name)) as f:
            return f.read()
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    title = f"alley-view: {data['meta']['name']}, seed {data['meta']['seed']}"
    return (read("view.html.in").replace("@TITLE@", title).replace("@CSS@", read("view.css"))
            .replace("@JS@", read("view.js")).replace("@DATA@", blob))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="alley-view", description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", metavar="RUN_DIR", help="a run's output directory (alley-sim -o DIR)")
    ap.add_argument("-o", "--out", metavar="FILE", help="the page to write (default RUN_DIR/view.html)")
    ap.add_argument("-q", "--quiet", action="store_true", help="no line on stderr")
    version.add_argument(ap, "alley-view")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.run_dir):
        print(f"alley-view: {a.run_dir}: not a directory (hint: a run's output, ./alley sim -o DIR)", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    try:
        page = render(collect(a.run_dir))
    except RunDirError as e:
        print(f"alley-view: {e}", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.run_dir, "view.html")
    tmp = out + ".tmp"
    try:
        with open(tmp, "w") as f:
            f.write(page)
        os.replace(tmp, out)
    except OSError as e:
        print(f"alley-view: {out}: cannot write: {e.strerror}", file=sys.stderr)
        return 1
    if not a.quiet:
        print(f"alley-view: {out} ({len(page.encode()) / 1e6:.1f} MB, {time.monotonic() - t0:.1f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
