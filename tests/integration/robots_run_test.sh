#!/usr/bin/env bash
# One scenario end to end on the robot firmware: outputs exist and say what happened.
# usage: robots_run_test.sh ALLEY_SIM SCENARIO_DIR WORK_DIR
set -euo pipefail
sim="$1"; scen="$2"; work="$3"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
"$sim" --scenario "$scen/1v1.toml" --level STATE --seed 3 -q --out "$work/run" > "$work/table.txt"
for f in summary.json summary.txt trace.csv space-time.svg positions.svg radio.pcap uart.log node-1.log node-2.log node-254.log; do
  [[ -s "$work/run/$f" ]] || fail "missing or empty $f"
done
grep -q "all escaped" "$work/table.txt" || fail "not every robot escaped: $(cat "$work/table.txt")"
head -2 "$work/run/trace.csv" | tail -1 | grep -qx "slot,robot,group,x,action,collision,t_e" || fail "trace header"
grep -q '^0,1,E,-1,0,0,0$' "$work/run/trace.csv" || fail "slot 0 row of robot 1"
# Each robot escapes exactly once, at x = L, and logs its escape and the radio going off.
for id in 1 2; do
  [[ $(grep -c "escaped slot" "$work/run/node-$id.log") == 1 ]] || fail "robot $id escape line"
  grep -q "radio off for good" "$work/run/node-$id.log" || fail "robot $id radio not powered down"
done
# The space-time diagrams: one track per robot (E and W), a cross per collision in the trace.
[[ $(grep -c 'class="track E" data-robot="1"' "$work/run/space-time.svg") == 1 ]] || fail "space-time.svg: E track"
[[ $(grep -c 'class="track W" data-robot="2"' "$work/run/space-time.svg") == 1 ]] || fail "space-time.svg: W track"
cols=$(awk -F, 'NR > 2 && $6 > 0' "$work/run/trace.csv" | wc -l)
[[ $(grep -c 'class="collision"' "$work/run/space-time.svg") == "$cols" ]] || fail "space-time.svg: collision marks"
[[ $(grep -c 'class="track [EW]" data-robot="[12]"' "$work/run/positions.svg") == 2 ]] || fail "positions.svg: tracks"
slots=$(awk -F, 'NR > 2 {print $1}' "$work/run/trace.csv" | sort -n | tail -1)
[[ $(grep -c 'class="slot"' "$work/run/positions.svg") -ge "$slots" ]] || fail "positions.svg: slot boundaries"
grep -q '"position_mismatches": 0' "$work/run/summary.json" || fail "world and robots disagree on positions"
# An unconfigured robot never moves: a blank node block.
rc=0; "$sim" --scenario "$scen/1v1.toml" --blank-eeprom 1 -d 30 -q --out "$work/blank" > /dev/null 2>&1 || rc=$?
[[ $rc == 3 ]] || fail "an unconfigured robot's run exited $rc, expected 3 (the fleet did not finish)"
grep -q "unconfigured: no motion" "$work/blank/node-1.log" || fail "blank robot not reported unconfigured"
if grep -q " x=.* res=" "$work/blank/node-1.log"; then fail "unconfigured robot moved"; fi
echo "ok"
