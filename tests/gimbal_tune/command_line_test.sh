#!/usr/bin/env bash
# gimbal-tune identify as a process (README "gimbal-tune", docs/tuning.md): a run recorded with
# gimbal-sim --tune-at is identified with its JSON and plots in an --out folder no shell sees;
# every bad input exits 2 with its reason: a capture without tuning frames, a capture that is
# not text, a missing file, bad numbers, a --tune-* option without --tune-at or --record.
# Usage: command_line_test.sh <gimbal-tune> <gimbal-sim> [emulator and its arguments]
set -uo pipefail
tune=$1 sim=$2
emu=()
for a in "${@:3}"; do [[ -n $a ]] && emu+=("$a"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# expect STATUS WHAT PROGRAM ARGS...
expect() {
  local want=$1 what=$2 prog=$3
  shift 3
  "${emu[@]}" "$prog" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local got=$?
  if [[ $got != "$want" ]]; then
    echo "FAIL: $(basename "$prog") $* exited $got, expected $want"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  elif [[ -n $what ]] && ! cat "$tmp/stderr" "$tmp/stdout" | grep -qF -- "$what"; then
    echo "FAIL: $(basename "$prog") $* exited $got without saying '$what'"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  fi
}

printf '[scenario.motion]\npreset = "static"\n' >"$tmp/parked.toml"
expect 0 "" "$sim" --config "$tmp/parked.toml" --record "$tmp/run.log" --duration 9 \
  --bias-estimation on --quiet --tune-at 1 --tune-amplitude 0.5 --tune-f-start 2 \
  --tune-f-end 300 --tune-duration 7
out="$tmp/x'; touch $tmp/PWNED; echo '"
expect 0 "elevation run, 7.0 s (14000 samples, 0 lost" "$tune" identify "$tmp/run.log" \
  --segment 2048 --out "$out"
[[ -f $out/identify.json ]] || { echo "FAIL: no identify.json in '$out'"; fail=1; }
[[ ! -e $tmp/PWNED ]] || { echo "FAIL: the --out folder name ran as a shell command"; fail=1; }
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  [[ -f $out/bode_elevation_0.png && -f $out/coherence_elevation_0.png ]] ||
    { echo "FAIL: no plots in '$out'"; fail=1; }
fi

# The fit against the config's model: the simulated gimbal is the model, within 10 %; a
# limit no fit meets fails with exit 1, after identify.json is written.
expect 0 "check: elevation inertia" "$tune" identify "$tmp/run.log" --segment 2048 --no-plots \
  --out "$tmp/chk" --check-inertia-percent 10
grep -q "^check: elevation inertia .* PASS$" "$tmp/stdout" || { echo "FAIL: no PASS line"; fail=1; }
expect 1 "FAIL" "$tune" identify "$tmp/run.log" --segment 2048 --no-plots --out "$tmp/chk" \
  --check-inertia-percent 0.0001
[[ -f $tmp/chk/identify.json ]] || { echo "FAIL: no identify.json beside a failed check"; fail=1; }
expect 2 "" "$tune" identify "$tmp/run.log" --check-inertia-percent -5

# command: the very frame gimbal-sim --tune-at sent in that run (counter 0), as cansend takes it.
expect 0 "" "$tune" command --amplitude 0.5 --f-start 2 --f-end 300 --duration 7
sent=$(grep -o ' 122#[0-9A-F]*' "$tmp/run.log" | head -n 1 | tr -d ' ')
[[ -n $sent && $(cat "$tmp/stdout") == "$sent" ]] ||
  { echo "FAIL: gimbal-tune command printed '$(cat "$tmp/stdout")', the run sent '$sent'"; fail=1; }
expect 2 "" "$tune" command --counter 15
expect 2 "" "$tune" command --duration 0
expect 2 "" "$tune" command --f-end inf
expect 2 "" "$tune" command --axis roll

# design: the overlay it writes loads over the config it was made for.
expect 0 "design: natural frequency" "$tune" design "$tmp/run.log" --config "$tmp/parked.toml" \
  --segment 2048 --out "$tmp/design"
[[ -f $tmp/design/overlay.toml && -f $tmp/design/design.json ]] || { echo "FAIL: no overlay"; fail=1; }
expect 0 "" "$sim" --config "$tmp/parked.toml" --config "$tmp/design/overlay.toml" --print-config
# The effective config's [controller] wn_elevation_hz is the design's (not the paper's 100),
# and wn_hz, for the azimuth, stays the paper's.
/usr/bin/python3 - "$tmp/design/design.json" "$tmp/stdout" <<'PY' || fail=1
import json, re, sys
want = json.load(open(sys.argv[1]))["axes"][0]["wn_hz"]
text = open(sys.argv[2]).read()
got = [float(m.group(1)) for m in re.finditer(r"^wn_elevation_hz = (\S+)$", text, re.M)]
shared = [float(m.group(1)) for m in re.finditer(r"^wn_hz = (\S+)$", text, re.M)]
if got != [want] or want == 100.0 or shared != [100.0]:
    sys.exit(f"FAIL: the effective wn_elevation_hz {got} / wn_hz {shared}: the design's is {want}")
PY
expect 2 "" "$tune" design "$tmp/run.log" --notch-pole-damping 2
expect 2 "" "$tune" design "$tmp/run.log" --wn-hz 0

# A capture of the same run without its tuning frames.
grep -v ' 19[01]#' "$tmp/run.log" >"$tmp/no_tune.log"
expect 2 "no tuning run in the capture" "$tune" identify "$tmp/no_tune.log" --no-plots --out "$tmp/o"
head -c 4096 /dev/urandom >"$tmp/binary.log"
expect 2 "no tuning run in the capture" "$tune" identify "$tmp/binary.log" --no-plots --out "$tmp/o"
expect 2 "" "$tune" identify "$tmp/missing.log"
expect 2 "" "$tune" identify "$tmp/run.log" --min-coherence nan
expect 2 "" "$tune" identify "$tmp/run.log" --segment 0
expect 2 "must be a power of two" "$tune" identify "$tmp/run.log" --segment 3000 --no-plots --out "$tmp/o"
expect 2 "" "$tune"
expect 2 "" "$sim" --tune-amplitude 0.5
expect 2 "" "$sim" --tune-at 1 --duration 2
expect 2 "" "$sim" --record "$tmp/r.log" --tune-at inf

# report: the paper scenario's capture against a specification it meets (exit 0), one it does
# not (exit 1), a malformed one (exit 2, the key named), a capture without GMB_EstDtg (exit 2).
expect 0 "" "$sim" --record "$tmp/paper.log" --duration 12 --bias-estimation on --quiet
cat >"$tmp/spec.toml" <<'TOML'
[accuracy]
jitter = [{ f_lo_hz = 1.0, f_hi_hz = 10.0, max_rms_urad = 50.0 }]
rejection = [{ frequency_hz = 0.5, min_rejection_db = 20.0 }]
TOML
expect 0 "verdict: pass" "$tune" report "$tmp/paper.log" --config "$tmp/spec.toml" --out "$tmp/rep"
[[ -f $tmp/rep/report.json ]] || { echo "FAIL: no report.json"; fail=1; }
printf '[accuracy]\njitter = [{ f_lo_hz = 1.0, f_hi_hz = 10.0, max_rms_urad = 0.001 }]\n' >"$tmp/strict.toml"
expect 1 "verdict: fail" "$tune" report "$tmp/paper.log" --config "$tmp/strict.toml" --out "$tmp/rep"
printf '[accuracy]\njitter = [{ f_lo_hz = 1.0, f_hi_hz = 10.0, max_rms_urad = nan }]\n' >"$tmp/bad.toml"
expect 2 "accuracy.jitter[0].max_rms_urad" "$tune" report "$tmp/paper.log" --config "$tmp/bad.toml"
printf '[accuracy]\njitter = [{ f_lo_hz = 10.0, f_hi_hz = 1.0, max_rms_urad = 5 }]\n' >"$tmp/bad.toml"
expect 2 "jitter[0]" "$tune" report "$tmp/paper.log" --config "$tmp/bad.toml"
grep -v ' 180#' "$tmp/paper.log" >"$tmp/no_est.log"
expect 2 "no GMB_EstDtg frame" "$tune" report "$tmp/no_est.log" --out "$tmp/rep"
# report --truth: the simulation's truth at the inner rate (gimbal-sim --truth-rates), the same
# specification; a file that is not one, a bad row, a row off the config's inner rate, a
# --from-s that leaves nothing: each exit 2 with the line or the reason.
expect 0 "" "$sim" --duration 6 --bias-estimation on --no-plots --quiet --truth-rates --out "$tmp/tr"
truth=$tmp/tr/truth_rates_filter_on.csv
[[ $(wc -l <"$truth") == 12002 ]] || { echo "FAIL: $truth has $(wc -l <"$truth") lines, not 12002"; fail=1; }
# (6 s is 1-Hz bins at the inner rate: a band to 500 Hz, no rejection below a few Hz.)
printf '[accuracy]\njitter = [{ f_lo_hz = 1.0, f_hi_hz = 10.0, max_rms_urad = 50.0 },\n  { f_lo_hz = 10.0, f_hi_hz = 500.0, max_rms_urad = 50.0 }]\n' >"$tmp/truth_spec.toml"
expect 0 "elevation: 6.0 s at 2000 Hz" "$tune" report --truth "$truth" \
  --config "$tmp/truth_spec.toml" --out "$tmp/rt"
grep -q '"source": "truth"' "$tmp/rt/report.json" || { echo "FAIL: report.json's source"; fail=1; }
expect 1 "verdict: fail" "$tune" report --truth "$truth" --config "$tmp/strict.toml" --out "$tmp/rt"
expect 0 "elevation: 5.0 s" "$tune" report --truth "$truth" --from-s 1 --out "$tmp/rt"
expect 2 "leaves nothing" "$tune" report --truth "$truth" --from-s 7 --out "$tmp/rt"
expect 2 "line 1: not a gimbal-sim --truth-rates file" "$tune" report --truth "$tmp/paper.log"
sed '5s/.*/0.001500,nan,0,0,0/' "$truth" >"$tmp/bad_truth.csv"
expect 2 "line 5: want five finite numbers" "$tune" report --truth "$tmp/bad_truth.csv"
sed '5s/,0*\([0-9.e-]*\)$/,1,2/' "$truth" >"$tmp/bad_truth.csv"
expect 2 "line 5: want five finite numbers" "$tune" report --truth "$tmp/bad_truth.csv"
printf '[scenario]\ninner_rate_hz = 1000.0\n' >"$tmp/khz.toml"
expect 2 "line 3: t_s 0.0005 is not row 1 at the config's inner rate 1000 Hz" "$tune" report \
  --truth "$truth" --config "$tmp/khz.toml"
expect 2 "" "$sim" --truth-rates --record "$tmp/r.log" --duration 1
expect 2 "" "$sim" --truth-rates --can vcan0

# The board's and the simulator's readers leave [accuracy] to gimbal-tune.
expect 0 "" "$sim" --config "$tmp/spec.toml" --duration 0.5 --bias-estimation on --no-plots --quiet --out "$tmp/s"

exit $fail
