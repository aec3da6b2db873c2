#!/bin/sh
# Real-time replay of a capture on a CAN interface (issue 5, deliverable 5): canplayer plays a
# capture's INS frames into the interface while gimbal-fw-sim runs the firmware and
# the plant against them, and candump records the bus; the telemetry it recorded must show the
# estimator converging (gimbal-replay telemetry --check-converged). The capture must be of the
# same scenario and seed as gimbal-fw's config (its INS must agree with gimbal-fw's plant): the
# committed tests/data/paper_seed1_10s.log is the paper scenario, seed 1. gimbal-replay retime
# first moves the capture's scenario epoch (and every INS time tag) to the agreed start time.
# POSIX sh (runs in the busybox guest of tools/vcan/run-socketcan-tests, or natively).
# Usage: fw-replay.sh <gimbal-fw> <gimbal-replay> <capture> <iface> <out-dir> <check>
#                     [gimbal-fw config]
#   <check>: SIGMA[:R]: the bias sigmas must end below SIGMA deg/h and R times (default 5)
#            below the prior (gimbal-replay telemetry --check-converged SIGMA --min-reduction R);
#            "running": STABILIZE and aligned only (--check-running)
set -u
fw=$1 rp=$2 cap=$3 iface=$4 out=$5 check=$6 cfg=${7:-}
mkdir -p "$out"
lead=${GIMBAL_REPLAY_LEAD_S:-6}
start=$(($(date +%s) + lead))
cfg_args=""
[ -n "$cfg" ] && cfg_args="--config $cfg"
# The capture's length in whole seconds: its last frame's time (the simulated board clock of
# the recording) rounded up; gimbal-fw runs from now to the start, then that, then 2 s more.
last=$(tail -n 1 "$cap" | sed 's/^(0*\([0-9]*\)\..*/\1/')
secs=$((lead + ${last:-0} + 1 + 2))
echo "fw-replay: gimbal-fw for $secs s; the capture's INS from t = 0 at $start (Unix)"
# shellcheck disable=SC2086  # cfg_args is empty or two words
"$fw" --platform sim --can "$iface" --start-at "$start" --duration "$secs" $cfg_args \
  --stats-json "$out/fw.json" >"$out/fw.log" 2>&1 &
fw_pid=$!
candump -L "$iface" >"$out/candump.log" 2>/dev/null &
dump_pid=$!
# The retimed capture starts with a lead-in frame stamped when it was written: canplayer sends
# it at once and every INS frame at its distance from it, i.e. on the agreed schedule.
# --lead-in: the seconds canplayer takes from here to its first frame (GIMBAL_REPLAY_LEAD_IN).
"$rp" retime "$cap" --start-at "$start" --out "$out/play.log" \
  --lead-in "${GIMBAL_REPLAY_LEAD_IN:-0}" >/dev/null || exit 1
# canplayer above gimbal-fw's SCHED_FIFO 50 (where chrt and the right exist), so that its frames
# leave on schedule while the firmware's loop keeps a CPU busy.
rt=""
if command -v chrt >/dev/null 2>&1 && chrt -f 60 true 2>/dev/null; then rt="chrt -f 60"; fi
echo "fw-replay: canplayer starts at $(date +%s) ${rt:+(under $rt)}"
$rt canplayer -I "$out/play.log" "$iface=can0"
play_rc=$?
wait "$fw_pid"
fw_rc=$?
sleep 1
kill "$dump_pid" 2>/dev/null
wait "$dump_pid" 2>/dev/null
case $check in
  running) check_args="--check-running" ;;
  *:*) check_args="--check-converged ${check%%:*} --min-reduction ${check#*:}" ;;
  *) check_args="--check-converged $check" ;;
esac
# shellcheck disable=SC2086  # check_args is several words
"$rp" telemetry "$out/candump.log" --realtime-capture $check_args --out "$out" \
  >"$out/telemetry.txt" 2>&1
tlm_rc=$?
echo "fw-replay: canplayer exit $play_rc, gimbal-fw exit $fw_rc, telemetry check exit $tlm_rc"
echo "--- gimbal-fw"; cat "$out/fw.log"
echo "--- the telemetry candump recorded"; cat "$out/telemetry.txt"
[ "$play_rc" = 0 ] && [ "$fw_rc" = 0 ] && [ "$tlm_rc" = 0 ]
