#!/usr/bin/env bash
# alley-sim with per-node images and EEPROM: the test-bed booted from the Intel HEX images
# ./alley flash writes runs byte for byte as from the ELFs; --eeprom in every format; the
# EEPROM each node boots with (--dump-eeprom) booted back gives the same run; bad images
# and usage errors exit 2 with one line naming the file or the id.
set -euo pipefail
sim="$1"; eeprom_tool="$2"; fw="$3"; root="$4"; work="$5"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
scen="$root/scenarios/testbed-3.toml"
robot_hex="$fw/alley-robot.hex"; beacon_hex="$fw/alley-beacon.hex"

# summary.json without the wall-clock fields
strip() { grep -v -e '"wall_s"' -e '"speed"' "$1"; }
same_run() {   # same_run DIR_A DIR_B WHAT
  cmp -s <(strip "$1/summary.json") <(strip "$2/summary.json") || fail "$3: summary.json differs"
  cmp -s "$1/trace.csv" "$2/trace.csv" || fail "$3: trace.csv differs"
  cmp -s "$1/uart.log" "$2/uart.log" || fail "$3: uart.log differs"
}

# (a) The test-bed from the ELFs and from the build's Intel HEX images (avr-objcopy -O ihex).
"$sim" --scenario "$scen" -q -o "$work/elf" > /dev/null 2>&1
grep -q '"all_escaped": true' "$work/elf/summary.json" || fail "the ELF run did not finish"
"$sim" --scenario "$scen" -q -o "$work/hex" --image 1="$robot_hex" --image 2="$robot_hex" --image 3="$robot_hex" \
  --image 254="$beacon_hex" > /dev/null 2>&1
same_run "$work/elf" "$work/hex" "HEX images"
# The same HEX made here from the ELF (the ELF beside it: its log text), and an ELF without its
# .mmcu section (MicaZ defaults).
avr-objcopy -O ihex -R .eeprom -R .fuse -R .lock -R .signature -R .mmcu "$fw/alley-robot.elf" "$work/robot.hex"
cp "$fw/alley-robot.elf" "$work/robot.elf"
avr-objcopy -R .mmcu "$fw/alley-robot.elf" "$work/plain.elf" 2> /dev/null   # warns of the empty segment left
"$sim" --scenario "$scen" -q -o "$work/mixed" --image 1="$work/robot.hex" --image 3="$work/plain.elf" > /dev/null 2>&1
same_run "$work/elf" "$work/mixed" "objcopy HEX and a plain ELF"
# --image takes effect: robot 3 booting the HAL probe image never escapes.
# (exit 3: the fleet did not finish, as expected here)
rc=0; "$sim" --scenario "$scen" -q -d 60 -o "$work/probe" --image 3="$fw/hal-probe.hex" > /dev/null 2>&1 || rc=$?
[[ $rc == 3 ]] || fail "--image 3=hal-probe.hex: exit $rc, expected 3 (robot 3 cannot escape)"
grep -q '"all_escaped": false' "$work/probe/summary.json" || fail "--image 3=hal-probe.hex did not change robot 3"
grep -q "alley robot fw" "$work/probe/node-3.log" && fail "robot 3 still booted the robot image"

# (b) A blank (all 0xFF) EEPROM: the node boots on the safe defaults and says so.
head -c 4096 /dev/zero | tr '\0' '\377' > "$work/blank.bin"
"$sim" -n 2 -d 2 -q -o "$work/blank" --eeprom 2="$work/blank.bin"
grep -q "cfg: .* block at 0x0020, using safe defaults" "$work/blank/node-2.log" || fail "blank EEPROM: no safe defaults"
grep -q "cfg=ok" "$work/blank/node-1.log" || fail "node 1 lost its configuration"
rc=0; "$sim" --scenario "$scen" -q -d 2 -o "$work/blank-s" --eeprom 3="$work/blank.bin" > /dev/null 2>&1 || rc=$?
[[ $rc == 3 ]] || fail "a 2 s scenario run exited $rc, expected 3 (the fleet did not finish)"
grep -q "using safe defaults" "$work/blank-s/node-3.log" || fail "scenario: blank EEPROM kept the blocks"
grep -q "exp: .* block at 0x0040, using the paper's defaults" "$work/blank-s/node-3.log" \
  || fail "scenario: blank EEPROM kept the experiment block"

# (c) A configured node block from alley-eeprom, as HEX and as raw binary; an ELF's .eeprom.
"$eeprom_tool" make --id 7 --group W --level STATE -o "$work/id7.hex" 2> /dev/null
"$eeprom_tool" make --id 9 --group E -f bin -o "$work/id9.bin" 2> /dev/null
avr-objcopy -I ihex -O elf32-avr --rename-section .sec1=.eeprom "$work/id7.hex" "$work/id7.elf"
"$sim" -n 3 -d 2 -q -o "$work/cfg" --eeprom 1="$work/id7.hex" --eeprom 2="$work/id9.bin" --eeprom 3="$work/id7.elf"
grep -q "id=7 group=W .*level=STATE .*cfg=ok" "$work/cfg/node-1.log" || fail "EEPROM HEX: node did not boot as id 7"
grep -q "id=9 group=E .*cfg=ok" "$work/cfg/node-2.log" || fail "raw EEPROM: node did not boot as id 9"
grep -q "id=7 group=W .*cfg=ok" "$work/cfg/node-3.log" || fail "ELF .eeprom: node did not boot as id 7"
"$sim" -n 2 -d 2 -q --native -o "$work/native" --eeprom 2="$work/id7.hex"
grep -q "id=7 group=W .*cfg=ok" "$work/native/node-2.log" || fail "native node: --eeprom not used"

# --dump-eeprom: what each node boots with; alley-eeprom reads it; booted back, the same run.
"$sim" --scenario "$scen" -q -o "$work/d" --dump-eeprom "$work/dump" > /dev/null 2>&1
for id in 1 2 3 254; do [[ -s "$work/dump/node-$id.eeprom.hex" ]] || fail "no node-$id.eeprom.hex"; done
"$eeprom_tool" dump "$work/dump/node-2.eeprom.hex" | grep -q "config: id=2 group=E .*level=STATE" \
  || fail "dumped EEPROM of robot 2 is not its configuration"
"$sim" --scenario "$scen" -q -o "$work/back" --eeprom 1="$work/dump/node-1.eeprom.hex" \
  --eeprom 2="$work/dump/node-2.eeprom.hex" --eeprom 3="$work/dump/node-3.eeprom.hex" \
  --eeprom 254="$work/dump/node-254.eeprom.hex" > /dev/null 2>&1
same_run "$work/elf" "$work/back" "the dumped EEPROMs booted back"
"$sim" -n 1 -d 0.1 -q --eeprom 1="$work/blank.bin" --dump-eeprom "$work/dump-blank"
[[ "$(cat "$work/dump-blank/node-1.eeprom.hex")" == ":00000001FF" ]] || fail "a blank EEPROM dumps as more than EOF"

# (d) Errors: one line naming the file (bad images) or the id (usage), exit 2.
expect_error() {   # expect_error TEXT ARGS...: exit 2 and TEXT on stderr
  local text="$1" rc=0; shift
  "$sim" "$@" > "$work/err.out" 2> "$work/err.txt" || rc=$?
  [[ $rc -eq 2 ]] || fail "exit $rc, not 2, for: $* ($(cat "$work/err.txt"))"
  grep -qF -- "$text" "$work/err.txt" || fail "no '$text' for: $* (got: $(cat "$work/err.txt"))"
}
head -c 3000 "$fw/alley-robot.elf" > "$work/truncated.elf"
awk 'NR == 2 { sub(/\r$/, ""); c = substr($0, length($0) - 1); $0 = substr($0, 1, length($0) - 2) (c == "00" ? "01" : "00") }
     { print }' "$robot_hex" > "$work/badsum.hex"
printf ':020000040002F8\n:01000000AA55\n:00000001FF\n' > "$work/big.hex"
expect_error "/bin/true: not an AVR image: a 64-bit ELF for x86-64" -n 1 -d 1 --image 1=/bin/true
expect_error "/bin/true: not an AVR image" -n 1 -d 1 --firmware /bin/true
expect_error "$work/truncated.elf: truncated" --scenario "$scen" -d 1 --image 2="$work/truncated.elf"
expect_error "$work/badsum.hex: Intel HEX line 2: checksum error" -n 1 -d 1 --image 1="$work/badsum.hex"
expect_error "$work/big.hex: Intel HEX data at 0x20000, beyond the ATmega128's 131072-byte flash" \
  -n 1 -d 1 --image 1="$work/big.hex"
expect_error "$fw/alley-robot.elf: an ELF without an .eeprom section" -n 1 -d 1 --eeprom 1="$fw/alley-robot.elf"
expect_error "no node has id 9; this run's nodes are 1, 2, 3, 254" --scenario "$scen" -d 1 --image 9="$robot_hex"
expect_error "no node has id 4; this run's nodes are 1, 2, 3" -n 3 -d 1 --eeprom 4="$work/id7.hex"
expect_error "node 1 is a native node" --scenario "$scen" -d 1 --set robot.0.runner=native --image 1="$robot_hex"
expect_error "expected ID=FILE" -n 1 -d 1 --image "$robot_hex"
expect_error "node 1 is given twice" -n 1 -d 1 --image 1="$robot_hex" --image 1="$robot_hex"
[[ $(wc -l < "$work/err.txt") -le 2 ]] || fail "usage error of more than a line and a hint"
echo "alley-sim images and EEPROM: 1 passed, 0 failed"
