#!/usr/bin/env bash
# gimbal-param as a process (docs/tools/gimbal-param.md): every number and file a user gives is
# checked before the bus is opened (exit 2 with the reason), and an interface that cannot be
# opened is exit 3 naming it. The requests themselves are tested in-process (ParamClient.*) and
# against gimbal-fw on vcan (tools/vcan/fw-param.sh).
# Usage: command_line_test.sh <gimbal-param> [emulator and its arguments]
set -uo pipefail
param=$1
emu=()
for a in "${@:2}"; do [[ -n $a ]] && emu+=("$a"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# expect STATUS WHAT ARGS...
expect() {
  local want=$1 what=$2
  shift 2
  "${emu[@]}" "$param" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local got=$?
  if [[ $got != "$want" ]]; then
    echo "FAIL: gimbal-param $* exited $got, expected $want"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  elif [[ -n $what ]] && ! cat "$tmp/stderr" "$tmp/stdout" | grep -qF -- "$what"; then
    echo "FAIL: gimbal-param $* exited $got without saying '$what'"
    sed 's/^/  stderr: /' "$tmp/stderr" | head -5
    fail=1
  fi
}

nobus=(--can gimbal-param-test-no-such-if)
expect 0 "dump" --help
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set controller.xi=nan
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set controller.xi=fast
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set controller.xi=0.8x
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set controller.xi=1e400
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set =3
expect 2 "is not NAME=NUMBER" "${nobus[@]}" set controller.xi
expect 2 "not in [1, 60000]" --timeout-ms 0 "${nobus[@]}" info
expect 2 "not a finite number" --timeout-ms nan "${nobus[@]}" info
expect 2 "" --attempts 0 "${nobus[@]}" info
expect 2 "A subcommand is required" "${nobus[@]}"
expect 2 "does not exist" "${nobus[@]}" load "$tmp/none.toml"
printf 'speed = 1\n[params]\n' >"$tmp/unknown.toml"
expect 2 'unknown key "speed"' "${nobus[@]}" load "$tmp/unknown.toml"
printf '[params]\n"controller.xi" = nan\n' >"$tmp/nan.toml"
expect 2 '"controller.xi" is nan' "${nobus[@]}" load "$tmp/nan.toml"
printf '[params\n' >"$tmp/syntax.toml"
expect 2 "syntax.toml" "${nobus[@]}" load "$tmp/syntax.toml"
head -c 5000000 /dev/zero | tr '\0' '#' >"$tmp/huge.toml"
expect 2 "larger than" "${nobus[@]}" load "$tmp/huge.toml"
# Good input, no bus: exit 3 naming the interface.
expect 3 "gimbal-param-test-no-such-if" "${nobus[@]}" set controller.xi=inf
expect 3 "gimbal-param-test-no-such-if" "${nobus[@]}" info
if ((fail)); then
  echo "command_line_test: FAIL"
  exit 1
fi
echo "command_line_test: PASS"
