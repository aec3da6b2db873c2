#!/usr/bin/env bash
# shellcheck disable=SC2015,SC2016  # ok/bad chains; unit lines with literal ${...}
# Builds the gimbal-fw .deb with cpack from a build tree and checks it with dpkg-deb: the
# architecture is the build's target, the files are where the service expects them, the two
# /etc files are conffiles, the maintainer scripts are there, the units have their key lines,
# and (when the package is for this machine) the packaged config loads in the packaged binary.
# Leaves the package, its control files and its extracted tree in <out> for the next tests.
# Usage: package_test.sh <build-dir> <expected-arch> <version> <out> [emulator (cross build)]
set -uo pipefail
build=$1 arch=$2 version=$3 out=$4
emu=()
for a in "${@:5}"; do [[ -n $a ]] && emu+=("$a"); done
rm -rf "$out" && mkdir -p "$out"
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

t0=$SECONDS
if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out/cpack" >"$out/cpack.log" 2>&1; then
  cat "$out/cpack.log"; echo "FAIL: cpack"; exit 1
fi
deb=$out/cpack/gimbal-fw_${version}_${arch}.deb
[[ -f $deb ]] || { ls -l "$out/cpack"; echo "FAIL: no $deb"; exit 1; }
ln -sf "cpack/$(basename "$deb")" "$out/gimbal-fw.deb"
echo "built $(basename "$deb") ($(stat -c %s "$deb") bytes) in $((SECONDS - t0)) s"

field() { dpkg-deb -f "$deb" "$1"; }
[[ $(field Package) == gimbal-fw ]] && ok "Package gimbal-fw" || bad "Package: $(field Package)"
[[ $(field Architecture) == "$arch" ]] && ok "Architecture $arch" || bad "Architecture: $(field Architecture), expected $arch"
[[ $(field Version) == "$version" ]] && ok "Version $version" || bad "Version: $(field Version)"
for d in libgpiod2 libfmt9 libtomlplusplus3 iproute2 systemd; do
  field Depends | grep -q "$d" && ok "Depends on $d" || bad "Depends lacks $d: $(field Depends)"
done

dpkg-deb -c "$deb" >"$out/contents"
for f in ./usr/bin/gimbal-fw ./etc/gimbal/gimbal-fw.toml ./etc/default/gimbal-can \
         ./lib/systemd/system/gimbal-fw.service ./lib/systemd/system/gimbal-can@.service \
         ./usr/share/doc/gimbal-fw/board.md; do
  grep -qE " $f\$" "$out/contents" && ok "contains $f" || bad "missing $f"
done
grep -qE '^-rwxr-xr-x .* \./usr/bin/gimbal-fw$' "$out/contents" && ok "gimbal-fw is 0755" ||
  bad "gimbal-fw mode: $(grep gimbal-fw\$ "$out/contents")"

dpkg-deb -e "$deb" "$out/control"
for f in /etc/gimbal/gimbal-fw.toml /etc/default/gimbal-can; do
  grep -qx "$f" "$out/control/conffiles" 2>/dev/null && ok "conffile $f" || bad "not a conffile: $f"
done
for s in postinst prerm postrm; do
  [[ -x $out/control/$s ]] && ok "$s executable" || bad "no executable $s"
done

dpkg-deb -x "$deb" "$out/root"
# The label must be the binary's: ELF e_machine (bytes 18-19) 0x3e x86-64, 0xb7 AArch64, 0x28 ARM.
machine=$(od -An -tx1 -j18 -N2 "$out/root/usr/bin/gimbal-fw" | tr -d ' \n')
case $arch in amd64) want=3e00 ;; arm64) want=b700 ;; armhf) want=2800 ;; *) want=$machine ;; esac
[[ $machine == "$want" ]] && ok "gimbal-fw is an ELF for $arch (e_machine $machine)" ||
  bad "gimbal-fw's ELF machine $machine is not $arch's ($want)"
unit=$out/root/lib/systemd/system/gimbal-fw.service
for l in 'Type=notify' 'WatchdogSec=1s' 'Restart=on-failure' 'RestartPreventExitStatus=2' \
         'NotifyAccess=main' 'LimitRTPRIO=90' \
         'LimitMEMLOCK=infinity' 'CPUAffinity=3' \
         'BindsTo=gimbal-can@can0.service sys-subsystem-net-devices-can0.device' \
         'After=gimbal-can@can0.service sys-subsystem-net-devices-can0.device' \
         'ExecStart=/usr/bin/gimbal-fw --platform linux --config /etc/gimbal/gimbal-fw.toml' \
         'WantedBy=multi-user.target'; do
  grep -qxF "$l" "$unit" && ok "gimbal-fw.service: $l" || bad "gimbal-fw.service lacks: $l"
done
can=$out/root/lib/systemd/system/gimbal-can@.service
for l in 'Type=oneshot' 'RemainAfterExit=yes' 'BindsTo=sys-subsystem-net-devices-%i.device' \
         'ExecStart=/sbin/ip link set %i type can bitrate ${CAN_BITRATE} restart-ms ${CAN_RESTART_MS}' \
         'ExecStart=/sbin/ip link set %i up'; do
  grep -qxF "$l" "$can" && ok "gimbal-can@.service: $l" || bad "gimbal-can@.service lacks: $l"
done
grep -qx 'CAN_BITRATE=1000000' "$out/root/etc/default/gimbal-can" &&
  grep -qx 'CAN_RESTART_MS=100' "$out/root/etc/default/gimbal-can" &&
  ok "/etc/default/gimbal-can: 1 Mbit/s, restart-ms 100" || bad "/etc/default/gimbal-can values"

# The config the package installs must be one gimbal-fw accepts (and be the board's map).
# The loader refuses a CPU this machine lacks (cpus = [3] needs 4 CPUs, as the board has):
# on a smaller machine the check runs on a copy with cpus = [0].
native=0
[[ $arch == "$(dpkg --print-architecture)" ]] && native=1
if ((native)) || ((${#emu[@]} > 0)); then
  cfg=$out/root/etc/gimbal/gimbal-fw.toml cpus='cpus = [3]'
  if (($(nproc --all) < 4)); then
    sed 's/^cpus = \[3\]$/cpus = [0]/' "$cfg" >"$out/gimbal-fw-cpu0.toml"
    cfg=$out/gimbal-fw-cpu0.toml cpus='cpus = [0]'
    echo "note: $(nproc --all) CPUs here: the packaged config is loaded with cpus = [0]"
  fi
  if "${emu[@]}" "$out/root/usr/bin/gimbal-fw" --config "$cfg" --print-config \
      >"$out/print-config" 2>&1; then
    for l in 'priority = 80' "$cpus" 'lock_memory = true' 'can_interface = "can0"' \
             'spi_device = "/dev/spidev0.0"' 'encoder_offsets = [0, 1, 2, 3, 4, 5, 6, 7, 8]' \
             'pwm_el_channel = 1'; do
      grep -qxF "$l" "$out/print-config" && ok "packaged config: $l" || bad "packaged config lacks $l"
    done
  else
    cat "$out/print-config"; bad "the packaged gimbal-fw refuses the packaged config"
  fi
  # The written-out Depends must hold every library package dpkg-shlibdeps finds.
  if ((native)) && command -v dpkg-shlibdeps >/dev/null; then
    mkdir -p "$out/shlibdeps/debian" && : >"$out/shlibdeps/debian/control"
    shl=$(cd "$out/shlibdeps" && dpkg-shlibdeps -O -e"$out/root/usr/bin/gimbal-fw" 2>/dev/null)
    for p in $(echo "${shl#shlibs:Depends=}" | tr ',' '\n' | awk '{print $1}'); do
      field Depends | tr ',' '\n' | awk '{print $1}' | grep -qxF "$p" && ok "Depends has $p (dpkg-shlibdeps)" ||
        bad "Depends lacks $p, which dpkg-shlibdeps finds: $shl"
    done
  fi
else
  file "$out/root/usr/bin/gimbal-fw" 2>/dev/null || true
  echo "note: a $arch package on $(dpkg --print-architecture): its binary and config are not run here"
fi
((fail == 0)) && echo "PASS: $(basename "$deb")"
exit $fail
