#!/usr/bin/env bash
# Prints the figures the foundation is measured by: flash and static RAM of each
# firmware image, simulated seconds per wall second for sleeping nodes and for
# game runs on the real firmware (the test-bed and 10 vs 10), and a foreign MicaZ image (the
# bench probe) on 3 and 10 nodes.
# Usage: tools/bench.sh BUILD_DIR   (normally through ./alley bench)
set -euo pipefail
build="${1:?usage: bench.sh BUILD_DIR}"
fw="$build/firmware-avr"

echo "== firmware images (flash = .text + .data, static RAM = .data + .bss + .noinit)"
for elf in "$fw"/*.elf; do
  avr-size -A "$elf" | awk -v name="$(basename "$elf")" '
    $1 == ".text" { t = $2 } $1 == ".data" { d = $2 } $1 == ".bss" { b = $2 } $1 == ".noinit" { n = $2 }
    END { printf "%-22s flash %6d B   static RAM %5d B\n", name, t + d, d + b + n }'
done

# Flash and static RAM per component of the robot image (game, net, CC2420 driver, radio link,
# robot app, core, hal, libc/libgcc, vectors), from its symbols and DWARF; totals = avr-size.
echo "== alley-robot.elf per component (tools/size/size_table.py, docs/size.md)"
python3 "$(dirname "$0")/size/size_table.py" "$fw/alley-robot.elf" || echo "size table: failed"

# Stack: the proven bound (tools/stack/stack_bound.py) beside the high-water mark the robots
# measure (painted RAM, summary.json's stack_unused_bytes) on the deepest runs seen.
echo "== stack: proven worst-case bound against the measured high-water mark (tools/stack/stack_bench.py)"
python3 "$(dirname "$0")/stack/stack_bench.py" --build "$build" || echo "stack: the comparison failed"

echo "== simulation speed: idle firmware (heartbeat log every second), 1 ms lock-step quantum"
for spec in "1 600" "3 300" "30 60"; do
  set -- $spec
  "$build/host-sim/alley-sim" --nodes "$1" --duration "$2" --quiet --speed 2>&1 | sed 's/^speed: //'
done

# Game runs on the real firmware (issue 6 goals: test-bed >= 300x, 10 vs 10 >= 30x real time).
# 10 vs 10 runs its first 240 simulated s (60 slots): the whole game takes far longer.
echo "== game runs on the real firmware under simavr (simulated s per wall s)"
scenarios="$(cd "$(dirname "$0")/../scenarios" && pwd)"
# Exit 3 (the fleet did not finish) is expected of the 10 vs 10 span and counts as a run.
game_run() {   # NAME SCENARIO [alley-sim options]
  local name="$1" scenario="$2"
  shift 2
  local out rc=0
  out="$("$build/host-sim/alley-sim" --scenario "$scenarios/$scenario" --quiet --speed "$@" 2>&1 >/dev/null)" || rc=$?
  local line
  line="$(grep '^speed:' <<<"$out")" || true
  if [[ ( $rc != 0 && $rc != 3 ) || -z "$line" ]]; then echo "$name: the run failed (exit $rc)"; return 0; fi
  echo "$name: ${line#speed: }"
}
game_run "testbed-3 (to the last escape)" testbed-3.toml
game_run "10v10 (first 240 s)" 10v10.toml --duration 240

# Foreign MicaZ images (issue 16): the bench probe on 3 and 10 nodes, pinned to each core.
python3 "$(dirname "$0")/probe_bench.py" "$build"

echo "== the same idle firmware built for the host HAL (native nodes)"
for spec in "3 600" "30 300" "100 120"; do
  set -- $spec
  "$build/host-sim/alley-sim" --native --nodes "$1" --duration "$2" --quiet --speed 2>&1 | sed 's/^speed: //'
done

# The Monte Carlo runner: 1v1 NOCOMM runs/s pinned to each core, on all cores, other policies.
"$(dirname "$0")/model/model_bench.sh" "$build"

echo "== game decision on the ATmega128 under simavr (alley-game-avr-bench)"
"$build/tools/model/alley-game-avr-bench" "$fw/alley-game-bench.elf"

# Radio figures (issue 4): flood delivery/latency, frames per message, speed with the radio, driver size.
python3 "$(dirname "$0")/radio_bench.py" "$build"

# Robots at scale (issue 7): native against simavr at 3, 20 and 100 robots; sweep throughput.
python3 "$(dirname "$0")/robots_bench.py" "$build"

# Security (issue 17): air time and CPU per frame with keys (levels 5 and 1) against none;
# its flash is the "security" row of the size table above.
python3 "$(dirname "$0")/security_bench.py" "$build" || echo "security bench: failed"
