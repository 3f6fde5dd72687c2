#!/usr/bin/env bash
# The wrapper's set-up and build tree, in a copy of the checkout whose cmake, apt-get and sudo are
# stand-ins that log their arguments (so nothing is installed or built):
#  - set-up asks dpkg once for all of tools/deps.txt and installs exactly the missing packages;
#  - a build/ that came along with a copied tree (its CMakeCache.txt names another checkout) is
#    configured afresh for this one, and said so; one of another checkout outside this one
#    (ALLEY_BUILD_DIR) is refused with exit 2 and left as it is; a tree of this checkout, reached
#    through a symlink too, is only built.
# Usage: alley_tree_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
root="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
n=0 failed=0
fail() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }
ok() { n=$((n + 1)); }

copy="$work/copy"
mkdir -p "$copy/tools" "$work/bin"
cp "$root/alley" "$copy/alley"
log="$work/calls.log"
# Stand-ins: each logs "NAME ARGS"; cmake configuring (-S SRC -B DIR) leaves a tree of SRC in DIR.
for tool in apt-get sudo debconf-set-selections; do
  printf '#!/bin/sh\necho "%s $*" >> "%s"\n[ "%s" = sudo ] && exec "$@"\ncat > /dev/null 2>&1 || true\n' \
    "$tool" "$log" "$tool" > "$work/bin/$tool"
done
cat > "$work/bin/dpkg-query" <<STUB
#!/bin/sh
echo "dpkg-query \$*" >> "$log"
exec $(command -v dpkg-query) "\$@"
STUB
cat > "$work/bin/cmake" <<STUB
#!/bin/bash
echo "cmake \$*" >> "$log"
if [[ "\$1" == -S ]]; then
  mkdir -p "\$4" && echo "CMAKE_HOME_DIRECTORY:INTERNAL=\$2" > "\$4/CMakeCache.txt" && : > "\$4/build.ninja"
fi
STUB
chmod +x "$work/bin/"*
export PATH="$work/bin:$PATH"

# run NAME EXPECTED_RC COMMAND...: its stderr in NAME.err, the stand-ins' calls in NAME.calls.
run() {
  local name=$1 want=$2 rc=0; shift 2
  : > "$log"
  "$@" > "$work/$name.out" 2> "$work/$name.err" < /dev/null || rc=$?
  cp "$log" "$work/$name.calls"
  [[ $rc == "$want" ]] || { fail "$name: exit $rc, expected $want: $(head -c 600 "$work/$name.err")"; return 1; }
}

# Set-up on a ready machine: one dpkg-query, nothing installed.
printf '# test list\ncoreutils\n\nbash\n' > "$copy/tools/deps.txt"
if run ready 0 "$copy/alley" setup; then
  [[ $(grep -c '^dpkg-query' "$work/ready.calls") == 1 ]] || fail "set-up asked dpkg $(grep -c '^dpkg-query' "$work/ready.calls") times"
  grep -q '^apt-get' "$work/ready.calls" && fail "set-up ran apt-get on a ready machine"
  grep -q 'all Debian packages present' "$work/ready.err" || fail "set-up did not say all is present"
  ok
fi
# A package missing (CI=true, a fresh machine): exactly it installed, after one dpkg-query.
printf 'coreutils\nalley-test-no-such-package\nbash\n' > "$copy/tools/deps.txt"
if CI=true run missing 0 "$copy/alley" setup; then
  grep -q '^apt-get update' "$work/missing.calls" || fail "set-up did not update apt's lists"
  grep -q '^apt-get install .* alley-test-no-such-package$' "$work/missing.calls" ||
    fail "set-up did not install the missing package: $(cat "$work/missing.calls")"
  grep '^apt-get install' "$work/missing.calls" | grep -q 'coreutils\|bash' && fail "set-up reinstalled a present package"
  [[ $(grep -c '^dpkg-query' "$work/missing.calls") == 1 ]] || fail "set-up asked dpkg more than once"
  grep -q 'installing alley-test-no-such-package' "$work/missing.err" || fail "set-up did not say what it installs"
  ok
fi
printf 'coreutils\n' > "$copy/tools/deps.txt"

# A copied tree's build/: configured for the original, so configured afresh here.
mkdir -p "$copy/build"
echo "CMAKE_HOME_DIRECTORY:INTERNAL=$work/original" > "$copy/build/CMakeCache.txt"
: > "$copy/build/build.ninja"; : > "$copy/build/from-the-original"
if run copied 0 "$copy/alley" build; then
  grep -q "build/ was configured for $work/original, not for this checkout: configuring it afresh" "$work/copied.err" ||
    fail "no word of the fresh configure: $(cat "$work/copied.err")"
  [[ -e "$copy/build/from-the-original" ]] && fail "the original's files are still in build/"
  grep -q "^cmake -S $copy -B $copy/build -G Ninja" "$work/copied.calls" || fail "not configured for the copy: $(cat "$work/copied.calls")"
  grep -q "^cmake --build $copy/build" "$work/copied.calls" || fail "not built after configuring"
  ok
fi
# Now it is this checkout's: built, not configured again; the same through a symlink to the checkout.
ln -s "$copy" "$work/link"
for name in own linked; do
  top="$copy"; [[ $name == linked ]] && top="$work/link"
  if run "$name" 0 "$top/alley" build; then
    grep -q '^cmake -S' "$work/$name.calls" && fail "$name: a tree of this checkout configured again"
    grep -q 'afresh' "$work/$name.err" && fail "$name: a tree of this checkout called another's"
    ok
  fi
done
# ALLEY_BUILD_DIR naming another checkout's tree: refused, exit 2, untouched.
mkdir -p "$work/other-build"
echo "CMAKE_HOME_DIRECTORY:INTERNAL=$work/original" > "$work/other-build/CMakeCache.txt"
: > "$work/other-build/keep"
if ALLEY_BUILD_DIR="$work/other-build" run foreign 2 "$copy/alley" build; then
  grep -q "belongs to the checkout $work/original" "$work/foreign.err" || fail "refusal unclear: $(cat "$work/foreign.err")"
  [[ -e "$work/other-build/keep" ]] || fail "another checkout's tree was changed"
  grep -q '^cmake' "$work/foreign.calls" && fail "cmake ran on another checkout's tree"
  ok
fi

echo "./alley set-up and build tree: $n passed, $failed failed"
((failed == 0))
