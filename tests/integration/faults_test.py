#!/usr/bin/env python3
"""Fault injection end to end: alley-sim runs a scenario with [[fault]] tables or --fault and the
node logs, positions and summary show each fault happen as specified (not the game's outcome).

usage: faults_test.py --sim ALLEY_SIM --scenarios DIR --work DIR [--native] CASE
"""
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

from sim_case import check, node_lines, run_case




# alley-sim's exit code when a robot had not escaped at the end (alley-sim --help): these runs
# are short spans of a game, so that is how they end.
NOT_FINISHED = 3


class Run:
    def __init__(self, args, name, faults_toml="", extra=(), duration=20, base="1v1.toml", expect_rc=NOT_FINISHED):
        self.dir = Path(args.work) / name
        shutil.rmtree(self.dir, ignore_errors=True)
        self.dir.mkdir(parents=True)
        scenario = self.dir / "scenario.toml"
        scenario.write_text((Path(args.scenarios) / base).read_text() + "\n" + faults_toml)
        cmd = [args.sim, "--scenario", str(scenario), "-d", str(duration), "-q", "--out", str(self.dir / "out")]
        if args.native:
            cmd.append("--native")
        cmd += list(extra)
        self.proc = subprocess.run(cmd, capture_output=True, text=True)
        check(self.proc.returncode == expect_rc,
              f"{' '.join(cmd)}: exit {self.proc.returncode} (want {expect_rc}): {self.proc.stderr[-2000:]}")
        self.out = self.dir / "out"

    def lines(self, node):
        """(seconds, text) of node-ID.log."""
        return node_lines(self.out, node)

    def banners(self, node):
        return [(t, x) for t, x in self.lines(node) if x.startswith("alley ") and " reset=" in x]

    def summary(self):
        return json.loads((self.out / "summary.json").read_text())


def reset_cause(banner):
    return re.search(r" reset=(\S+)", banner).group(1)


def case_reset(args):
    # One from the scenario file, one from the command line.
    r = Run(args, "reset", '[[fault]]\nkind = "reset"\nnode = 1\nat = 6.5\n',
            extra=["--fault", "kind=reset,node=2,at=9.25"], duration=14)
    for node, at in ((1, 6.5), (2, 9.25)):
        b = r.banners(node)
        check(len(b) == 2, f"node {node}: {len(b)} banners, want the power-on one and one after the reset: {b}")
        check(reset_cause(b[0][1]) == "power-on", f"node {node}: first banner {b[0]}")
        check(reset_cause(b[1][1]) == "external", f"node {node}: banner after the reset: {b[1]}")
        check(at <= b[1][0] < at + 0.05, f"node {node}: reset at {at} s, its banner at {b[1][0]} s")
    faults = r.summary()["faults"]
    check(faults == [{"kind": "reset", "node": 1, "at": 6.5, "for": None},
                     {"kind": "reset", "node": 2, "at": 9.25, "for": None}], f"summary.json faults: {faults}")


def case_power(args):
    r = Run(args, "power", '[[fault]]\nkind = "power"\nnode = 2\nat = 5\nfor = 4\n', duration=14)
    lines = r.lines(2)
    off = [(t, x) for t, x in lines if 5.0 < t < 9.0]
    check(not off, f"node 2 logged while powered off: {off[:3]}")
    check(any(t < 5.0 for t, _ in lines), "node 2 logged nothing before the power cut")
    b = r.banners(2)
    check(len(b) == 2 and reset_cause(b[1][1]) == "power-on" and 9.0 <= b[1][0] < 9.05,
          f"node 2: banners {b}, want a power-on one just after 9 s")
    after = [t for t, _ in lines if t >= 9.0]
    check(after and min(after) == b[1][0], "node 2: the first line after power-on is not its banner")
    check(r.summary()["faults"] == [{"kind": "power", "node": 2, "at": 5, "for": 4}], "summary.json faults")
    check([t for t, x in lines if t > 9.0 and x.startswith("sync slot")], "node 2's radio is dead after power-on")
    # Its neighbour ran on.
    check(any(5.0 < t < 9.0 for t, _ in r.lines(1)), "node 1 was silent while node 2 was off")
    # No `for`: off to the end of the run.
    r = Run(args, "power-for-good", extra=["--fault", "kind=power,node=1,at=3"], duration=10)
    late = [(t, x) for t, x in r.lines(1) if t > 3.0]
    check(not late, f"node 1, powered off for good at 3 s, logged {late[:3]}")
    check(r.summary()["faults"] == [{"kind": "power", "node": 1, "at": 3, "for": None}], "summary.json faults")


def case_brownout(args):
    r = Run(args, "brownout", extra=["--fault", "kind=brownout,node=1,at=4"], duration=8)
    b = r.banners(1)
    check(len(b) == 2 and reset_cause(b[1][1]) == "brown-out" and 4.01 <= b[1][0] < 4.06,
          f"node 1: banners {b}, want a brown-out one 10 ms after 4 s")


def case_hang(args):
    r = Run(args, "hang", '[[fault]]\nkind = "hang"\nnode = 254\nat = 40.0\n', duration=46)
    lines = r.lines(254)
    hung = [t for t, x in lines if x == "hanging"]
    check(len(hung) == 1 and 40.0 <= hung[0] < 40.05, f"node 254: 'hanging' at {hung}, want once at 40 s")
    b = r.banners(254)
    check(len(b) == 2 and reset_cause(b[1][1]) == "watchdog", f"node 254: banners {b}, want a watchdog reset")
    check(1.7 < b[1][0] - hung[0] < 2.1, f"watchdog reset {b[1][0] - hung[0]:.3f} s after the hang, want ~1.9 s")
    silent = [(t, x) for t, x in lines if hung[0] < t < b[1][0]]
    check(not silent, f"node 254 logged while hung: {silent[:3]}")


def case_loss(args):
    r = Run(args, "loss", '[[fault]]\nkind = "loss"\np = 1.0\nat = 10\nfor = 12\n', duration=26)
    for node in (1, 2):
        lost = [t for t, x in r.lines(node) if x.startswith("sync lost")]
        check(lost and all(10.0 < t for t in lost), f"robot {node}: 'sync lost' at {lost}, want after 10 s only")
        synced = [t for t, x in r.lines(node) if x.startswith("sync slot")]
        check(not [t for t in synced if 10.3 < t < 22.0], f"robot {node} heard the beacon in the loss window")
        check(any(t > 22.0 for t in synced), f"robot {node} never heard the beacon again after the window")
    radio = r.summary()["robots"][0]["radio"]
    check(radio["link_losses"] > 0, f"no link losses counted: {radio}")


def case_loss_reproducible(args):
    fault = ["--fault", "kind=loss,model=gilbert,p_bad=0.2,p_good=0.3,at=2"]
    a = Run(args, "loss-gilbert-a", extra=fault, duration=20)
    b = Run(args, "loss-gilbert-b", extra=fault, duration=20)
    c = Run(args, "loss-gilbert-c", extra=fault + ["--seed", "9"], duration=20)
    ua, ub = (a.out / "uart.log").read_text(), (b.out / "uart.log").read_text()
    check(ua == ub, "same seed, same faults: the logs differ")
    check(ua != (c.out / "uart.log").read_text(), "another seed, the same logs")
    losses = sum(rb["radio"]["link_losses"] for rb in a.summary()["robots"])
    check(losses > 0, "a Gilbert-Elliott channel at 40 % loss lost nothing")


def hb_spacing(lines, after):
    t = [tt for tt, x in lines if re.fullmatch(r"hb \d+", x) and tt > after]
    check(len(t) >= 6, f"too few heartbeats: {t}")
    return (t[-1] - t[0]) / (len(t) - 1)


def case_crystal(args):
    r = Run(args, "crystal", '[[fault]]\nkind = "crystal"\nnode = 1\nppm = 20000\nat = 3\n', duration=14)
    fast, normal = hb_spacing(r.lines(1), 4.0), hb_spacing(r.lines(2), 4.0)
    check(abs(normal - 1.0) < 1e-4, f"node 2's heartbeat every {normal:.6f} s, want 1 s")
    check(abs(fast - 1.0 / 1.02) < 1e-4, f"node 1's heartbeat every {fast:.6f} s, want {1 / 1.02:.6f} s (+20000 ppm)")


def positions(run, robot_id):
    rows = (run.out / "positions.csv").read_text().splitlines()[1:]
    return [(float(t), float(x)) for t, r, x, _, _ in (row.split(",") for row in rows) if int(r) == robot_id]


def case_wheel(args):
    r = Run(args, "wheel", '[[fault]]\nkind = "wheel"\nnode = 1\nmode = "stall"\nat = 0\n', duration=40)
    xs = {x for _, x in positions(r, 1)}
    check(len(xs) == 1, f"robot 1's wheels stalled, but its body moved: {sorted(xs)[:5]}")
    moves = [x for _, x in r.lines(1) if re.match(r"slot \d+ x=\d+ .* a=1 ", x)]
    check(moves, "robot 1 never drove (no 'a=1' slot record): the stall was not tested")
    others = {x for _, x in positions(r, 2)}
    check(len(others) > 1, "robot 2 (no fault) did not move either")


def d_values(run, node):
    return [int(m.group(1)) for _, x in run.lines(node) for m in [re.match(r"slot \d+ x=-?\d+ d=(-?\d+) ", x)] if m]


def case_ir(args):
    clear = Run(args, "ir-none", duration=30)
    stuck = Run(args, "ir-stuck", '[[fault]]\nkind = "ir"\nnode = 1\nmode = "stuck"\nmv = 2600\n', duration=30)
    d_clear, d_stuck = d_values(clear, 1), d_values(stuck, 1)
    check(d_clear and d_stuck, f"no slot records: {d_clear} {d_stuck}")
    check(len(set(d_stuck)) == 1, f"robot 1's ranger stuck, yet its d= changed: {d_stuck}")
    check(d_stuck[0] != max(d_clear), f"a ranger stuck at 2.6 V reads as the clear alley: {d_stuck} vs {d_clear}")


def case_bumper(args):
    # Pressed at 10 s, in the movement phase of game slot 1 (8-12 s): the robot takes it for a
    # collision; without the fault the same slot is a clean move.
    clear = Run(args, "bumper-none", duration=14)
    r = Run(args, "bumper", '[[fault]]\nkind = "bumper"\nnode = 1\nend = "front"\npressed = true\nat = 10\nfor = 20\n',
            duration=14)
    def slot1(run):
        recs = [x for _, x in run.lines(1) if x.startswith("slot 1 x=")]
        check(len(recs) == 1, f"robot 1's slot 1 records: {recs}")
        return recs[0]
    check(" res=ok " in slot1(clear), f"without the fault: {slot1(clear)}")
    check(" res=col " in slot1(r), f"robot 1's front bumper pressed at 10 s, its slot 1: {slot1(r)}")


def case_options(args):
    # Options the bare --nodes path had, in a scenario run.
    r = Run(args, "options", extra=["--uart", "1@3:info", "--corrupt-eeprom", "2", "--link-loss", "254:1:1",
                                    "--link-loss", "2:1:1"], duration=14)
    b1 = r.banners(1)
    check(len(b1) == 2 and 3.0 <= b1[1][0] < 3.1, f"--uart 1@3:info: node 1's banners {b1}")
    check(" cfg=default" in r.banners(2)[0][1], f"--corrupt-eeprom 2: {r.banners(2)[0]}")
    check(not [x for _, x in r.lines(1) if x.startswith("sync slot")], "--link-loss 254:1:1 2:1:1: robot 1 synced")
    check([x for _, x in r.lines(2) if x.startswith("sync slot")], "robot 2 (no link loss) never synced")
    check([x for _, x in r.lines(254) if x.startswith("slot ")], "the beacon ran no slots")
    e = Run(args, "extra-loss", extra=["--extra-loss", "1"], duration=10)
    for node in (1, 2):
        check(not [x for _, x in e.lines(node) if x.startswith("sync slot")], f"--extra-loss 1: robot {node} synced")


def case_errors(args):
    bad = Run(args, "bad-node", extra=["--fault", "kind=hang,node=9,at=1"], expect_rc=2)
    check("--fault 'kind=hang,node=9,at=1': node: no node has id 9" in bad.proc.stderr, bad.proc.stderr)
    bad = Run(args, "bad-key", '[[fault]]\nkind = "reset"\nnode = 1\nat = 2\nfor = 3\n', expect_rc=2)
    check(re.search(r"scenario\.toml:\d+: fault\[0\]\.for: unknown key for kind = \"reset\"", bad.proc.stderr),
          bad.proc.stderr)
    bad = Run(args, "bad-value", extra=["--fault", "kind=loss,p=2"], expect_rc=2)
    check("--fault 'kind=loss,p=2': p: 2 is out of range [0, 1]" in bad.proc.stderr, bad.proc.stderr)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}



if __name__ == "__main__":
    sys.exit(run_case(__doc__, CASES))
