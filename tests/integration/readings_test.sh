#!/usr/bin/env bash
# ./alley readings (tools/figures/readings.py): its quick mode runs and writes a well-formed table,
# figure and JSON; and one committed row of docs/figures/readings.json reproduces, cell for cell,
# from its committed command (the reading "k only in the payoffs", a reading alley-model has as
# an option of its own).
# Usage: readings_test.sh SOURCE_DIR ALLEY_MODEL WORK_DIR
set -euo pipefail
root="$1"; model="$2"; work="$3"
py=/usr/bin/python3; [[ -x "$py" ]] || py=python3
rm -rf "$work"; mkdir -p "$work"

"$py" "$root/tools/figures/readings.py" --model "$model" --quick --figures "$work/quick" -j 2 > "$work/quick.log"
"$py" - "$work/quick" <<'EOF'
import json, re, sys
d = sys.argv[1]
rows = json.load(open(f"{d}/readings.json"))["rows"]
table = [l for l in open(f"{d}/readings.md") if l.startswith("| ")]
assert table[0].startswith("| reading | baseline | NOCOMM (paper 37.8 %)"), table[0]
body = [l for l in table[1:] if not l.startswith("|---")]
main = [l for l in body if l.count("|") == 9]
assert len(main) == len(rows) >= 17, (len(main), len(rows))
cell = r"-?\d+\.\d ± \d+\.\d \([+-]\d+\.\d\) %"
for line, row in zip(main, rows):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    assert cells[0] == row["name"], (cells[0], row["name"])
    assert all(re.fullmatch(cell, c) for c in cells[2:5]), line
    assert re.fullmatch(r"\d+\.\d", cells[5]) and all(re.fullmatch(r"\d+\.\d ± \d+\.\d", c) for c in cells[6:8]), line
    assert f"{row['reduction']['state'][0]:.1f} ±" in cells[4], (line, row["reduction"])
names = [r["name"] for r in rows]
assert names[0] == "the contract" and sum(n.startswith("closest for ") for n in names) == 4, names
assert open(f"{d}/readings.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"
print(f"readings --quick: {len(rows)} rows, well formed")
EOF

"$py" "$root/tools/figures/readings.py" --model "$model" --figures "$root/docs/figures" -j 2 \
  --check "k only in the payoffs" > "$work/check.log" || { cat "$work/check.log"; exit 1; }
tail -n 1 "$work/check.log"
