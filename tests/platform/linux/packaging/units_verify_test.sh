#!/usr/bin/env bash
# systemd-analyze verify on the packaged units (from package_test.sh's extracted tree). The
# only change: ExecStart's /usr/bin/gimbal-fw points at the extracted binary, since verify
# checks that the command exists and the package is not installed here. Any warning about
# the units fails the test. Exit 77 (ctest: skipped) without systemd-analyze.
# Usage: units_verify_test.sh <out of package_test.sh>
set -uo pipefail
out=$(realpath "$1")
if ! command -v systemd-analyze >/dev/null; then
  echo "SKIP: systemd-analyze not found (apt-get install systemd): the units are not verified"
  exit 77
fi
root=$out/root
[[ -f $root/lib/systemd/system/gimbal-fw.service ]] || { echo "FAIL: no extracted package in $root"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s#/usr/bin/gimbal-fw#$root/usr/bin/gimbal-fw#g" "$root/lib/systemd/system/gimbal-fw.service" \
  >"$tmp/gimbal-fw.service"
cp "$root/lib/systemd/system/gimbal-can@.service" "$tmp/"
cp "$tmp/gimbal-can@.service" "$tmp/gimbal-can@can0.service"
cd "$tmp" || exit 1
systemd-analyze verify ./gimbal-fw.service ./gimbal-can@.service ./gimbal-can@can0.service \
  >verify.log 2>&1
rc=$?
cat verify.log
if ((rc != 0)); then echo "FAIL: systemd-analyze verify exit $rc"; exit 1; fi
if grep -i 'gimbal' verify.log; then echo "FAIL: systemd-analyze warns about the units"; exit 1; fi
# verify checks the first ExecStart= command only: every Exec*= command must exist here too.
fail=0
while IFS= read -r line; do
  cmd=${line#*=}
  cmd=${cmd##[-@:+!]}
  cmd=${cmd%% *}
  if [[ -x $cmd ]]; then echo "ok: executable: $cmd"; else echo "FAIL: not executable: $cmd ($line)"; fail=1; fi
done < <(grep -hE '^Exec[A-Za-z]+=' ./gimbal-fw.service ./gimbal-can@.service)
((fail == 0)) || exit 1
echo "PASS: systemd-analyze verify: gimbal-fw.service, gimbal-can@.service (and @can0): no warning"
