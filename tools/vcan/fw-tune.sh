#!/bin/sh
# A tuning run end to end over CAN (issue 15, deliverable 7; docs/tuning.md): gimbal-fw-sim
# runs the firmware and the simulated gimbal on the interface, gimbal-sim --can sends the
# scenario's INS (a parked vehicle: tools/vcan/tune.toml), and, once the firmware can take it, a
# GMB_CmdTune made by `gimbal-tune command` is sent with cansend as a user would. candump records
# the bus; `gimbal-tune identify` on that recording must recover the simulated gimbal's
# elevation inertia (the config's [plant], which the simulator runs) within LIMIT percent.
# The command is sent again each second (the next E2E counter) until the capture holds the
# run's first GMB_TuneSampleEl (0x191): the firmware takes TUNE only from STABILIZE, which
# it reaches once the estimator is aligned on the INS. POSIX sh (runs in the busybox guest).
# Usage: fw-tune.sh <gimbal-fw> <gimbal-sim> <gimbal-tune> <iface> <out-dir> <config> [LIMIT]
# Environment: GIMBAL_TUNE_SWEEP_S=10 (the sweep's length, s), GIMBAL_TUNE_SEGMENT=1024.
set -u
fw=$1 sim=$2 tune=$3 iface=$4 out=$5 cfg=$6 limit=${7:-10}
sweep=${GIMBAL_TUNE_SWEEP_S:-10}
mkdir -p "$out"
# The commands, made before the run starts (in the emulated guest a process start costs the
# firmware's loop ticks): one per E2E counter value a retry may use.
i=0
while [ "$i" -lt 14 ]; do
  "$tune" command --axis elevation --kind sweep --amplitude 0.5 --f-start 2 --f-end 200 \
    --duration "$sweep" --counter "$i" >>"$out/commands" || exit 2
  i=$((i + 1))
done
start=$(($(date +%s) + 3))
secs=$((sweep + 40))  # an upper bound: both are stopped once the run is recorded
"$fw" --platform sim --can "$iface" --start-at "$start" --duration "$secs" --config "$cfg" \
  --stats-json "$out/fw.json" >"$out/fw.log" 2>&1 &
fw_pid=$!
"$sim" --can "$iface" --start-at "$start" --duration "$secs" --config "$cfg" >"$out/sim.log" 2>&1 &
sim_pid=$!
candump -L "$iface" >"$out/candump.log" 2>/dev/null &
dump_pid=$!
sleep 5
tries=0
started=0
for frame in $(cat "$out/commands"); do
  echo "fw-tune: cansend $iface $frame"
  cansend "$iface" "$frame"
  tries=$((tries + 1))
  sleep 1
  if tail -c 4096 "$out/candump.log" | grep -q ' 191#'; then
    started=1
    break
  fi
done
if [ "$started" = 1 ]; then
  echo "fw-tune: the run started after $tries command(s); recording it until it ends"
  # Until the capture's last 4 kB hold no GMB_TuneSampleEl (the run is over): the sweep's
  # samples are per tick that ran, so where ticks are skipped it takes longer than $sweep s.
  waited=0
  sleep "$sweep"
  while tail -c 4096 "$out/candump.log" | grep -q ' 191#' && [ "$waited" -lt $((2 * sweep)) ]; do
    sleep 1
    waited=$((waited + 1))
  done
else
  echo "fw-tune: FAIL: no GMB_TuneSampleEl on $iface after $tries commands"
fi
kill -TERM "$fw_pid" "$sim_pid" 2>/dev/null
wait "$fw_pid"
fw_rc=$?
wait "$sim_pid" 2>/dev/null
sleep 1
kill "$dump_pid" 2>/dev/null
wait "$dump_pid" 2>/dev/null
echo "--- gimbal-fw (exit $fw_rc)"; cat "$out/fw.log"
echo "--- candump: $(wc -l <"$out/candump.log") frames, $(grep -c ' 191#' "$out/candump.log") GMB_TuneSampleEl"
[ "$started" = 1 ] || exit 1
"$tune" identify "$out/candump.log" --config "$cfg" --segment "${GIMBAL_TUNE_SEGMENT:-1024}" \
  --no-plots --out "$out/identify" --check-inertia-percent "$limit" \
  --max-lost-percent "${GIMBAL_TUNE_MAX_LOST_PERCENT:-1}"
