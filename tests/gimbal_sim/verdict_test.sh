#!/usr/bin/env bash
# gimbal-sim's verdict (docs/results.md, "Verdict"): a diverged filter and the elevation joint
# at 90 deg fail the run (exit 1, "verdict" in summary.json, "verdict: FAILED" in the report);
# a run that converges passes (exit 0).
# Usage: verdict_test.sh <gimbal-sim> <data dir> [emulator and its arguments (cross build)]
set -uo pipefail
sim=$1 data=$2
emu=()
for a in "${@:3}"; do [[ -n $a ]] && emu+=("$a"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# verdict FILE KEY: the value of summary.json's filter_on.verdict.KEY
verdict() {
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["filter_on"]["verdict"][sys.argv[2]])' "$1" "$2"
}

"${emu[@]}" "$sim" --config "$data/diverged_near_zenith.toml" --bias-estimation on --no-plots \
  --quiet --out "$tmp/diverged" >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
[[ $rc == 1 ]] || { echo "FAIL: the diverged run exited $rc, expected 1"; fail=1; }
grep -q "verdict: FAILED" "$tmp/stdout" || { echo "FAIL: no FAILED verdict in the report"; cat "$tmp/stdout"; fail=1; }
grep -q "of the INS updates rejected" "$tmp/stdout" || { echo "FAIL: the rejected updates are not named"; fail=1; }
grep -q "gimbal lock" "$tmp/stdout" || { echo "FAIL: the elevation through 90 deg is not flagged"; fail=1; }
if [[ -f $tmp/diverged/summary.json ]]; then
  [[ $(verdict "$tmp/diverged/summary.json" ok) == False ]] || { echo "FAIL: summary.json says ok"; fail=1; }
  [[ $(verdict "$tmp/diverged/summary.json" diverged) == 1 ]] || { echo "FAIL: not counted as diverged"; fail=1; }
  [[ $(verdict "$tmp/diverged/summary.json" gimbal_lock) == 1 ]] || { echo "FAIL: gimbal lock not counted"; fail=1; }
else
  echo "FAIL: no summary.json for the diverged run"
  fail=1
fi

"${emu[@]}" "$sim" --duration 20 --bias-estimation on --no-plots --quiet --out "$tmp/paper" \
  >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
[[ $rc == 0 ]] || { echo "FAIL: the paper scenario exited $rc"; cat "$tmp/stderr"; fail=1; }
grep -q "verdict: ok" "$tmp/stdout" || { echo "FAIL: no ok verdict for the paper scenario"; fail=1; }
exit $fail
