#!/bin/sh
# gimbal-param against gimbal-fw on a CAN interface (issue 16, deliverable 2;
# docs/tools/gimbal-param.md): gimbal-fw-sim runs the firmware with a parameter store, and
# gimbal-param reads, sets (a group, applied together), refuses what the firmware refuses,
# dumps, reverts, loads the dump back and saves; the next gimbal-fw start runs the saved set.
# POSIX sh (runs in the busybox guest).
# Usage: fw-param.sh <gimbal-fw-sim> <gimbal-param> <iface> <out-dir>
set -u
fw=$1 param=$2 iface=$3 out=$4
rm -rf "$out"
mkdir -p "$out/store"
failures=0
check() { # check <what> <command...>: the command must exit 0
  what=$1
  shift
  if "$@" >"$out/last" 2>&1; then
    echo "fw-param: ok: $what: $(head -c 200 "$out/last" | tr '\n' ' ')"
  else
    echo "fw-param: FAIL: $what (exit $?): $(cat "$out/last")"
    failures=$((failures + 1))
  fi
}
expect_exit() { # expect_exit <status> <what> <command...>
  want=$1 what=$2
  shift 2
  "$@" >"$out/last" 2>&1
  got=$?
  if [ "$got" = "$want" ]; then
    echo "fw-param: ok: $what: exit $got: $(head -c 200 "$out/last" | tr '\n' ' ')"
  else
    echo "fw-param: FAIL: $what: exit $got, expected $want: $(cat "$out/last")"
    failures=$((failures + 1))
  fi
}
expect_output() { # expect_output <text> <what>: the last output holds the text
  if grep -qF "$1" "$out/last"; then :; else
    echo "fw-param: FAIL: $2: no \"$1\" in: $(cat "$out/last")"
    failures=$((failures + 1))
  fi
}
p() { "$param" --can "$iface" --timeout-ms 500 "$@"; }

"$fw" --platform sim --can "$iface" --duration 600 --param-store "$out/store" \
  --stats-json "$out/fw.json" >"$out/fw.log" 2>&1 &
fw_pid=$!
sleep 2
check "info" p info
expect_output "parameters, schema" "info"
# The dump holds every parameter the firmware's info counts (the schema's, not a number here).
count=$(grep -oE '[0-9]+ parameters' "$out/last" | head -n 1)
check "get" p get controller.wn_elevation_hz controller.xi
expect_output "controller.xi = 0.8" "get"
check "set a group" p set controller.wn_elevation_hz=55 controller.xi=0.75
expect_output "2 applied" "set a group"
check "get after the set" p get controller.wn_elevation_hz controller.xi
expect_output "controller.wn_elevation_hz = 55.0" "get after the set"
expect_output "controller.xi = 0.75" "get after the set"
# A restart key (docs/firmware/parameters.md): taken in any mode, run from the next start.
check "set a restart key" p set firmware.telemetry_hz=25
expect_output "1 applied" "set a restart key"
check "get the restart key" p get firmware.telemetry_hz
expect_output "firmware.telemetry_hz = 25" "get the restart key"
expect_exit 1 "an out-of-range set is refused by the firmware" p set controller.xi=-3
expect_output "out of range" "the refusal's reason"
expect_exit 2 "an unknown name" p set controller.no_such_key=1
expect_exit 2 "not a number" p set controller.xi=fast
expect_exit 2 "nan" p set controller.xi=nan
check "dump" p dump "$out/dump.toml"
expect_output "${count:-? parameters}" "dump"
check "revert" p revert
check "get after the revert" p get controller.xi
expect_output "controller.xi = 0.8" "get after the revert"
check "load the dump" p load "$out/dump.toml"
check "get after the load" p get controller.xi
expect_output "controller.xi = 0.75" "get after the load"
check "save" p save
kill -TERM "$fw_pid" 2>/dev/null
wait "$fw_pid"
echo "--- gimbal-fw"; grep -E "parameters|GMB_ParamReq" "$out/fw.log"
# The next start runs the saved set.
"$fw" --platform sim --duration 1 --param-store "$out/store" >"$out/fw2.log" 2>&1
if grep -q "store loaded, 3 keys loaded" "$out/fw2.log"; then
  echo "fw-param: ok: the next start runs the saved set: $(grep 'parameters:' "$out/fw2.log")"
else
  echo "fw-param: FAIL: the next start: $(grep 'parameters:' "$out/fw2.log")"
  failures=$((failures + 1))
fi
if [ "$failures" = 0 ]; then
  echo "fw-param: PASS"
  exit 0
fi
echo "fw-param: FAIL ($failures checks)"
exit 1
