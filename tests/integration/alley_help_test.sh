#!/usr/bin/env bash
# ./alley COMMAND --help (and -h) for every command `./alley help` lists: exit 0, its usage on
# stdout, and nothing run: no build tree made, nothing in docs/ or runs/ written, nothing
# installed. With a built tree the programs' own options follow, the tree untouched. An
# unknown command or an argument a command does not take exits 2 with a hint.
# Usage: alley_help_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
root="$1"; build="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
n=0 failed=0
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }
# Every file of docs/ and runs/ with its size and modification time: a write changes the list.
snapshot() { { find "$root/docs" "$root/runs" -type f -printf '%p %s %T@\n' 2>/dev/null || true; } | sort; }
tree_state() { ls -l --time-style=+%s.%N "$build/.ninja_log" "$build/build.ninja" 2>/dev/null || true; }

commands=$("$root/alley" help | awk '/^  [a-z]/ { print $1 }')
[[ $(wc -w <<< "$commands") -ge 10 ]] || fail "./alley help lists too few commands: $commands"
snapshot > "$work/before"
tree_state > "$work/tree-before"
nobuild="$work/no-build-tree"

for c in $commands; do
  for flag in --help -h; do
    rc=0
    ALLEY_BUILD_DIR="$nobuild" timeout 120 "$root/alley" "$c" "$flag" > "$work/out" 2> "$work/err" < /dev/null || rc=$?
    if [[ $rc != 0 ]]; then fail "./alley $c $flag exited $rc: $(head -c 400 "$work/err")"; continue; fi
    [[ -s "$work/out" ]] || { fail "./alley $c $flag printed nothing"; continue; }
    grep -q "^usage: ./alley $c\b\|^usage: ./alley COMMAND" "$work/out" || { fail "./alley $c $flag: no usage line"; continue; }
    [[ -e "$nobuild" ]] && { fail "./alley $c $flag made $nobuild"; rm -rf "$nobuild"; continue; }
    n=$((n + 1))
  done
done

# With the built tree: the program's options and exit codes, the tree not rebuilt.
for c in sim plot model; do
  rc=0
  ALLEY_BUILD_DIR="$build" timeout 120 "$root/alley" "$c" --help > "$work/out" 2> "$work/err" < /dev/null || rc=$?
  if [[ $rc != 0 ]] || ! grep -q "^Exit status:" "$work/out"; then
    fail "./alley $c --help (built tree) exited $rc or lacks the program's exit codes: $(head -c 400 "$work/out")"
  else
    n=$((n + 1))
  fi
done
tree_state > "$work/tree-after"
cmp -s "$work/tree-before" "$work/tree-after" || fail "--help touched the build tree: $(diff "$work/tree-before" "$work/tree-after")"

# expect2 ARGS...: exit 2 and a hint naming --help or ./alley help.
expect2() {
  local rc=0
  ALLEY_BUILD_DIR="$nobuild" timeout 120 "$root/alley" "$@" > "$work/out" 2> "$work/err" < /dev/null || rc=$?
  if [[ $rc != 2 ]] || ! grep -q "run './alley" "$work/err"; then
    fail "./alley $* exited $rc (expected 2 with a hint): $(head -c 400 "$work/err")"
  else
    n=$((n + 1))
  fi
}
expect2 no-such-command
expect2 --no-such-option
expect2 figures --bogus
expect2 build --bogus
expect2 setup now
[[ -e "$nobuild" ]] && fail "a refused command made $nobuild"

snapshot > "$work/after"
cmp -s "$work/before" "$work/after" || fail "docs/ or runs/ changed: $(diff "$work/before" "$work/after" | head -20)"
echo "./alley --help: $n passed, $failed failed"
((failed == 0))
