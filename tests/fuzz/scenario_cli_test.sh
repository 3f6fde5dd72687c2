#!/usr/bin/env bash
# The scenario files the fuzzer broke an earlier loader with (corpus/scenario/crash-*: toml++
# assertions and unreachable code; regress-*: NaN and inf accepted), through alley-sim as a
# user runs it: each must exit 2 with one message naming the file and the line, never abort.
# And the same for a NaN given with --set, which has no line: the message says so.
# usage: scenario_cli_test.sh ALLEY_SIM CORPUS_DIR SCENARIOS_DIR
set -u
sim="$1" corpus="$2" scenarios="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fails=0 n=0
expect_2() {   # NAME PATTERN ARGS...
  local name="$1" pattern="$2" rc=0
  shift 2
  n=$((n + 1))
  "$sim" "$@" --out "$work/out" -q > "$work/stdout" 2> "$work/stderr" || rc=$?
  if [[ $rc -ne 2 ]] || ! grep -Eq "$pattern" "$work/stderr" || [[ $(wc -l < "$work/stderr") -ne 1 ]]; then
    echo "FAIL $name: exit $rc (want 2), stderr: $(head -c 400 "$work/stderr")"
    fails=$((fails + 1))
  fi
}
for f in "$corpus"/crash-* "$corpus"/regress-*; do
  grep -q '^#set ' "$f" && continue   # the harness's --set lines: checked with --set below
  expect_2 "$(basename "$f")" "^alley-sim: $f:[0-9]+: " --scenario "$f"
done
expect_2 "--set radio.extra_loss=nan" "^alley-sim: .*1v1.toml: radio.extra_loss: must be a finite number, not nan \(a --set value\)$" \
  --scenario "$scenarios/1v1.toml" --set radio.extra_loss=nan
expect_2 "--set time_limit_s=inf" "time_limit_s: must be a finite number, not inf \(a --set value\)$" \
  --scenario "$scenarios/1v1.toml" --set time_limit_s=inf
echo "$((n - fails)) passed, $fails failed"
[[ $fails -eq 0 ]]
