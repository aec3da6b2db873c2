#!/usr/bin/env bash
# gimbal-sim's command line (docs: README "gimbal-sim"): every bad command line is exit 2 with
# a message, before anything runs; the --out folder never reaches a shell.
# Usage: command_line_test.sh <gimbal-sim> <case> [emulator and its arguments (cross build)]
#   cases: shell_out, numbers, exclusive, seed_overflow, statuses, overlays
set -uo pipefail
sim=$1 case=$2
configs=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../tools/configs" && pwd)  # before the cd below
emu=()
for a in "${@:3}"; do [[ -n $a ]] && emu+=("$a"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/run"
cd "$tmp/run" || exit 1  # gimbal-sim's default --out, out/gimbal-sim, lands here
fail=0

# expect STATUS WHAT ARGS...: gimbal-sim ARGS exits STATUS, and its stderr names WHAT (the
# refused option: a --can run that got past its checks would also exit 2, on the socket).
expect() {
  local want=$1 what=$2
  shift 2
  "${emu[@]}" "$sim" "$@" --no-plots --quiet >"$tmp/stdout" 2>"$tmp/stderr"
  local got=$?
  if [[ $got != "$want" ]]; then
    echo "FAIL: gimbal-sim $* exited $got, expected $want"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  elif [[ -n $what ]] && ! grep -qF -- "$what" "$tmp/stderr"; then
    echo "FAIL: gimbal-sim $* exited $got without naming '$what'"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  elif [[ $want == 2 && -e out/gimbal-sim/summary.json ]]; then
    echo "FAIL: gimbal-sim $* exited 2 but ran (summary.json written)"
    fail=1
  fi
  rm -rf out
}

case $case in
  shell_out)
    # The folder name of the issue: with the plot command built for a shell, touch ran.
    out="$tmp/x'; touch $tmp/PWNED; echo '"
    "${emu[@]}" "$sim" --duration 0.5 --bias-estimation on --quiet --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    [[ $rc == 0 ]] || { echo "FAIL: exit $rc"; cat "$tmp/stderr"; fail=1; }
    [[ ! -e $tmp/PWNED ]] || { echo "FAIL: the --out folder name ran as a shell command"; fail=1; }
    [[ -f $out/summary.json ]] || { echo "FAIL: no summary.json in the folder as named"; fail=1; }
    if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
      # The plot script got the folder as one argument: its plots are there.
      [[ -f $out/fig5_drift_filter_on.png ]] || { echo "FAIL: no plot in '$out'"; cat "$tmp/stderr"; fail=1; }
    fi
    ;;
  numbers)
    for d in nan NaN inf -inf 0 -1 1e400 abc ""; do expect 2 --duration --duration "$d"; done
    # Finite and positive, but no run: more series than memory holds, or no estimator step.
    expect 2 scenario.duration_s --duration 1e12
    expect 2 "estimator step" --duration 1e-300
    for r in 0 -1 1.5 100001 0x10 010; do expect 2 --runs --runs "$r"; done
    for t in 0 -1 257 nan; do expect 2 --threads --threads "$t"; done
    for s in -1 9223372036854775808 18446744073709551616 1e3 0x10; do expect 2 --seed --seed "$s"; done
    expect 2 --check-max-sigma --can vcan0 --check --check-max-sigma nan
    expect 2 --check-min-reduction --can vcan0 --check --check-min-reduction inf
    expect 2 --start-at --can vcan0 --start-at nan
    expect 2 --start-at --can vcan0 --start-at -5
    expect 2 --can --can "bad iface"
    expect 2 --record-iface --record "$tmp/c.log" --record-iface "a b"
    ;;
  exclusive)
    expect 2 --check --check
    expect 2 --start-at --start-at 100
    expect 2 --telemetry-json --telemetry-json "$tmp/t.json"
    expect 2 --check-max-sigma --can vcan0 --check-max-sigma 10
    expect 2 --check-min-reduction --can vcan0 --check-min-reduction 3
    expect 2 --record-iface --record-iface can1
    expect 2 --runs --can vcan0 --runs 2
    expect 2 --threads --can vcan0 --threads 2
    expect 2 --bias-estimation --can vcan0 --bias-estimation on
    expect 2 --out --can vcan0 --out "$tmp/o"
    expect 2 --record-iface --can vcan0 --record "$tmp/c.log" --record-iface can1
    expect 2 --runs --record "$tmp/c.log" --runs 2
    expect 2 --threads --record "$tmp/c.log" --threads 2
    expect 2 --bias-estimation --record "$tmp/c.log" --bias-estimation both
    ;;
  seed_overflow)
    # The largest seed is 2^63 - 1: a second run would need 2^63. Refused before any run.
    expect 2 seed --seed 9223372036854775807 --runs 2 --duration 1
    if grep -q "bias estimation" "$tmp/stdout"; then
      echo "FAIL: a run executed before the seed overflow was refused"
      fail=1
    fi
    expect 0 "" --seed 9223372036854775806 --runs 2 --duration 0.1 --bias-estimation on
    ;;
  statuses)
    expect 0 "" --help
    expect 2 --bogus --bogus                    # CLI11: ExtrasError, 109
    expect 2 --duration --duration              # ArgumentMismatch, 114
    expect 2 --config --config "$tmp/missing.toml"  # ValidationError, 105
    expect 2 --bias-estimation --bias-estimation maybe
    expect 2 extra-positional extra-positional
    ;;
  overlays)
    # tools/configs/: the correlated INS and the nine-state estimator load together, and the
    # effective config says so.
    if ! "${emu[@]}" "$sim" --config "$configs/correlated_ins_gm30.toml" \
        --config "$configs/nine_state_filter_gm30.toml" --print-config >"$tmp/stdout" 2>"$tmp/stderr"; then
      echo "FAIL: gimbal-sim --print-config with the overlays of tools/configs"
      sed 's/^/  stderr: /' "$tmp/stderr" | head -5
      fail=1
    fi
    for want in 'euler_error_model = "gauss_markov"' 'ins_error_model = "gauss_markov"' \
        'euler_tau_s = 30.0'; do
      grep -qF -- "$want" "$tmp/stdout" || { echo "FAIL: the effective config has no '$want'"; fail=1; }
    done
    ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
exit $fail
