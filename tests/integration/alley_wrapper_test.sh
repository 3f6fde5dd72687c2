#!/usr/bin/env bash
# ./alley sim as the user types it: a scenario or an output directory of the user's own is not
# overridden by the wrapper's (the test-bed and runs/sim-TIME/ only when none is given); the
# build before the job prints its compile and link steps on stderr when it has work, nothing when
# it has none, never on stdout, and a failed build is exit 1 with its log. And the bash completion
# of `./alley completion` completes commands and a command's options.
# The build trees here are stand-ins (a CMakeCache.txt and a build.ninja of one step, alley-sim
# linked from the real tree), so no real build runs.
# Usage: alley_wrapper_test.sh SOURCE_DIR BUILD_DIR ALLEY_SIM WORK_DIR
set -euo pipefail
root="$1"; build="$2"; sim="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
n=0 failed=0
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }
ok() { n=$((n + 1)); }

# stand_in DIR STEP_COMMAND: a build tree of this checkout with one step (a compile, as ninja says it).
stand_in() {
  mkdir -p "$1/host-sim"
  printf 'CMAKE_HOME_DIRECTORY:INTERNAL=%s\nCMAKE_PROJECT_NAME:STATIC=alley\nCMAKE_GENERATOR:INTERNAL=Ninja\nCMAKE_MAKE_PROGRAM:FILEPATH=%s\n' \
    "$root" "$(command -v ninja)" \
    > "$1/CMakeCache.txt"
  printf 'rule step\n  command = %s\n  description = Building CXX object $out\nbuild step.o: step\n' "$2" > "$1/build.ninja"
  ln -sf "$sim" "$1/host-sim/alley-sim"
}
tree="$work/tree"
stand_in "$tree" 'touch $out'

# run_sim NAME EXPECTED_RC ARGS...: ./alley sim ARGS from the checkout, stdout and stderr kept.
run_sim() {
  local name=$1 want=$2 rc=0; shift 2
  (cd "$root" && ALLEY_BUILD_DIR="$tree" timeout 120 ./alley sim "$@") > "$work/$name.out" 2> "$work/$name.err" < /dev/null || rc=$?
  [[ $rc == "$want" ]] || { fail "./alley sim $* exited $rc, expected $want: $(head -c 600 "$work/$name.err")"; return 1; }
}

# A scenario of the user's (1 simulated second: the fleet cannot finish, exit 3), -o DIR: its robots, its output.
if run_sim s1 3 --scenario scenarios/1v1.toml -d 1 -o "$work/s1"; then
  grep -q "^alley: scenarios/1v1.toml on the real firmware (output in $work/s1)" "$work/s1.err" ||
    fail "sim --scenario 1v1: no line naming it: $(cat "$work/s1.err")"
  grep -q '^1v1: 2 robots' "$work/s1.out" || fail "sim --scenario 1v1 did not run 1v1: $(head -3 "$work/s1.out")"
  grep -q '"scenario": "1v1"' "$work/s1/summary.json" 2>/dev/null || fail "sim -o DIR: no 1v1 summary.json in DIR"
  # The first build had a step: on stderr, as ninja says it; none of it on stdout.
  grep -q '^alley: build \[1/1\] Building CXX object step.o' "$work/s1.err" || fail "the build's step not on stderr"
  grep -q 'Building\|ninja' "$work/s1.out" && fail "build lines on the job's stdout"
  ok
fi
# No scenario: the test-bed; --out=DIR honoured; the build has nothing to do and says nothing.
if run_sim s2 3 -d 1 --out="$work/s2"; then
  grep -q "^alley: the paper's test-bed (scenarios/testbed-3.toml) on the real firmware (output in $work/s2)" \
    "$work/s2.err" || fail "sim without --scenario: no test-bed line: $(cat "$work/s2.err")"
  grep -q '^testbed-3: 3 robots' "$work/s2.out" || fail "sim without --scenario did not run the test-bed"
  [[ -s "$work/s2/summary.json" ]] || fail "sim --out=DIR wrote no summary.json there"
  grep -q '^alley: build\|ninja' "$work/s2.err" && fail "a no-op build printed: $(cat "$work/s2.err")"
  ok
fi
# --scenario=FILE and -oDIR, the other spellings alley-sim takes.
if run_sim s3 3 --scenario="$root/scenarios/1v1.toml" -d 1 "-o$work/s3"; then
  grep -q '^1v1: 2 robots' "$work/s3.out" && [[ -s "$work/s3/summary.json" ]] ||
    fail "sim --scenario=FILE -oDIR: $(head -3 "$work/s3.out")"
  ok
fi

# Plain nodes (--nodes): no scenario added (alley-sim refuses --nodes with one).
if run_sim s5 0 -n 2 -d 0.5 -o "$work/s5"; then
  grep -q '^alley: (plain nodes) on the real firmware' "$work/s5.err" && [[ -s "$work/s5/node-2.log" ]] ||
    fail "sim -n 2: $(cat "$work/s5.err")"
  ok
fi

# A build that fails: exit 1, its log on stderr, the job not run.
stand_in "$work/broken" 'echo "error: no such header" >&2; false'
rc=0
(cd "$root" && ALLEY_BUILD_DIR="$work/broken" ./alley sim -d 1 -o "$work/s4") > "$work/s4.out" 2> "$work/s4.err" || rc=$?
if [[ $rc == 1 ]] && grep -q 'error: no such header' "$work/s4.err" && grep -q 'the build failed' "$work/s4.err" &&
   [[ ! -e "$work/s4" ]]; then ok; else fail "a failed build: exit $rc: $(head -c 600 "$work/s4.err")"; fi

# The completion: commands, and a command's options from its --help (alley-sim's of the built tree).
complete_words() {   # [DIR=...] complete_words WORD...: the candidates for the last word, typed in DIR
  (cd "${DIR:-$root}" && ALLEY_BUILD_DIR="$build" bash -c 'source <("$1/alley" completion); shift
    COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _alley; printf "%s\n" "${COMPREPLY[@]}"' _ "$root" "$@")
}
got=$(complete_words ./alley si | tr '\n' ' ')
[[ "$got" == "sim " ]] && ok || fail "completion of './alley si': '$got', expected 'sim'"
got=$(complete_words ./alley sim --sc | tr '\n' ' ')
[[ "$got" == "--scenario " ]] && ok || fail "completion of './alley sim --sc': '$got', expected '--scenario'"
got=$(complete_words ./alley co | tr '\n' ' ')
[[ "$got" == "compare compare-native completion " ]] && ok || fail "completion of './alley co': '$got'"
got=$(DIR="$work" complete_words ./alley setup --c | tr '\n' ' ')   # no ./alley there: the one that made it
[[ "$got" == "--completion " ]] && ok || fail "completion of './alley setup --c': '$got'"
# ./alley setup --completion installs it where bash-completion looks (XDG_DATA_HOME honoured).
XDG_DATA_HOME="$work/xdg" "$root/alley" setup --completion 2> "$work/setup.err" ||
  fail "setup --completion: $(cat "$work/setup.err")"
if cmp -s "$work/xdg/bash-completion/completions/alley" <("$root/alley" completion); then ok
else fail "setup --completion did not install the completion into \$XDG_DATA_HOME/bash-completion/completions/alley"; fi

echo "./alley sim, build progress, completion: $n passed, $failed failed"
((failed == 0))
