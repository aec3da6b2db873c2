#!/bin/bash
# argv_echo.sh FILE ARG...: writes each ARG followed by a NUL byte to FILE, exits 0 (3 when FILE
# cannot be written). run_program_test reads FILE back to see the argv the child received.
# A script of the host, not a compiled program: under qemu user mode (the board builds' ctest)
# a child the test starts runs natively, and a program of the board's architecture would not.
(($# >= 1)) || exit 3
out=$1
shift
if (($#)); then
  printf '%s\0' "$@" >"$out" 2>/dev/null || exit 3
else
  : >"$out" 2>/dev/null || exit 3  # printf would write one NUL for no arguments
fi
