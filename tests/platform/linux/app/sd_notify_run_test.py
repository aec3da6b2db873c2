#!/usr/bin/python3
"""gimbal-fw under a stand-in for systemd: it binds the notification socket (abstract, as
systemd's is), runs `gimbal-fw-sim` with NOTIFY_SOCKET and WATCHDOG_USEC set, and
checks the datagrams: READY=1 first (with a STATUS line), WATCHDOG=1 from the running loop at
most once per WATCHDOG_USEC/2 and at least a few times, STOPPING=1 last; with WATCHDOG_PID
naming another process, no WATCHDOG=1 at all.
Usage: sd_notify_run_test.py <gimbal-fw> [emulator and its arguments (cross build)]"""
import os
import socket
import subprocess
import sys
import tempfile
import time

FW = [a for a in sys.argv[2:] if a] + [sys.argv[1]]
# This test is about the notifications, not the health monitor: on a slow build (sanitizers,
# qemu) overruns and late DTG samples must not latch a fatal fault, which ends the feeding
# (that path is tested in linux_sd_notify_tests).
CONFIG = tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False)
CONFIG.write("[firmware]\nfatal_consecutive_overruns = 0\nfatal_tick_lateness_ms = 0\n"
             "[firmware.health]\n"
             "dtg_fatal_consecutive = 100000\nencoder_fatal_consecutive = 100000\n")
CONFIG.close()


def run(duration_s, watchdog_usec, watchdog_pid=None):
    name = f"\0gimbal-fw-notify-test-{os.getpid()}-{watchdog_usec}"
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(name)
    env = dict(os.environ, NOTIFY_SOCKET="@" + name[1:], WATCHDOG_USEC=str(watchdog_usec))
    if watchdog_pid is not None:
        env["WATCHDOG_PID"] = str(watchdog_pid)
    t0 = time.monotonic()
    proc = subprocess.Popen(FW + ["--platform", "sim", "--config", CONFIG.name,
                                  "--duration", str(duration_s), "--quiet"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    msgs = []
    sock.settimeout(0.2)
    while True:
        try:
            msgs.append(sock.recv(4096).decode())
        except socket.timeout:
            if proc.poll() is not None:
                wall_s = time.monotonic() - t0  # >= the process's lifetime
                break
    sock.setblocking(False)
    try:
        while True:
            msgs.append(sock.recv(4096).decode())
    except BlockingIOError:
        pass
    out, err = proc.communicate()
    sock.close()
    print(f"gimbal-fw exit {proc.returncode}; {len(msgs)} messages: "
          f"{[m.splitlines()[0] for m in msgs][:3]} ... {msgs[-1:]}")
    if err:
        print("stderr:", err.decode())
    return proc.returncode, msgs, wall_s


failures = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)


# 1.5 s at WATCHDOG_USEC = 200 ms: fed every 100 ms.
rc, msgs, wall_s = run(1.5, 200_000)
check(rc == 0, "exit status 0")
check(len(msgs) >= 2 and msgs[0].startswith("READY=1\nSTATUS=running on sim, inner 2000 Hz"),
      f"READY=1 with its STATUS first: {msgs[:1]}")
check(msgs[-1:] == ["STOPPING=1"], f"STOPPING=1 last: {msgs[-1:]}")
wd = sum(1 for m in msgs if m == "WATCHDOG=1")
# Sent at least 100 ms apart on the monotonic clock, the first at the first tick: at most
# wall / 0.1 + 1 in the process's lifetime (3000 ticks take longer than 1.5 s when ticks are
# skipped); at least 5 even on a loaded machine (a loop that did not tick would send none).
most = int(wall_s / 0.1) + 1
check(5 <= wd <= most, f"WATCHDOG=1 count {wd} in [5, {most}] ({wall_s:.2f} s of wall time)")
check(all(m in ("WATCHDOG=1", "STOPPING=1") for m in msgs[1:]), "nothing else sent")

# The watchdog belongs to another process (WATCHDOG_PID): not fed.
rc, msgs, _ = run(0.5, 200_000, watchdog_pid=1)
check(rc == 0, "exit status 0 (WATCHDOG_PID of another process)")
check(msgs[:1] and msgs[0].startswith("READY=1") and "watchdog off" in msgs[0],
      f"READY=1, watchdog off: {msgs[:1]}")
check("WATCHDOG=1" not in msgs, "no WATCHDOG=1 for another process's watchdog")

os.unlink(CONFIG.name)
sys.exit(1 if failures else 0)
