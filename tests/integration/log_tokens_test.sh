#!/usr/bin/env bash
# The robot image's log tokens end to end (docs/debugging.md, "The log on the wire"): under
# simavr its uart.log is the text, with no token byte left; the same image booted from a HEX
# with no ELF beside it sends the raw tokens (the bytes a real robot sends) to its pty, and
# `alley monitor --replay` of those bytes, recorded, with the robot ELF gives the ELF run's
# lines exactly, format lines (their numbers as number tokens) included; with another image it
# says the tokens are unknown.
set -euo pipefail
sim="$1"; fw="$2"; root="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work/raw-image"
fail() { echo "FAIL: $*" >&2; exit 1; }
scen="$root/scenarios/testbed-3.toml"
monitor=(python3 "$root/tools/monitor/alley_monitor.py")

"$sim" --scenario "$scen" -q -d 20 -o "$work/elf" > /dev/null 2>&1 || true
grep -q "n3 .*alley robot fw .* id=3 " "$work/elf/uart.log" || fail "no robot banner in uart.log"
grep -q "n3 .*sync slot " "$work/elf/uart.log" || fail "no sync line in uart.log"
grep -q $'\x1e' "$work/elf/uart.log" && fail "a log token byte left in uart.log"

cp "$fw/alley-robot.hex" "$work/raw-image/robot.hex"   # no robot.elf beside it: no log text
"$sim" --scenario "$scen" -q -d 20 -o "$work/raw" --image 3="$work/raw-image/robot.hex" > /dev/null 2>&1 || true
grep -q "alley robot fw" "$work/raw/node-3.log" && fail "a HEX without its ELF: its tokens were expanded"
cmp -s "$work/elf/node-1.log" "$work/raw/node-1.log" || fail "robot 1 (its ELF) changed with robot 3's image"

# The bytes a robot sends: that HEX's UART0 on a pty, recorded as it comes (cat exits when the
# simulation closes the pty), against the same run from the ELF.
"$sim" --nodes 1 --duration 2 -q -o "$work/one-elf" --image 1="$fw/alley-robot.elf" > /dev/null 2>&1
"$sim" --nodes 1 --duration 2 --realtime -q -o "$work/one-raw" --image 1="$work/raw-image/robot.hex" \
  --pty 1="$work/tty1" > "$work/sim.out" 2>&1 &
simpid=$!
for _ in $(seq 100); do [[ -e "$work/tty1" ]] && break; sleep 0.1; done
[[ -e "$work/tty1" ]] || fail "no pty: $(cat "$work/sim.out")"
cat "$work/tty1" > "$work/robot.bin" 2> /dev/null || true
wait "$simpid" || fail "alley-sim --pty: $(cat "$work/sim.out")"
grep -q $'\x1e' "$work/robot.bin" || fail "no log token in the robot's bytes"
grep -q "alley robot fw" "$work/robot.bin" && fail "the banner's text is on the wire"

# The monitor's lines are "HH:MM:SS.mmm +  SECONDS  TEXT"; the sim's "  SECONDS nID  TEXT".
"${monitor[@]}" --replay "$work/robot.bin" --image "$fw/alley-robot.elf" > "$work/monitor.out"
sed -E 's/^[0-9:.]+ \+ *[0-9.]+  //' "$work/monitor.out" > "$work/monitor.text"
sed -E 's/^ *[0-9.]+ n[0-9]+ +//' "$work/one-elf/node-1.log" > "$work/elf.text"
grep -q "alley robot fw .* id=1 " "$work/monitor.text" || fail "monitor --replay: no banner"
cmp "$work/elf.text" "$work/monitor.text" || fail "monitor --replay: not the ELF run's lines"

# A format line (core::Log::line: its numbers as number tokens): robot 1 from the HEX on a pty
# hears robot 2's test flood ("probe" on robot 2's console); its "flood rx" line comes as one
# token and four numbers, and the monitor writes it out.
"$sim" --nodes 2 --radio line --duration 4 --realtime -q -o "$work/two-raw" --image 1="$work/raw-image/robot.hex" \
  --pty 1="$work/tty1b" --pty 2="$work/tty2" > "$work/two.out" 2>&1 &
simpid=$!
for _ in $(seq 100); do [[ -e "$work/tty1b" && -e "$work/tty2" ]] && break; sleep 0.1; done
[[ -e "$work/tty2" ]] || fail "no ptys for two nodes: $(cat "$work/two.out")"
cat "$work/tty1b" > "$work/two.bin" 2> /dev/null &
catpid=$!
sleep 1; printf 'probe\n' > "$work/tty2"
wait "$catpid" || true
wait "$simpid" || fail "alley-sim --pty 1 --pty 2: $(cat "$work/two.out")"
grep -q "flood rx" "$work/two.bin" && fail "a flood rx line's text is on the wire"
"${monitor[@]}" --replay "$work/two.bin" --image "$fw/alley-robot.elf" > "$work/two-monitor.out"
grep -Eq "  flood rx o=2 s=[0-9]+ h=1 rssi=-[0-9]+$" "$work/two-monitor.out" ||
  fail "monitor --replay: no flood rx line from robot 2's probe: $(tail -3 "$work/two-monitor.out")"

"${monitor[@]}" --replay "$work/robot.bin" --image "$fw/alley-game-bench.elf" > "$work/other.out"
grep -q "<log token 0x[0-9a-f]* unknown to .*alley-game-bench.elf: another image?>" "$work/other.out" ||
  fail "monitor with another image: no unknown-token notice"
rc=0; "${monitor[@]}" --replay "$work/robot.bin" --image "$root/README.md" > /dev/null 2> "$work/bad.err" || rc=$?
[[ $rc != 0 ]] && grep -q "not a 32-bit little-endian ELF" "$work/bad.err" || fail "monitor --image README.md: $(cat "$work/bad.err")"
echo "PASS"
