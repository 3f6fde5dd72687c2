#!/usr/bin/env python3
"""Every JSON file the host programs write parses, whatever text the user gave them: a scenario
whose name has quotes, backslashes, a tab, a control character and non-ASCII (with an attacker
and a fault, so that summary.json has every section), run from a directory whose path has them
too; a plain run whose firmware image lies at such a path (summary.json names the image); and
alley-model's summary.json. Each file is read with Python's json module; the name and the path
come back exactly, and summary.txt opens with the name.

usage: json_escaping_test.py --sim ALLEY_SIM --model ALLEY_MODEL --scenario 1v1.toml
                             --firmware-dir DIR --work DIR
"""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

# What a user may type into a scenario's name: TOML's escapes give the tab and the U+0001.
NAME = 'a "quoted" \\ name é\t\x01 ✓ \\u0041 </b>'
AWKWARD_DIR = 'dir "q" \\ é'


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def toml_string(text):
    """`text` as a TOML basic string."""
    out = []
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif c == "\t":
            out.append("\\t")
        elif ord(c) < 0x20 or ord(c) == 0x7F:
            out.append(f"\\u{ord(c):04X}")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'


def run(cmd):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{' '.join(map(str, cmd))} exited {p.returncode}: {p.stderr[-800:]}")


def load_every_json(out):
    """Every *.json under `out`, parsed (strictly: no NaN); at least summary.json."""
    files = sorted(out.rglob("*.json"))
    if out / "summary.json" not in files:
        fail(f"{out} has no summary.json")
    parsed = {}
    for f in files:
        try:
            parsed[f.name] = json.loads(f.read_text(encoding="utf-8"),
                                        parse_constant=lambda c: fail(f"{f}: {c} is not JSON"))
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            fail(f"{f} is not valid JSON: {e}")
    return parsed


def awkward_scenario(args, work):
    """1v1 renamed NAME, with a forging attacker and a fault, written into AWKWARD_DIR."""
    lines = Path(args.scenario).read_text(encoding="utf-8").splitlines()
    named = [f"name = {toml_string(NAME)}" if line.startswith("name =") else line for line in lines]
    if named == lines:
        fail(f"{args.scenario} has no name line")
    named += ["", "[[attacker]]", 'kind = "forge"', 'message = "state"', "at = 5.0", "count = 2"]
    path = work / AWKWARD_DIR / "awkward.toml"
    path.parent.mkdir(parents=True)
    path.write_text("\n".join(named) + "\n", encoding="utf-8")
    return path


def scenario_run(args, work):
    out = work / AWKWARD_DIR / "run"
    run([args.sim, "--scenario", awkward_scenario(args, work), "-q", "-o", out,
         "--fault", "kind=loss,at=1,for=0.5,p=0.5"])
    summary = load_every_json(out)["summary.json"]
    if summary.get("scenario") != NAME:
        fail(f"summary.json's scenario is {summary.get('scenario')!r}, not {NAME!r}")
    for key in ("robots", "assistance", "faults", "attacker", "attack_effect"):
        if not summary.get(key):
            fail(f"summary.json lacks {key}: {sorted(summary)}")
    text = (out / "summary.txt").read_text(encoding="utf-8")
    if not text.startswith(NAME + ": "):
        fail(f"summary.txt does not open with the name: {text[:120]!r}")
    print(f"ok scenario run: name {NAME!r} back from summary.json and summary.txt, "
          f"{len(summary['robots'])} robots, {len(summary['attacker'])} attacker, {len(summary['faults'])} fault")


def plain_run(args, work):
    image = work / AWKWARD_DIR / "robot image.elf"
    shutil.copyfile(Path(args.firmware_dir) / "alley-robot.elf", image)
    out = work / "plain"
    run([args.sim, "-n", "2", "--radio", "line", "-d", "0.2", "--firmware", image, "-q", "-o", out])
    nodes = load_every_json(out)["summary.json"]["nodes"]
    elfs = [n.get("elf") for n in nodes]
    if elfs != [str(image)] * 2:
        fail(f"summary.json's images are {elfs!r}, not {str(image)!r}")
    print(f"ok plain run: image path {str(image)!r} back from summary.json")


def model_run(args, work):
    out = work / AWKWARD_DIR / "model"
    run([args.model, "-r", "50", "-p", "nocomm,state", "-q", "-o", out])
    summary = load_every_json(out)["summary.json"]
    policies = [p["policy"] for p in summary["policies"]]
    if summary.get("tool") != "alley-model" or policies != ["nocomm", "state"]:
        fail(f"alley-model's summary.json: tool {summary.get('tool')!r}, policies {policies}")
    print("ok alley-model: summary.json parses")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--model", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--firmware-dir", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    work = Path(args.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scenario_run(args, work)
    plain_run(args, work)
    model_run(args, work)


if __name__ == "__main__":
    main()
