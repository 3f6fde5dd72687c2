#!/usr/bin/env bash
# ./alley compare --stat end to end on a few seeds: it runs, and its report is well formed
# (not that the numbers agree: with two seeds that would be luck). With the ideal 1v1 every
# run must take the same course as the same-seed model run and no sensed distance is misread.
# usage: stat_compare_test.sh ALLEY_SIM ALLEY_MODEL SOURCE_DIR WORK_DIR
set -euo pipefail
sim="$1"; model="$2"; src="$3"; work="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
cmp=(python3 "$src/tools/compare/alley_compare.py" --sim "$sim" --model "$model" --quiet)

"${cmp[@]}" --stat --scenario "$src/scenarios/1v1-noisy.toml" --seeds 1-2 --levels NOCOMM,STATE \
  --model-runs 200 --cap 300 --work "$work/noisy" > "$work/noisy.out"
for f in report.md report.json NOCOMM-s1/trace.csv NOCOMM-s1/space-time.svg STATE-s2/model-trace.csv \
         model-STATE/summary.json; do
  [[ -s "$work/noisy/$f" ]] || fail "missing $f"
done
grep -q '^| level | firmware | model (ideal) | overlap |' "$work/noisy.out" || fail "no table header on stdout"
[[ $(grep -c '^| \(NOCOMM\|STATE\) | ' "$work/noisy/report.md") == 2 ]] || fail "report.md: one row per level"
python3 - "$work/noisy/report.json" <<'PY' || fail "report.json malformed"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["seeds"] == [1, 2] and r["model_runs"] == 200 and r["params"]["cap"] == 300, r["params"]
assert r["noise"] == {"ir_noise_mv": 40, "radio_ideal": False, "extra_loss": 0.1}, r["noise"]
assert [l["level"] for l in r["levels"]] == ["NOCOMM", "STATE"]
for l in r["levels"]:
    assert l["firmware"]["n"] == 2 and l["model"]["n"] == 200
    for k in ("firmware", "model", "same_seed_model", "paired_difference"):
        assert isinstance(l[k]["mean"], float) and l[k]["ci95"] >= 0, (k, l[k])
    assert isinstance(l["overlap"], bool) and l["explanation"]
    assert len(l["runs"]) == 2 and 0 <= l["runs_other_course"] <= 2
    assert l["decisions"] > 0 and 0 <= l["d_misread"] <= l["decisions"]
    assert l["frames_lost"] > 0, "a 10 % extra loss must lose frames"
    fw = sum(x["fw_mean"] for x in l["runs"]) / 2
    assert abs(fw - l["firmware"]["mean"]) < 1e-9
PY

# The report again from the same runs (no simulation): the same bytes; other model settings refused.
cp "$work/noisy/report.json" "$work/report-first.json"
"${cmp[@]}" --stat --scenario "$src/scenarios/1v1-noisy.toml" --seeds 1-2 --levels NOCOMM,STATE \
  --model-runs 200 --cap 300 --work "$work/noisy" --report-only > /dev/null
cmp -s "$work/report-first.json" "$work/noisy/report.json" || fail "--report-only gave another report"
if "${cmp[@]}" --stat --scenario "$src/scenarios/1v1-noisy.toml" --seeds 1-2 --levels NOCOMM,STATE \
  --model-runs 200 --work "$work/noisy" --report-only > /dev/null 2> "$work/err"; then
  fail "--report-only accepted another cap than the runs had"
fi
grep -q "give the same --model-runs/--model-seed/--cap" "$work/err" || fail "report-only message: $(cat "$work/err")"

# The ideal radio and noise-free sensors: the firmware is the model, run for run.
"${cmp[@]}" --stat --scenario "$src/scenarios/1v1.toml" --seeds 3 --levels TYPES --model-runs 100 \
  --work "$work/ideal" > /dev/null
python3 - "$work/ideal/report.json" <<'PY' || fail "ideal 1v1: firmware and same-seed model differ"
import json, sys
l = json.load(open(sys.argv[1]))["levels"][0]
assert l["runs_other_course"] == 0 and l["d_misread"] == 0 and l["frames_lost"] == 0, l
assert l["paired_difference"]["mean"] == 0, l["paired_difference"]
PY

# Bad arguments: a clear message, exit 2.
if "${cmp[@]}" --stat --scenario "$src/scenarios/1v1.toml" --seeds 5-1 --work "$work/bad" 2> "$work/err"; then
  fail "a reversed seed range was accepted"
fi
grep -q "seed range 5-1" "$work/err" || fail "reversed range message: $(cat "$work/err")"
if "${cmp[@]}" --stat --scenario "$src/scenarios/1v1.toml" --levels FAST --work "$work/bad" 2> "$work/err"; then
  fail "an unknown level was accepted"
fi
grep -q "unknown level 'FAST'" "$work/err" || fail "unknown level message: $(cat "$work/err")"
echo ok
