#!/usr/bin/env bash
# gimbal-fw --platform linux with a [board] that names a missing device of one kind: it must
# exit non-zero before the first tick (no report, no --stats-json file) with a message that
# names that device. The devices of the other kinds are made present where this machine can:
# SPI on /dev/null (spidev open() only opens the node), PWM on a fake sysfs tree; CAN and GPIO
# cannot exist here (no CAN in the kernel, no gpiochip), which is why gimbal-fw checks every
# device and lists each missing one.
# Usage: missing_device_test.sh <gimbal-fw> <kind> [emulator and its arguments (cross build)]
set -uo pipefail
fw=$1 kind=$2
emu=()
for a in "${@:3}"; do [[ -n $a ]] && emu+=("$a"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# A fake PWM sysfs: pwmchip0 with channels 0 and 1 exported (plain files, as linux_pwm_tests).
for ch in 0 1; do
  mkdir -p "$tmp/pwm/pwmchip0/pwm$ch"
  for f in period duty_cycle enable; do echo 0 >"$tmp/pwm/pwmchip0/pwm$ch/$f"; done
done
: >"$tmp/pwm/pwmchip0/export"

can='can_interface = "gmbmissing0"'
spi='spi_device = "/dev/null"'
gpio='encoder_chip = "gpiochip-gmbmissing"'
pwm_root="pwm_sysfs_root = \"$tmp/pwm\""
pwm_extra=''
expect=()   # each must appear in the message
absent=()   # each must not (present devices are not reported)
case $kind in
  can) expect=("CAN: socketcan 'gmbmissing0'") ; absent=("SPI:" "PWM:") ;;
  spi) spi='spi_device = "/dev/spidev-gmbmissing9.9"'
       expect=("SPI: spidev '/dev/spidev-gmbmissing9.9'") ; absent=("PWM:") ;;
  gpio_chip) expect=("GPIO: gpiod: cannot open chip 'gpiochip-gmbmissing'") ; absent=("SPI:" "PWM:") ;;
  gpio_line)
    chip=$(find /dev -maxdepth 1 -name "gpiochip*" 2>/dev/null | sort | head -n 1)
    if [[ -z $chip ]]; then
      echo "SKIP: no /dev/gpiochip* on this machine: a missing line needs an existing chip" \
           "(covered by gpiod_edge_source_tests' message format only)"
      exit 77
    fi
    gpio="encoder_chip = \"$chip\"
encoder_offsets = [0, 1, 2, 3, 4, 5, 6, 7, 1023]"
    expect=("line 1023") ;;
  pwm_chip) pwm_extra='pwm_az_chip = 7'
            expect=("PWM: pwm: no PWM chip $tmp/pwm/pwmchip7") ; absent=("SPI:") ;;
  pwm_channel) pwm_extra='pwm_el_channel = 5'
               expect=("PWM: pwm: export did not create $tmp/pwm/pwmchip0/pwm5") ; absent=("SPI:") ;;
  all) spi='spi_device = "/dev/spidev-gmbmissing9.9"'; pwm_root='pwm_sysfs_root = "/nonexistent-gmb-pwm"'
       expect=("(4 of 4)" "CAN: socketcan 'gmbmissing0'" "SPI: spidev '/dev/spidev-gmbmissing9.9'"
               "GPIO: gpiod: cannot open chip 'gpiochip-gmbmissing'" "PWM: pwm: no PWM chip /nonexistent-gmb-pwm/pwmchip0") ;;
  *) echo "unknown kind $kind" >&2; exit 2 ;;
esac
cat >"$tmp/board.toml" <<TOML
[board]
$can
$spi
$gpio
$pwm_root
$pwm_extra
TOML

"${emu[@]}" "$fw" --platform linux --config "$tmp/board.toml" --duration 1 --stats-json "$tmp/stats.json" \
  >"$tmp/out" 2>"$tmp/err"
rc=$?
echo "--- gimbal-fw exit $rc; stderr:"; cat "$tmp/err"; echo "--- stdout:"; cat "$tmp/out"
fail=0
if ((rc == 0)); then echo "FAIL: exit status 0 with a missing device"; fail=1; fi
if [[ -e $tmp/stats.json ]] || grep -q " ticks, mode " "$tmp/out"; then
  echo "FAIL: the loop ran (a report was written)"; fail=1
fi
for e in "${expect[@]}"; do
  grep -qF -- "$e" "$tmp/err" || { echo "FAIL: the message does not name: $e"; fail=1; }
done
for a in "${absent[@]}"; do
  if grep -qF -- "$a" "$tmp/err"; then echo "FAIL: a present device is reported: $a"; fail=1; fi
done
((fail == 0)) && echo "PASS: $kind: exit $rc, the missing device named, no tick"
exit $fail
