// ARM semihosting on the Cortex-M (BKPT 0xAB): the self-test's console and its exit status.
// QEMU serves it with -semihosting-config enable=on,target=native (docs/mcu.md).
//
// - write0(text): SYS_WRITE0, a NUL-terminated string to the host's stdout.
// - exit(status): SYS_EXIT_EXTENDED (semihosting 2.0) with ADP_Stopped_ApplicationExit and the
//   status as its subcode, so qemu-system-arm exits with that status (plain SYS_EXIT on
//   A32/T32 can only say "success" or "failure"). Never returns.
// Without a debugger or QEMU attached BKPT faults: these are for the emulator and the bench.
#pragma once

namespace gimbal::platform::mcu {

void write0(const char* text);
[[noreturn]] void exit(int status);

}  // namespace gimbal::platform::mcu
