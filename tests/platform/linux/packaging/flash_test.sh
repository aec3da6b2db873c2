#!/usr/bin/env bash
# shellcheck disable=SC2015,SC2016  # ok/bad chains; unit lines with literal ${...}
# tools/flash without a board: tiny packages built here with dpkg-deb --build (arm64, amd64),
# and ssh/scp replaced on PATH by a fake that logs every call and plays a board of a given
# architecture. Checks: --dry-run prints every command and runs none (the fake's log stays
# empty); a package of another architecture is refused, saying both, in --dry-run (--arch,
# default arm64) and in a real run (the board's dpkg --print-architecture), before any copy;
# a real run runs the steps in order. Usage: flash_test.sh <tools/flash>
set -uo pipefail
flash=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

for a in arm64 amd64; do
  mkdir -p "$tmp/pkg-$a/DEBIAN"
  printf 'Package: gimbal-fw\nVersion: 0.1.0\nArchitecture: %s\nMaintainer: test <t@localhost>\nDescription: flash test\n' \
    "$a" >"$tmp/pkg-$a/DEBIAN/control"
  dpkg-deb --root-owner-group --build "$tmp/pkg-$a" "$tmp/gimbal-fw_0.1.0_$a.deb" >/dev/null ||
    { echo "FAIL: dpkg-deb --build"; exit 1; }
done
arm=$tmp/gimbal-fw_0.1.0_arm64.deb amd=$tmp/gimbal-fw_0.1.0_amd64.deb

# The fake board: logs "ssh|scp <args>", answers the architecture query with $FAKE_ARCH.
mkdir -p "$tmp/bin"
for tool in ssh scp; do
  cat >"$tmp/bin/$tool" <<FAKE
#!/usr/bin/env bash
echo "$tool \$*" >>"$tmp/calls"
if [[ "\$*" == *"dpkg --print-architecture"* ]]; then echo "\${FAKE_ARCH:-arm64}"; fi
exit 0
FAKE
  chmod +x "$tmp/bin/$tool"
done
export PATH=$tmp/bin:$PATH

flash() { rm -f "$tmp/calls"; "$flash" "$@" >"$tmp/out" 2>&1; echo $? >"$tmp/rc"; }
rc() { cat "$tmp/rc"; }
has() { grep -qF -- "$1" "$tmp/out"; }
calls() { [[ -f $tmp/calls ]] && cat "$tmp/calls"; }

# 1. --dry-run, arm64 package, default board arch arm64: every step printed, none run.
flash --host board1 --user ops --dry-run "$arm"
[[ $(rc) == 0 ]] && ok "dry run exit 0" || { cat "$tmp/out"; bad "dry run exit $(rc)"; }
for c in "+ ssh -o BatchMode=yes -o ConnectTimeout=10 ops@board1 dpkg --print-architecture" \
         "+ scp -o BatchMode=yes -o ConnectTimeout=10 $arm ops@board1:/tmp/gimbal-fw_0.1.0_arm64.deb" \
         "ops@board1 sudo dpkg -i /tmp/gimbal-fw_0.1.0_arm64.deb" \
         "ops@board1 sudo systemctl daemon-reload" \
         "ops@board1 sudo systemctl restart gimbal-fw.service" \
         "ops@board1 systemctl --no-pager --full status gimbal-fw.service" \
         "ops@board1 sudo journalctl --no-pager -n 30 -u gimbal-fw.service" \
         "dry run: nothing was run"; do
  has "$c" && ok "dry run prints: $c" || bad "dry run does not print: $c"
done
[[ -z $(calls) ]] && ok "dry run ran no ssh/scp" || bad "dry run ran: $(calls)"
cat "$tmp/out"

# 2. --dry-run, amd64 package, board arm64 (default): refused, exit 3, nothing copied.
flash --host board1 --dry-run "$amd"
[[ $(rc) == 3 ]] && ok "amd64 package refused for the default arm64 board (exit 3)" || bad "exit $(rc), expected 3"
has "refusing: gimbal-fw_0.1.0_amd64.deb is built for amd64 but the board board1 is arm64" &&
  ok "the refusal names both architectures" || { cat "$tmp/out"; bad "refusal message"; }
has "+ scp" && bad "refused, yet a copy was printed" || ok "refused before any copy"
[[ -z $(calls) ]] || bad "refused dry run ran: $(calls)"

# 3. --dry-run --arch amd64: the amd64 package passes, the arm64 one is refused.
flash --host board1 --dry-run --arch amd64 "$amd"
[[ $(rc) == 0 ]] && ok "--arch amd64 takes the amd64 package" || bad "--arch amd64: exit $(rc)"
flash --host board1 --dry-run --arch amd64 "$arm"
[[ $(rc) == 3 ]] && has "built for arm64 but the board board1 is amd64" &&
  ok "--arch amd64 refuses the arm64 package" || { cat "$tmp/out"; bad "--arch amd64 with arm64"; }

# 4. A real run on the fake arm64 board: the steps in order.
FAKE_ARCH=arm64 flash --host board1 "$arm"
[[ $(rc) == 0 ]] && ok "real run exit 0" || { cat "$tmp/out"; bad "real run exit $(rc)"; }
expected="ssh -o BatchMode=yes -o ConnectTimeout=10 board1 dpkg --print-architecture
scp -o BatchMode=yes -o ConnectTimeout=10 $arm board1:/tmp/gimbal-fw_0.1.0_arm64.deb
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 sudo dpkg -i /tmp/gimbal-fw_0.1.0_arm64.deb
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 rm -f /tmp/gimbal-fw_0.1.0_arm64.deb
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 sudo systemctl daemon-reload
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 sudo systemctl restart gimbal-fw.service
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 systemctl --no-pager --full status gimbal-fw.service
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 sudo journalctl --no-pager -n 30 -u gimbal-fw.service
ssh -o BatchMode=yes -o ConnectTimeout=10 board1 systemctl is-active --quiet gimbal-fw.service"
[[ $(calls) == "$expected" ]] && ok "real run: the steps in order" ||
  { echo "--- got"; calls; echo "--- expected"; echo "$expected"; bad "real run steps"; }

# 5. A real run on a fake amd64 board with the arm64 package: refused after the query only.
FAKE_ARCH=amd64 flash --host board1 "$arm"
[[ $(rc) == 3 ]] && has "built for arm64 but the board board1 is amd64" &&
  ok "real run: the amd64 board refuses the arm64 package" || { cat "$tmp/out"; bad "real refusal"; }
[[ $(calls) == "ssh -o BatchMode=yes -o ConnectTimeout=10 board1 dpkg --print-architecture" ]] &&
  ok "real refusal: only the architecture was asked" || bad "real refusal ran: $(calls)"

# 6. Bad command lines and packages.
flash --dry-run "$arm"
[[ $(rc) == 2 ]] && ok "no --host: exit 2" || bad "no --host: exit $(rc)"
flash --host b --dry-run "$tmp/none.deb"
[[ $(rc) == 2 ]] && has "no such package: $tmp/none.deb" && ! grep -q "deb 2\$" "$tmp/out" &&
  ok "missing package: exit 2, named" || { cat "$tmp/out"; bad "missing package: exit $(rc)"; }
echo junk >"$tmp/junk.deb"
flash --host b --dry-run "$tmp/junk.deb"
[[ $(rc) == 2 ]] && has "not a Debian package" && ok "not a .deb: exit 2" || bad "junk: exit $(rc)"

((fail == 0)) && echo "PASS: tools/flash"
exit $fail
