#!/usr/bin/env bash
# view.chromium: alley-view end to end in a real browser. A fresh test-bed run, its view.html
# written by alley-view, loaded from file:// in headless Chromium (tools/view/test/view_test.js
# through playwright-core, installed by `npm ci` into the build tree from the committed lock
# file): no console or page error, every panel drawn, the slider moves the bodies, a clicked
# frame shows its decoded fields. Also alley-view's exit statuses on bad run directories.
# Usage: view_chromium_test.sh ALLEY-SIM SOURCE-DIR WORK-DIR
set -euo pipefail
sim=$1 src=$2 work=$3
view="/usr/bin/python3 $src/tools/view/alley_view.py"
rm -rf "$work/run" "$work/bad" && mkdir -p "$work"

"$sim" --scenario "$src/scenarios/testbed-3.toml" -q -o "$work/run" > /dev/null 2>&1
$view "$work/run"
[[ -s "$work/run/view.html" ]] || { echo "FAIL: no view.html"; exit 1; }
grep -q 'src="http\|href="http' "$work/run/view.html" && { echo "FAIL: view.html refers to the network"; exit 1; }

# Bad run directories: exit 2 naming the file (and line).
expect2() {
  local want=$1; shift
  local rc=0 err
  err=$($view "$@" 2>&1 >/dev/null) || rc=$?
  [[ $rc == 2 && "$err" == *"$want"* ]] || { echo "FAIL: alley-view $*: exit $rc, '$err' (want 2, '$want')"; exit 1; }
}
expect2 "not a directory" "$work/nonexistent"
mkdir -p "$work/bad" && cp "$work/run/summary.json" "$work/bad/"
expect2 "trace.csv: cannot read" "$work/bad"
cp "$work/run"/* "$work/bad/" && sed -i '4s/.*/4,x/' "$work/bad/trace.csv"
expect2 "trace.csv:4:" "$work/bad"
cp "$work/run/trace.csv" "$work/bad/" && head -c 100 "$work/run/radio.pcap" > "$work/bad/radio.pcap"
expect2 "radio.pcap: frame" "$work/bad"
$view --version | grep -q '^alley-view ' || { echo "FAIL: --version"; exit 1; }

# playwright-core from the lock file, once per lock file.
node_dir="$work/node"
if ! cmp -s "$src/tools/view/test/package-lock.json" "$node_dir/package-lock.json" ||
   [[ ! -d "$node_dir/node_modules/playwright-core" ]]; then
  rm -rf "$node_dir" && mkdir -p "$node_dir"
  cp "$src/tools/view/test/package.json" "$src/tools/view/test/package-lock.json" "$node_dir/"
  if ! (cd "$node_dir" && npm ci --no-audit --no-fund --ignore-scripts > npm.log 2>&1); then
    cat "$node_dir/npm.log"; rm -rf "$node_dir/node_modules"
    # CI has the npm registry's mirror: there the test must run, so a failed install fails it.
    [[ "${CI:-}" == true ]] && { echo "FAIL: npm ci failed under CI"; exit 1; }
    echo "SKIP: npm ci failed (no package mirror?)"; exit 77
  fi
fi
cp "$src/tools/view/test/view_test.js" "$node_dir/"
node "$node_dir/view_test.js" "$work/run/view.html" "$work/view.png"
