#!/usr/bin/env bash
# tools/size/size_table.py on the built images: the components' flash and static RAM add up to
# what avr-size says, every byte has a named component (none is "other"), and the big ones are
# there. usage: size_table_test.sh SOURCE_DIR FIRMWARE_DIR
set -euo pipefail
src="$1"; fw="$2"
fail() { echo "FAIL: $*" >&2; exit 1; }
for img in alley-robot alley-beacon; do
  elf="$fw/$img.elf"
  json="$(python3 "$src/tools/size/size_table.py" --json "$elf")"
  read -r flash ram < <(avr-size -A "$elf" | awk '$1 == ".text" { t = $2 } $1 == ".data" { d = $2 }
    $1 == ".bss" { b = $2 } $1 == ".noinit" { n = $2 } END { print t + d, d + b + n }')
  TABLE="$json" python3 - "$flash" "$ram" "$img" <<'PY' || fail "$img: see above"
import json, os, sys
flash, ram, img = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
t = json.loads(os.environ["TABLE"])
rows = {r["component"]: r for r in t["rows"]}
bad = []
log_text = t["total"].pop("log_text", 0)
if t["total"] != {"flash": flash, "ram": ram}:
    bad.append(f"total {t['total']} is not avr-size's flash {flash} B, static RAM {ram} B")
for k, want in (("flash", flash), ("ram", ram)):
    got = sum(r[k] for r in t["rows"])
    if got != want:
        bad.append(f"the rows' {k} adds up to {got} B, avr-size says {want} B")
if "other" in rows:
    bad.append(f"bytes without a component: {rows['other']}")
for c in ("game", "net: frames, flooding, messages", "CC2420 driver", "radio link", "robot app: motion", "hal",
          "libc, libgcc", "vectors, startup", "core: log, config, journal, timers"):
    if rows.get(c, {}).get("flash", 0) <= 0:
        bad.append(f"no flash for '{c}'")
if log_text < 1000:   # the log strings are in .alley_log, not in flash (cmake/log_section.ld)
    bad.append(f"only {log_text} B of log text in the ELF")
for b in bad:
    print(f"FAIL {img}: {b}", file=sys.stderr)
sys.exit(1 if bad else 0)
PY
done
# The table as ./alley bench prints it ends with the total; a missing ELF exits 2.
# (Captured first: grep -q stops reading at the match, and the writer's broken pipe would fail it.)
table="$(python3 "$src/tools/size/size_table.py" "$fw/alley-beacon.elf")"
grep -Eq "^total +$flash B +$ram B$" <<< "$table" \
  || fail "the printed table does not show avr-size's totals ($flash B, $ram B)"
log_text=$(avr-size -A "$fw/alley-beacon.elf" | awk '$1 == ".alley_log" { print $2 }')
grep -Eq "^log text, in the ELF only +$log_text B +not in flash" <<< "$table" || fail "no log text line ($log_text B)"
rc=0; python3 "$src/tools/size/size_table.py" "$fw/none.elf" 2> /dev/null || rc=$?
[[ $rc == 2 ]] || fail "a missing ELF exited $rc, expected 2"
echo "size table: ok"
