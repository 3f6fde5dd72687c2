#!/usr/bin/env python3
"""An attacker in the simulator ([[attacker]], scenarios/attack-*.toml) against the fleet on
simavr: with security off each attack acts (summary.json "attacker" counts its frames) and its
effect shows (the trace, the robots' slot clocks or the outcome differ from the run without it);
the jammed fleets finish (testbed-3 and 3v3); bad [[attacker]] tables exit 2 naming file, line
and key. With security on (--keys), forging, replay and modification change nothing: the same
slot-by-slot trace as without the attacker (skipped, exit 77, while alley-sim has no --keys).

usage: attack_test.py --sim ALLEY_SIM --scenarios DIR --work DIR [--native] CASE
"""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

NOT_FINISHED = 3   # alley-sim: a robot had not escaped at the end


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


class Ctx:
    def __init__(self, args):
        self.sim, self.scen = args.sim, Path(args.scenarios)
        self.work = Path(args.work) / (args.case + (".native" if args.native else ""))
        self.native = ["--native"] if args.native else []
        shutil.rmtree(self.work, ignore_errors=True)
        self.work.mkdir(parents=True)

    def run(self, name, scenario, extra=(), expect=(0,)):
        out = self.work / name
        cmd = [self.sim, "--scenario", str(scenario), "-q", "--out", str(out), *self.native, *extra]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode not in expect:
            fail(f"{' '.join(cmd)} exited {p.returncode}, expected {expect}: {p.stderr[-800:]}")
        return out, json.loads((out / "summary.json").read_text())

    def scenario(self, name):
        return self.scen / f"{name}.toml"


def attacker(summary, i=0):
    if "attacker" not in summary:
        fail("summary.json has no 'attacker' section")
    return summary["attacker"][i]


def effect(summary):
    return [(r["clock_syncs"], r["clock_lost"], r["clock_takeovers"], r["slots_lost"], r["elapsed"])
            for r in summary["attack_effect"]]


def outcome(summary):
    return (summary["slots"], [(r["escape_slot"], r["elapsed"], r["collisions"]) for r in summary["robots"]])


def report(name, base_summary, summary):
    print(f"{name}: attacker {json.dumps(summary['attacker'])}")
    print(f"  outcome without: {outcome(base_summary)}  with: {outcome(summary)}")
    print(f"  robots' clocks (syncs, lost, take-overs, slots lost, elapsed): {effect(summary)}")


def baseline(ctx, base="testbed-3"):
    out, s = ctx.run("baseline", ctx.scenario(base))
    if "attacker" in s or "attack_effect" in s:
        fail("a run without [[attacker]] has an attacker section")
    return out, s


def differs(base_out, out):
    return (base_out / "trace.csv").read_text() != (out / "trace.csv").read_text()


def on_3v3(ctx, name):
    """The attack scenario `name` played by the 3v3 fleet: 3v3.toml with its [[attacker]] tables."""
    sc = ctx.scenario(name).read_text()
    path = ctx.work / f"{name}-3v3.toml"
    path.write_text(ctx.scenario("3v3").read_text() + "\n" + sc[sc.index("[[attacker]]"):])
    return path


def replay_clear_of_the_fleet(ctx):
    """3v3 with every frame replayed 0.5 s after it ended: in the same window, after the fleet's
    last frame (about 0.46 s in, the decision copies' round) and before the radios go off at 1 s.
    Replayed 2 ms after the frame, the copies (20 dBm) collide on air with the frames that
    follow it in the flood and the chains of decisions, whatever security does with them: which
    frames are lost then is the luck of the frames' timing, and any firmware change that moves a
    frame by a millisecond changes the game. Here security alone decides: it must drop them all."""
    path = on_3v3(ctx, "attack-replay-fast")
    text = path.read_text()
    if "delay = 0.002\n" not in text:
        fail(f"{path}: no 'delay = 0.002' in its [[attacker]] table")
    path.write_text(text.replace("delay = 0.002\n", "delay = 0.5\n"))
    return path


def case_forge(ctx, base="testbed-3", scenario=None):
    b_out, b = baseline(ctx, base)
    out, s = ctx.run("attack", scenario or ctx.scenario("attack-forge-slot"))
    report("forge", b, s)
    print(f"  trace {'differs' if differs(b_out, out) else 'the same'}")
    if attacker(s)["forged"] != 1:
        fail(f"not one forged frame: {attacker(s)}")
    # The forged slot message silences the assistance node: robots lose its clock, one takes over.
    if not any(r["clock_lost"] > 0 for r in s["attack_effect"]) or not any(r["clock_takeovers"] for r in s["attack_effect"]):
        fail(f"no robot lost the assistance node's clock: {effect(s)}")


def undisturbed(s, what):
    if not s["all_escaped"] or any(r["clock_lost"] or r["clock_takeovers"] for r in s["attack_effect"]):
        fail(f"{what} disturbed the game or its clock: {outcome(s)} {effect(s)}")


def case_replay_fast(ctx):
    # Every frame replayed 2 ms after it ended: the flood's duplicate filter drops the copies
    # (same origin, epoch and sequence number); the slot clock is not disturbed.
    b_out, b = baseline(ctx)
    out, s = ctx.run("attack", ctx.scenario("attack-replay-fast"))
    report("replay 2 ms", b, s)
    print(f"  trace {'differs' if differs(b_out, out) else 'the same'}")
    if attacker(s)["replayed"] < 100:
        fail(f"few frames replayed: {attacker(s)}")
    undisturbed(s, "replaying every frame 2 ms later")


def case_replay_late(ctx):
    # Replays of the assistance node's frames a minute later: the flood's duplicate filter takes
    # them for stale (their sequence numbers are far behind).
    b_out, b = baseline(ctx)
    out, s = ctx.run("attack", ctx.scenario("attack-replay"))
    report("replay 60 s", b, s)
    print(f"  trace {'differs' if differs(b_out, out) else 'the same'}")
    if attacker(s)["replayed"] < 20:
        fail(f"few frames replayed: {attacker(s)}")
    undisturbed(s, "replays a minute old")


def reboot_only(ctx):
    """attack-replay-reboot without its attacker: the same reboot."""
    sc = ctx.scenario("attack-replay-reboot").read_text()
    plain = ctx.work / "reboot-only.toml"
    plain.write_text(sc[: sc.index("[[attacker]]")])
    return plain


def case_replay_reboot(ctx):
    # The same reboot without the attacker, then with replays 18 s old arriving just after it.
    b_out, b = ctx.run("baseline", reboot_only(ctx))
    out, s = ctx.run("attack", ctx.scenario("attack-replay-reboot"))
    report("replay after a reboot", b, s)
    if attacker(s)["replayed"] < 20:
        fail(f"few frames replayed: {attacker(s)}")
    if not differs(b_out, out) or s["position_mismatches"] == 0:
        fail("the rebooted robot was not misled by the replayed slot message")


def case_replay_3v3(ctx):
    # Security off, 3v3: the same 2 ms replays of every frame. The duplicate filter drops them,
    # but each copy counts as a neighbour's forward and stops the origin's repeats, and the
    # doubled air time collides with the robots' own messages: frames collide at every robot,
    # states may be lost (the second copies win most back), and the game may change (the run
    # may not finish in its time) or hold. Measured and reported; security on keeps it as it was.
    b_out, b = baseline(ctx, "3v3")
    out, s = ctx.run("attack", on_3v3(ctx, "attack-replay-fast"), expect=(0, NOT_FINISHED))
    report("3v3, replay 2 ms", b, s)
    heard = [sum(r["states_heard"] for r in x["robots"]) for x in (b, s)]
    collided = [sum(r["radio"]["collisions"] for r in x["robots"]) for x in (b, s)]
    print(f"  states heard without: {heard[0]}  with: {heard[1]}; frames collided at the robots without: "
          f"{collided[0]}  with: {collided[1]}; trace {'differs' if differs(b_out, out) else 'the same'}")
    if attacker(s)["replayed"] < 100:
        fail(f"few frames replayed: {attacker(s)}")
    if collided[1] < 2 * collided[0] + 100:
        fail("replaying every frame 2 ms later did not crowd the air on 3v3: no more collisions")


def case_modify(ctx, base="testbed-3", scenario=None):
    b_out, b = baseline(ctx, base)
    out, s = ctx.run("attack", scenario or ctx.scenario("attack-modify"), expect=(0, NOT_FINISHED))
    report("modify", b, s)
    a = attacker(s)
    if a["modified"] < 20 or a["jammed_frames"] != a["modified"]:
        fail(f"slot messages not jammed and replaced: {a}")
    if not differs(b_out, out) or sum(r["clock_lost"] for r in s["attack_effect"]) < 3:
        fail(f"the modified slot messages changed nothing: {effect(s)}")


def finished(s, what):
    # The run ends (no deadlock) and every robot escaped; the slot clocks say what they lived through.
    if not s["all_escaped"]:
        fail(f"{what}: not every robot escaped: {outcome(s)}")


def case_jam_constant(ctx):
    b_out, b = baseline(ctx)
    out, s = ctx.run("attack", ctx.scenario("attack-jam-constant"))
    report("constant jam", b, s)
    a = attacker(s)
    if abs(a["jam_air_s"] - 60.0) > 0.01:
        fail(f"the jam was not on air for its 60 s: {a}")
    finished(s, "constant jam")
    if not differs(b_out, out) or not all(r["clock_lost"] for r in s["attack_effect"]):
        fail(f"the jam changed nothing: {effect(s)}")


def case_jam_reactive(ctx):
    _, b = baseline(ctx)
    out, s = ctx.run("attack", ctx.scenario("attack-jam-reactive"))
    report("reactive jam", b, s)
    a = attacker(s)
    if a["jammed_frames"] < 20 or a["matched"] != a["jammed_frames"]:
        fail(f"the assistance node's frames were not jammed: {a}")
    finished(s, "reactive jam")
    # The jam's effect is on the clocks: every robot loses the slot clock and one takes it over.
    # The game can ride through it unchanged (states and decisions go out twice): no trace check.
    if not all(r["clock_lost"] for r in s["attack_effect"]) or not any(r["clock_takeovers"] for r in s["attack_effect"]):
        fail(f"the robots did not run on their own clocks, one taking it over, while the assistance node "
             f"was jammed: {effect(s)}")


def case_jam_3v3(ctx):
    b_out, b = baseline(ctx, "3v3")
    out, s = ctx.run("attack", ctx.scenario("attack-jam-3v3"))
    report("3v3 jams", b, s)
    if attacker(s, 0)["jam_bursts"] < 1000 or attacker(s, 1)["jammed_frames"] < 20:
        fail(f"the jammers did not act: {s['attacker']}")
    finished(s, "3v3 jams")
    if not differs(b_out, out):
        fail("the jams changed nothing")


def case_jam_forever(ctx):
    # A reactive jam of the assistance node for the whole run: the run still ends at its limit
    # (exit 3), and the summary says why: no robot ever heard the slot clock.
    sc = ctx.scenario("attack-jam-reactive").read_text().replace("at = 20\nfor = 100\n", "")
    path = ctx.work / "jam-forever.toml"
    path.write_text(sc.replace("time_limit_s = 900", "time_limit_s = 120"))
    _, s = ctx.run("attack", path, expect=(NOT_FINISHED,))
    print(f"jam forever: {effect(s)} {attacker(s)}")
    if s["all_escaped"] or any(r["clock_syncs"] for r in s["attack_effect"]):
        fail(f"robots heard the jammed slot clock: {effect(s)}")


BAD_TABLES = [
    ('kind = "sniff"', 'attacker[0].kind', "is not one of"),
    ('kind = "forge"\nmessage = "hello"', 'attacker[0].message', "is not one of"),
    ('kind = "replay"\nfrom = 99', 'attacker[0].from', "no node has id 99"),
    ('kind = "modify"\nxor = 1', 'attacker[0].offset', "missing"),
    ('kind = "modify"\noffset = 16', 'attacker[0].xor', "give one of xor and value"),
    ('kind = "jam"\nmode = "constant"\nfrom = 254', 'attacker[0].from', "belongs to mode"),
    ('kind = "jam"\npower_dbm = 40', 'attacker[0].power_dbm', "out of range"),
    ('kind = "forge"\ndelay = 1', 'attacker[0].delay', "unknown key"),
    ('kind = "jam"\nposition = [1]', 'attacker[0].position', "must be [x, y]"),
]


def case_bad_tables(ctx):
    base = ctx.scenario("testbed-3").read_text()
    for i, (table, key, what) in enumerate(BAD_TABLES):
        path = ctx.work / f"bad-{i}.toml"
        path.write_text(base + "\n[[attacker]]\n" + table + "\n")
        line = base.count("\n") + 3   # the line of the table's first key
        p = subprocess.run([ctx.sim, "--scenario", str(path), "-q", "-d", "1"], capture_output=True, text=True)
        if p.returncode != 2:
            fail(f"{table!r}: exit {p.returncode}, expected 2")
        if str(path) not in p.stderr or key not in p.stderr or what not in p.stderr:
            fail(f"{table!r}: message lacks file, key or reason: {p.stderr.strip()}")
        if f"{path}:{line}" not in p.stderr and f"{path}:{line - 1}" not in p.stderr and table.count("\n") == 0:
            fail(f"{table!r}: message lacks the line: {p.stderr.strip()}")
    print(f"{len(BAD_TABLES)} bad tables: exit 2 with file, line and key")


def secured(ctx):
    """The demo fleet key file (alley-sim --keys)."""
    keys = ctx.scen / "keys" / "demo.toml"
    if not keys.exists():
        fail(f"{keys}: no such file")
    return keys


def security_drops(out):
    """Per robot log: the frames its security dropped, from its last "sec on ..." line."""
    drops = {}
    for log in sorted(out.glob("node-*.log")):
        lines = [l for l in log.read_text().splitlines() if " sec on " in l]
        if lines:
            drops[log.stem] = sum(int(f.split("=")[1]) for f in lines[-1].split(" sec on ")[1].split() if "=" in f)
    return drops


def case_secure(ctx, name, scenario, counter, minimum, base=None):
    keys = secured(ctx)
    b_out, b = ctx.run("baseline", base or ctx.scenario("testbed-3"), ["--keys", str(keys)])
    out, s = ctx.run("attack", scenario, ["--keys", str(keys)])
    report(f"secured, {name}", b, s)
    drops = security_drops(out)
    print(f"  frames dropped by security, per node: {drops}")
    if attacker(s)[counter] < minimum:
        fail(f"the attacker did not act: {attacker(s)}")
    if b_out.joinpath("radio.pcap").stat().st_size < 100:
        fail("the secured baseline captured nothing")
    # Nothing the attacker sent was taken: the slot clock held, positions agree, all escaped.
    if not s["all_escaped"] or s["position_mismatches"]:
        fail(f"with security on, {name} broke the game: {outcome(s)}, {s['position_mismatches']} mismatches")
    lost_without = [r["slots_lost"] for r in b["robots"]]
    if any(r["clock_lost"] or r["clock_takeovers"] for r in s["attack_effect"]) or \
            any(r["slots_lost"] > l for r, l in zip(s["attack_effect"], lost_without)):
        fail(f"with security on, {name} disturbed the slot clock: {effect(s)} (slots lost without: {lost_without})")
    same = not differs(b_out, out)
    print(f"  slot-by-slot trace {'the same as' if same else 'DIFFERS from'} the run without the attacker")
    if not same:
        fail(f"with security on, {name} changed the slot-by-slot trace")
    if not sum(drops.values()):
        fail("no node counted a dropped frame")


def case_secure_modify(ctx, base=None):
    # Only the integrity check: copies with one byte changed sent right after each original
    # (no jam: a jam destroys frames whatever security does).
    sc = (on_3v3(ctx, "attack-modify").read_text() if base else ctx.scenario("attack-modify").read_text())
    path = ctx.work / "modify-nojam.toml"
    path.write_text(sc.replace('type = "slot"\n', "") + "jam = false\n")
    case_secure(ctx, "modification", path, "modified", 20, base)


def case_secure_jam(ctx, name, scenario, base=None):
    # With security on a jam still destroys frames: the fleet does what it can without them and
    # the run ends with every robot out (no deadlock), as with security off.
    keys = secured(ctx)
    _, b = ctx.run("baseline", base or ctx.scenario("testbed-3"), ["--keys", str(keys)])
    _, s = ctx.run("attack", scenario, ["--keys", str(keys)])
    report(f"secured, {name}", b, s)
    if not any(a["jam_bursts"] or a["jammed_frames"] for a in s["attacker"]):
        fail(f"the jammer did not act: {s['attacker']}")
    finished(s, f"secured, {name}")


CASES = {
    "forge": case_forge,
    "replay-fast": case_replay_fast,
    "replay-late": case_replay_late,
    "replay-reboot": case_replay_reboot,
    "modify": case_modify,
    "jam-constant": case_jam_constant,
    "jam-reactive": case_jam_reactive,
    "jam-3v3": case_jam_3v3,
    "jam-forever": case_jam_forever,
    "bad-tables": case_bad_tables,
    "secure-forge": lambda c: case_secure(c, "forging", c.scenario("attack-forge-slot"), "forged", 1),
    "secure-replay": lambda c: case_secure(c, "replay", c.scenario("attack-replay-fast"), "replayed", 100),
    "secure-replay-reboot": lambda c: case_secure(c, "replay after a reboot", c.scenario("attack-replay-reboot"),
                                                  "replayed", 20, reboot_only(c)),
    "secure-modify": case_secure_modify,
    "secure-replay-late": lambda c: case_secure(c, "replay a minute later", c.scenario("attack-replay"), "replayed", 20),
    "secure-jam-constant": lambda c: case_secure_jam(c, "constant jam", c.scenario("attack-jam-constant")),
    "secure-jam-reactive": lambda c: case_secure_jam(c, "reactive jam", c.scenario("attack-jam-reactive")),
    "secure-jam-3v3": lambda c: case_secure_jam(c, "3v3 jams", c.scenario("attack-jam-3v3"), c.scenario("3v3")),
    "forge-3v3": lambda c: case_forge(c, "3v3", on_3v3(c, "attack-forge-slot")),
    "replay-3v3": case_replay_3v3,
    "modify-3v3": lambda c: case_modify(c, "3v3", on_3v3(c, "attack-modify")),
    "secure-forge-3v3": lambda c: case_secure(c, "forging", on_3v3(c, "attack-forge-slot"), "forged", 1,
                                              c.scenario("3v3")),
    "secure-replay-3v3": lambda c: case_secure(c, "replay", replay_clear_of_the_fleet(c), "replayed", 100,
                                               c.scenario("3v3")),
    "secure-modify-3v3": lambda c: case_secure_modify(c, c.scenario("3v3")),
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--scenarios", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--native", action="store_true", help="every node the firmware built for the host")
    ap.add_argument("case", choices=sorted(CASES))
    args = ap.parse_args()
    CASES[args.case](Ctx(args))
    print("ok")


if __name__ == "__main__":
    main()
