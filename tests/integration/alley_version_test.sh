#!/usr/bin/env bash
# --version everywhere: every C++ program, every Python tool ./alley runs, ./alley --version,
# ./alley version and ./alley COMMAND --version print "NAME VERSION (git REVISION)" and exit 0,
# VERSION the top CMakeLists.txt's project VERSION, REVISION `git rev-parse --short HEAD` (with
# -dirty if the tree has changes); nothing built or made. Outside git the revision is "unknown",
# and the build's header is rewritten only when its text changes.
# Usage: alley_version_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
root="$1"; build="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
n=0 failed=0
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }
version=$(sed -n 's/^project(alley VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
[[ "$version" == 0.1.0 ]] || fail "the project VERSION is '$version', expected 0.1.0"
rev=$(git -C "$root" rev-parse --short HEAD)
vre=${version//./\\.}

# expect NAME COMMAND...: one line "NAME VERSION (git REV[-dirty])", exit 0.
expect() {
  local name=$1 rc=0; shift
  ALLEY_BUILD_DIR="${ALLEY_BUILD_DIR:-$build}" "$@" --version > "$work/out" 2> "$work/err" < /dev/null || rc=$?
  if [[ $rc != 0 ]] || ! grep -qxE "$name $vre \(git $rev(-dirty)?\)" "$work/out" || [[ $(wc -l < "$work/out") != 1 ]]; then
    fail "$* --version: exit $rc, printed '$(head -c 300 "$work/out")' (expected '$name $version (git $rev...)') $(head -c 300 "$work/err")"
  else
    n=$((n + 1))
  fi
}
# The C++ programs carry the revision they were built at: build first (./alley test does).
for p in host-sim/alley-sim host-sim/alley-plot host-sim/alley-programmer tools/model/alley-model tools/eeprom/alley-eeprom; do
  expect "${p##*/}" "$build/$p"
done
py=/usr/bin/python3   # as ./alley runs the tools that need Debian's matplotlib
[[ -x "$py" ]] || py=python3
while IFS='|' read -r name tool; do
  expect "$name" "$py" "$root/tools/$tool"
done <<'TOOLS'
alley compare|compare/alley_compare.py
alley compare-native|compare/native_compare.py
alley sweep|sweep/alley_sweep.py
alley faults|faults/alley_faults.py
alley check|check/layering.py
alley tidy|tidy/tidy.py
alley bench robots|robots_bench.py
alley figures|figures/make_figures.py
alley readings|figures/readings.py
alley flash|flash/alley_flash.py
alley ports|flash/ports.py
alley monitor|monitor/alley_monitor.py
alley wireshark-keys|wireshark/alley_wireshark_keys.py
TOOLS
expect alley "$root/alley"
rc=0; out=$("$root/alley" version) || rc=$?
[[ $rc == 0 && "$out" =~ ^alley\ $vre\ \(git\ $rev(-dirty)?\)$ ]] && n=$((n + 1)) || fail "./alley version: exit $rc, '$out'"
# ./alley COMMAND --version: the program behind it; with no build tree, nothing made.
expect alley-sim "$root/alley" sim
expect alley-model "$root/alley" model -e 2
expect "alley compare" "$root/alley" compare
expect "alley flash" "$root/alley" flash
expect alley "$root/alley" test
ALLEY_BUILD_DIR="$work/no-build" expect "alley sweep" "$root/alley" sweep
ALLEY_BUILD_DIR="$work/no-build" expect alley "$root/alley" sim
[[ -e "$work/no-build" ]] && fail "--version made a build tree"

# Outside git: "unknown", from tools/version.py and from cmake/version.cmake alike.
mkdir -p "$work/plain/tools"
cp "$root/CMakeLists.txt" "$work/plain/"; cp "$root/tools/version.py" "$work/plain/tools/"
out=$(GIT_CEILING_DIRECTORIES="$work" python3 "$work/plain/tools/version.py" x)
[[ "$out" == "x $version (git unknown)" ]] && n=$((n + 1)) || fail "version.py outside git: '$out'"
header="$work/gen/alley_version.hpp"
make_header() {
  GIT_CEILING_DIRECTORIES="$work" cmake -DSOURCE_DIR="$work/plain" -DVERSION="$1" -DOUTPUT="$header" \
    -P "$root/cmake/version.cmake"
}
make_header "$version"
grep -qF "#define ALLEY_VERSION_LINE(program) program \" $version (git unknown)\"" "$header" && n=$((n + 1)) ||
  fail "version.cmake outside git: $(cat "$header")"
touch -d '2020-01-01' "$header"; before=$(stat -c %Y "$header")
make_header "$version"
[[ $(stat -c %Y "$header") == "$before" ]] && n=$((n + 1)) || fail "the same header written again (rebuilds for nothing)"
make_header 9.9.9
grep -q '"9.9.9"' "$header" && n=$((n + 1)) || fail "a new version did not reach the header"

echo "--version: $n passed, $failed failed"
((failed == 0))
