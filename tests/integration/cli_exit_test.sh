#!/usr/bin/env bash
# One program's error discipline, as a user meets it: --help exits 0 and lists the exit codes;
# a usage error (an unknown option, a value out of range, NaN or infinity, a node that does not
# exist) exits 2 naming the option, the value and what is valid, with a hint; an output that
# cannot be written is a one-line error and exit 1. Usage: cli_exit_test.sh PROGRAM WORK_DIR
set -euo pipefail
prog="$1"; work="$2"
name="$(basename "$prog")"
rm -rf "$work"; mkdir -p "$work"
n=0 failed=0
fail() { echo "FAIL ($name): $*" >&2; failed=$((failed + 1)); }

# expect RC GREP ARGS...: runs the program (a hang is cut at 120 s and fails: exit 124),
# checks its exit code and that stdout+stderr contain GREP (a fixed string). Every case runs.
expect() {
  local want="$1" text="$2" rc=0
  shift 2
  timeout 120 "$prog" "$@" > "$work/out" 2>&1 < /dev/null || rc=$?
  if [[ "$rc" != "$want" ]]; then fail "'$name $*' exited $rc, expected $want: $(head -c 600 "$work/out")"; return 0; fi
  if [[ -n "$text" ]] && ! grep -qF -- "$text" "$work/out"; then
    fail "'$name $*' did not print '$text': $(head -c 600 "$work/out")"
    return 0
  fi
  n=$((n + 1))
}
# usage ARGS...: exit 2, the problem and the hint to run --help.
usage() { expect 2 "run '$name --help'" "$@"; }

expect 0 "Exit status:" --help
for line in "0  success" "1  runtime failure" "2  usage error or bad input"; do grep -qF "$line" "$work/out" || fail "--help lacks '$line'"; done
expect 0 "Usage: $name" -h
usage --no-such-option
grep -q "^$name: " "$work/out" || fail "the problem is not on a line of its own: $(cat "$work/out")"

touch "$work/file"   # a regular file: nothing can be created below it, not even by root
case "$name" in
  alley-sim)
    grep -qF "3  the run did not finish: with --scenario, a robot had not escaped" <("$prog" --help) \
      || fail "--help lacks exit code 3"
    grep -qF "plain nodes: a node stopped or crashed" <("$prog" --help) || fail "--help lacks exit code 3 of plain nodes"
    # A scenario whose fleet cannot finish (20 s: five slots) exits 3 naming the robots; one
    # that finishes exits 0 (under simavr and native).
    scen="$(dirname "$0")/../../scenarios/1v1.toml"
    expect 3 "alley-sim: 1v1: the fleet did not finish: robots 1, 2 did not escape" -q --scenario "$scen" --duration 20
    expect 3 "the fleet did not finish: robots 1, 2 did not escape" -q --native --scenario "$scen" --duration 20
    expect 0 "all escaped" -q --scenario "$scen" --seed 3 --level STATE
    expect 0 "all escaped" -q --native --scenario "$scen" --seed 3 --level STATE
    if grep -q "did not finish" "$work/out"; then fail "a finishing run said it did not finish"; fi
    for v in nan inf -inf -1 0 abc; do usage --duration "$v" -n 1; done
    expect 2 "--duration: must be a finite number > 0, got 'nan'" -n 1 -d nan
    expect 2 "--duration: must be a finite number > 0, got 'nan'" --scenario "$(dirname "$0")/../../scenarios/1v1.toml" -d nan
    expect 2 "--boot-jitter-ms: must be a finite number >= 0, got '-1'" -n 1 --boot-jitter-ms -1
    expect 2 "--extra-loss: must be a finite number in [0, 1], got 'nan'" -n 1 --extra-loss nan
    expect 2 "--spacing: must be a finite number > 0, got 'inf'" -n 1 --spacing inf
    expect 2 "--path-loss-exp: must be a finite number in [1, 6], got '-5'" -n 1 --path-loss-exp -5
    expect 2 "--ref-loss-db: must be a finite number in [0, 120], got 'nan'" -n 1 --ref-loss-db nan
    expect 2 "--seed: must be a whole number >= 0, got '-1'" -n 1 -s -1
    expect 2 "--uart: there is no node with id 5 (the nodes: 1..3)" -d 1 --uart 5@0.5:x
    expect 2 "--uart: there is no node with id 7 (the nodes: 1, 2, 254)" -n 2 --beacon -d 1 --uart 7@0.5:x
    expect 2 "--uart: the time must be in [0, 1] s (the run's --duration), got '1@-0.5:x'" -d 1 --uart 1@-0.5:x
    expect 2 "--uart: the time must be in [0, 1] s" -d 1 --uart 1@nan:x
    expect 2 "--uart: the time must be in [0, 1] s" -d 1 --uart 1@5:x
    expect 2 "--corrupt-eeprom: there is no node with id 9 (the nodes: 1..3)" -d 1 --corrupt-eeprom 9
    expect 2 "--blank-eeprom: there is no node with id 9 (the nodes: 1..3)" -d 1 --blank-eeprom 9
    expect 2 "--vcd-node: there is no node with id 4 (the nodes: 1..3)" -d 1 --vcd "$work/x.vcd" --vcd-node 4
    expect 2 "--pty: there is no node with id 4 (the nodes: 1..3)" -d 1 --pty 4
    scen="$(dirname "$0")/../../scenarios/1v1.toml"
    # A scenario run takes --uart, --corrupt-eeprom, --extra-loss and --link-loss too, its nodes' ids.
    expect 2 "--uart: there is no node with id 9 (the nodes: 1, 2, 254)" --scenario "$scen" --uart 9@1:x
    expect 2 "--corrupt-eeprom: there is no node with id 9 (the nodes: 1, 2, 254)" --scenario "$scen" --corrupt-eeprom 9
    expect 2 "--link-loss: expected FROM_ID:TO_ID:P (P in [0, 1]), got '1:2:7'" --scenario "$scen" --link-loss 1:2:7
    expect 2 "--link-loss: there is no node with id 9" --scenario "$scen" -d 1 --link-loss 9:2:0.5
    expect 2 "--fault 'kind=hang,node=9,at=1': node: no node has id 9 (the nodes: 1, 2, 254)" --scenario "$scen" --fault kind=hang,node=9,at=1
    expect 2 "--fault: applies to scenario runs" -d 1 --fault kind=reset,node=1,at=0.5
    expect 2 "--blank-eeprom: there is no node with id 9 (the nodes: 1, 2)" --scenario "$scen" --blank-eeprom 9
    # An output directory that cannot be made: one line, exit 1, before the run.
    expect 1 "alley-sim: cannot write the output directory '$work/file/out'" -q -n 1 -d 0.1 -o "$work/file/out"
    [[ $(wc -l < "$work/out") == 1 ]] || fail "-o: more than one line: $(cat "$work/out")"
    expect 1 "alley-sim: cannot write the output directory" -q --scenario "$scen" -d 1 -o "$work/file/out"
    expect 1 "cannot write capture" -q -n 1 -d 0.1 --radio line --pcap "$work/file/air.pcap"
    # --realtime paces the run to the wall clock through the quantum callback (it once kept its
    # next-poll time in a local gone out of scope: ASan's stack-use-after-scope under --sanitize).
    expect 0 "" -q -n 1 -d 0.2 --realtime
    ;;
  alley-plot)
    usage
    expect 2 "alley-plot: cannot read $work/none.csv" "$work/none.csv"
    printf 'not a trace\n' > "$work/bad.csv"
    expect 2 "alley-plot: $work/bad.csv" "$work/bad.csv"
    printf '# alley trace v1: L=3\nslot,vehicle,group,x,action,collision,t_e\n0,0,E,-1,0,0,0\n' > "$work/v1.csv"
    expect 2 "$work/v1.csv:2: a v1 trace (robots numbered 0..n-1); write it again" "$work/v1.csv"
    expect 2 "alley-plot: /dev/zero is larger than 256 MiB: not a trace" /dev/zero   # was read forever
    ;;
  alley-programmer)
    grep -qF "3  the flash is erased" <("$prog" --help) || fail "--help lacks exit code 3"
    for v in nan inf -1; do expect 2 "--boot-seconds: must be a finite number >= 0, got '$v'" --boot-seconds "$v"; done   # 0: until SIGINT/SIGTERM
    usage --port 70000
    usage --sessions -1
    expect 2 "bad --signature" --signature nonsense
    ;;
  alley-model)
    usage -r nan
    usage -L 1
    expect 2 "--utility-end: 'nan' is not a number of slots" --utility-end nan
    expect 2 "--utility-width: 'inf' is not a number of slots" --utility-width inf
    expect 2 "--utility-end: '-3' is not a number of slots" --utility-end -3
    expect 2 "were not expected: 2L --w" --w 2L   # the old name of --utility-width, a dash from -w
    expect 2 "--ids: '7:W1': group W has 1 robot (--west)" --ids 1:E0,7:W1
    expect 2 "--ids: robot id 7 is listed twice" --ids 7:E0,7:W0
    expect 2 "--seed: must be a whole number >= 0, got '-1'" -s -1
    expect 2 "--policy: unknown policy 'x'" -p x
    expect 1 "alley-model: cannot create the output directory '$work/file/out'" -q -r 10 -o "$work/file/out"
    [[ $(wc -l < "$work/out") == 1 ]] || fail "-o: more than one line, or the runs went first: $(cat "$work/out")"
    ;;
  *) fail "no cases for $name" ;;
esac
echo "$name exit codes: $n passed, $failed failed"
((failed == 0))
