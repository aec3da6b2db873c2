#!/usr/bin/env bash
# gimbal-replay's command line and exit statuses (README "gimbal-replay", docs/tools/replay.md
# "Exit status"): every bad command line exits 2 with the option named, before anything runs;
# a capture that gives no estimate exits 2 with why; the --out folder never reaches a shell.
# Usage: command_line_test.sh <gimbal-replay> <tests/data> <case> [emulator...]
#   cases: shell_out, numbers, exclusive, statuses; the emulator (qemu-aarch64 -L /) runs a
#   board build's gimbal-replay.
set -uo pipefail
data=$2 case=$3
rp=("${@:4}" "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cap=$data/paper_seed1_10s.log
fail=0

# expect STATUS WHAT ARGS...: gimbal-replay ARGS exits STATUS and its stderr names WHAT.
expect() {
  local want=$1 what=$2
  shift 2
  "${rp[@]}" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local got=$?
  if [[ $got != "$want" ]]; then
    echo "FAIL: gimbal-replay $* exited $got, expected $want"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  elif [[ -n $what ]] && ! grep -qF -- "$what" "$tmp/stderr"; then
    echo "FAIL: gimbal-replay $* exited $got without naming '$what'"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  fi
}

case $case in
  shell_out)
    # With the plot command built for a shell, this folder name ran `touch`.
    out="$tmp/x'; touch $tmp/PWNED; echo '"
    "${rp[@]}" estimator "$cap" --quiet --out "$out" --plots >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    [[ $rc == 0 ]] || { echo "FAIL: exit $rc"; cat "$tmp/stderr"; fail=1; }
    [[ ! -e $tmp/PWNED ]] || { echo "FAIL: the --out folder name ran as a shell command"; fail=1; }
    [[ -f $out/summary.json ]] || { echo "FAIL: no summary.json in the folder as named"; fail=1; }
    if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
      [[ -f $out/biases.png ]] || { echo "FAIL: no plot in '$out'"; cat "$tmp/stderr"; fail=1; }
    fi
    ;;
  numbers)
    for i in nan inf -inf 0 -1 1e-300 1e400 abc ""; do
      expect 2 --golden-interval estimator "$cap" --quiet --golden-interval "$i"
    done
    for d in nan inf 0 -1 1e400; do expect 2 --duration motion "$cap" --duration "$d"; done
    for w in nan inf -0.1 11; do expect 2 --smoothing-window motion "$cap" --smoothing-window "$w"; done
    for s in nan inf 0 -1 1e400; do
      expect 2 --check-converged telemetry "$cap" --check-converged "$s"
    done
    for m in nan inf 0.5 1e7; do
      expect 2 --min-reduction telemetry "$cap" --check-converged 15 --min-reduction "$m"
    done
    # 1e13 once overflowed int64 nanoseconds (UB); 1797080000 is the docs' example, before
    # this machine's boot, once epoch 0 and frames before the lead-in.
    for t in nan inf 0 -5 1e13 1e300 abc; do
      expect 2 --start-at retime "$cap" --out "$tmp/play.log" --start-at "$t"
    done
    expect 2 "not a time of this machine's boot" retime "$cap" --out "$tmp/play.log" --start-at 1
    boot=$(awk '{print int('"$(date +%s)"' - $1)}' /proc/uptime)
    expect 2 "not a time of this machine's boot" retime "$cap" --out "$tmp/play.log" \
      --start-at $((boot - 100000))
    expect 2 "before the lead-in" retime "$cap" --out "$tmp/play.log" --start-at $((boot + 10))
    for l in nan inf 3601 1e400; do
      expect 2 --lead-in retime "$cap" --out "$tmp/play.log" --start-at $(($(date +%s) + 60)) \
        --lead-in "$l"
    done
    expect 2 --iface retime "$cap" --out "$tmp/play.log" --start-at $(($(date +%s) + 60)) \
      --iface "a b"
    ;;
  exclusive)
    expect 2 --write-golden estimator "$cap" --golden "$data/paper_seed1_10s.golden.csv" \
      --write-golden "$tmp/g.csv"
    [[ ! -e $tmp/g.csv ]] || { echo "FAIL: the golden file was written"; fail=1; }
    expect 2 --check-running telemetry "$cap" --check-converged 15 --check-running
    expect 2 --min-reduction telemetry "$cap" --min-reduction 2
    expect 2 --plots estimator "$cap" --plots
    expect 2 "" estimator "$cap" --no-such-option
    expect 2 "" estimator
    expect 2 "" nosuchcommand "$cap"
    ;;
  statuses)
    expect 0 "" --help
    expect 0 "" estimator "$cap" --quiet
    expect 0 "" estimator "$cap" --quiet --golden "$data/paper_seed1_10s.golden.csv"
    # Bad captures: an empty file, not a capture, one without INS, one whose every CRC fails.
    : >"$tmp/empty.log"
    printf 'this is not a capture\n\001\002\n' >"$tmp/junk.log"
    grep -vE ' 10[0-3]#' "$cap" >"$tmp/no_ins.log"
    sed -E 's/#../#5A/' "$cap" >"$tmp/bad_crc.log"  # the CRC byte
    for f in empty junk no_ins bad_crc; do
      expect 2 "gimbal-replay: $tmp/$f.log:" estimator "$tmp/$f.log" --quiet
      expect 2 "" motion "$tmp/$f.log" --quiet
    done
    expect 2 "no usable INS sample" estimator "$tmp/no_ins.log" --quiet
    # The streamed outputs (docs/tools/replay.md, "Streaming"): --write-golden writes a history
    # that --golden reads back as the same; --out holds the four files and no partial one; a
    # capture that gives no estimate leaves no outputs, nor the folder it would have made.
    expect 0 "" estimator "$cap" --quiet --write-golden "$tmp/written.golden.csv" --out "$tmp/o"
    expect 0 "" estimator "$cap" --quiet --golden "$tmp/written.golden.csv"
    for f in states.csv history.csv recorded.csv summary.json; do
      [[ -s $tmp/o/$f && ! -e $tmp/o/$f.partial ]] || { echo "FAIL: --out: $f"; fail=1; }
    done
    cmp -s "$tmp/o/history.csv" "$tmp/written.golden.csv" ||
      { echo "FAIL: history.csv is not the --write-golden history"; fail=1; }
    expect 2 "" estimator "$tmp/empty.log" --quiet --out "$tmp/none" --write-golden "$tmp/none.csv"
    [[ ! -e $tmp/none && ! -e $tmp/none.csv && ! -e $tmp/none.csv.partial ]] ||
      { echo "FAIL: a replay without an estimate left outputs"; fail=1; }
    expect 2 "no GMB_TlmStatus" telemetry "$tmp/empty.log" --quiet
    expect 2 "scenario_epoch_us" retime "$tmp/no_ins.log" --out "$tmp/p.log" \
      --start-at $(($(date +%s) + 60))
    ;;
  *)
    echo "unknown case $case"
    exit 2
    ;;
esac
exit $fail
