#!/usr/bin/env bash
# The board's gimbal-fw links no simulator: its symbol table (nm -C of the toolchain) holds the
# firmware and nothing of namespace gimbal::sim, the simulated room (platform/sim: the plant,
# the lock-step board, the closed-loop runners, the simulated devices, the motion and sensor
# models, the scenario's config). gimbal-fw-sim, built from the same sources plus the simulated
# platform, must hold them (so that the pattern below is known to match).
# Usage: board_binary_symbols_test.sh NM GIMBAL_FW GIMBAL_FW_SIM
set -euo pipefail
nm=$1
board=$2
sim=$3
simulator='gimbal::sim::'
firmware='gimbal::fw::Firmware::inner_task'

board_syms=$("$nm" -C "$board")
sim_syms=$("$nm" -C "$sim")
if ! grep -q "$firmware" <<<"$board_syms"; then
  echo "FAIL: $board has no $firmware: not the firmware, or stripped"
  exit 1
fi
if ! grep -qE "$simulator" <<<"$sim_syms"; then
  echo "FAIL: $sim holds none of the simulator's symbols: the pattern no longer matches them"
  exit 1
fi
found=$(grep -E "$simulator" <<<"$board_syms" | sed 's/^[0-9a-f]* *[A-Za-z] //' | sort -u || true)
if [[ -n $found ]]; then
  echo "FAIL: the board's gimbal-fw links simulator code ($(wc -l <<<"$found") symbols), e.g.:"
  head -20 <<<"$found"
  exit 1
fi
echo "PASS: $board: the firmware, no simulator symbol ($(grep -cE "$simulator" <<<"$sim_syms") in gimbal-fw-sim)"
