#!/bin/sh
# gimbal-fw-sim and gimbal-sim (--can) on one CAN interface, in real time: the
# INS of the scenario from gimbal-sim, the plant, the DTG, the encoders and the firmware in
# gimbal-fw. gimbal-sim checks from the telemetry that the bias estimates converged and that
# the loop timing is reported; gimbal-fw, which has the truth, that the estimate is within
# 30 deg/h of the true DTG bias (docs/firmware/app.md). POSIX sh (runs in the busybox guest).
# Usage: fw-pair.sh <gimbal-fw> <gimbal-sim> <iface> <seconds> <out-dir> [gimbal-fw config]
#                   [SIGMA[:R]]
# SIGMA[:R]: gimbal-sim's check that both bias sigmas end below SIGMA deg/h and R times (default
# 5) below the first ones reported, as fw-replay.sh's <check> (default 15:5, the native check,
# which the guest passes too).
# GIMBAL_PAIR_FW_CHECK: gimbal-fw's check against the simulated truth (default
# "--check-bias-error-deg-h 30"; the guest's: tools/vcan/run-socketcan-tests).
set -u
fw=$1 sim=$2 iface=$3 secs=$4 out=$5 cfg=${6:-} sigma_spec=${7:-15:5}
case $sigma_spec in
  *:*) sigma_max=${sigma_spec%%:*} min_reduction=${sigma_spec#*:} ;;
  *) sigma_max=$sigma_spec min_reduction=5 ;;
esac
fw_check=${GIMBAL_PAIR_FW_CHECK:---check-bias-error-deg-h 30}
mkdir -p "$out"
start=$(($(date +%s) + 3))
cfg_args=""
[ -n "$cfg" ] && cfg_args="--config $cfg"
# shellcheck disable=SC2086  # cfg_args is empty or two words, fw_check is options
"$fw" --platform sim --can "$iface" --start-at "$start" --duration $((secs + 5)) $cfg_args --trace-ins ${GIMBAL_TRACE_INS:-0} \
  --stats-json "$out/fw.json" $fw_check >"$out/fw.log" 2>&1 &
fw_pid=$!
# shellcheck disable=SC2086
"$sim" --can "$iface" --start-at "$start" --duration "$secs" --check $cfg_args \
  --check-max-sigma "$sigma_max" --check-min-reduction "$min_reduction" \
  --telemetry-json "$out/telemetry.json" >"$out/sim.log" 2>&1
sim_rc=$?
wait "$fw_pid"
fw_rc=$?
echo "fw-pair: gimbal-fw exit $fw_rc, gimbal-sim --check exit $sim_rc"
echo "--- gimbal-fw"; cat "$out/fw.log"
echo "--- gimbal-sim"; cat "$out/sim.log"; cat "$out/telemetry.json" 2>/dev/null | head -40
[ "$fw_rc" = 0 ] && [ "$sim_rc" = 0 ]
