#!/usr/bin/env python3
"""gimbal-fw ends when it is told to, however slow its ticks, and refuses bad numbers.

1. A host too slow for the loop: [scenario] plant_substeps = 1000 makes every tick of the
   simulated world take longer than a period. `--duration 1` must end 1 s after the start
   (the report's stop latency within 100 ms), and the stalled loop must be SAFE, with the
   scheduler's stall named as the fatal cause.
2. The same host, no duration: SIGINT must end the run within 100 ms (the report's stop
   latency, measured inside the process from the signal to the loop's exit), however far
   behind the world is when it comes.
3. Bad numbers and bad combinations exit 2 before anything runs.

Usage: run_end_test.py GIMBAL_FW [EMULATOR...]
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

LATENCY_LIMIT_S = 0.1


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def slow_config(d):
    path = os.path.join(d, "slow.toml")
    with open(path, "w") as f:
        f.write("[scenario]\nplant_substeps = 1000\n")
    return path


def report(path):
    with open(path) as f:
        return json.load(f)


def check_stalled_and_stopped(j, what):
    lat = j["stop_latency_s"]
    print(f"{what}: mode {j['mode']}, fatal '{j['fatal_reason']}', stop latency "
          f"{lat * 1e3:.1f} ms, ticks {j['ticks']}, skipped {j['timing']['skipped_ticks']}, "
          f"stalls {j['timing']['stalls']}")
    if lat > LATENCY_LIMIT_S:
        fail(f"{what}: stopped {lat * 1e3:.1f} ms after it was asked to (limit 100 ms)")
    if j["mode"] != "SAFE":
        fail(f"{what}: a loop slower than its period must be SAFE, is {j['mode']}")
    if "scheduler" not in j["fatal_reason"]:
        fail(f"{what}: the fatal cause should be the scheduler's: '{j['fatal_reason']}'")
    if j["health"]["overrun_fatal_events"] < 1:
        fail(f"{what}: no overrun fatal event counted")


def main():
    fw = sys.argv[1]
    emu = sys.argv[2:]
    with tempfile.TemporaryDirectory() as d:
        cfg = slow_config(d)

        # 1. --duration on a slow host.
        out = os.path.join(d, "duration.json")
        t0 = time.monotonic()
        r = subprocess.run(emu + [fw, "--config", cfg, "--duration", "1", "--quiet",
                                  "--stats-json", out], capture_output=True, text=True,
                           timeout=60)
        wall = time.monotonic() - t0
        if r.returncode != 0:
            fail(f"--duration run exited {r.returncode}: {r.stderr}")
        j = report(out)
        check_stalled_and_stopped(j, "--duration 1")
        # The whole process, start-up included: far from the 120 s the defect took.
        if wall > 30:
            fail(f"--duration 1 took {wall:.1f} s of wall time")
        for name in ("dtg_fatal_events", "encoder_unreferenced_events", "time_regressions",
                     "fatal_acknowledged", "bus_recover_requests", "torque_sat_el_ticks"):
            if name not in j["health"]:
                fail(f"the report's health counters lack {name}")

        # 2. SIGINT on a slow host.
        out = os.path.join(d, "sigint.json")
        p = subprocess.Popen(emu + [fw, "--config", cfg, "--stats-json", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # The firmware says it runs once it started; the signal goes after that line.
        for line in p.stdout:
            if line.startswith("gimbal-fw: platform sim"):
                break
        else:
            fail(f"gimbal-fw did not start: {p.stderr.read()}")
        # A second into the run the world is far behind and every wait simulates many periods:
        # the signal lands inside one. What is asserted does not depend on this wait (the stop
        # latency is bounded wherever the signal lands); it makes the case the defect had.
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        try:
            p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            fail("SIGINT was not honoured within 60 s")
        if p.returncode != 0:
            fail(f"the SIGINT run exited {p.returncode}")
        j = report(out)
        lat = j["stop_latency_s"]
        print(f"SIGINT: stop latency {lat * 1e3:.1f} ms after {j['ticks']} ticks, "
              f"{j['timing']['skipped_ticks']} skipped")
        if lat > LATENCY_LIMIT_S:
            fail(f"SIGINT: stopped {lat * 1e3:.1f} ms after the signal (limit 100 ms)")

    # 3. Bad numbers and combinations: exit 2, nothing run.
    bad = [["--duration", "nan"], ["--duration", "inf"], ["--duration", "-1"],
           ["--duration", "1e30"], ["--start-at", "nan"], ["--trace-ins", "-1"],
           ["--check-bias-error-deg-h", "0"], ["--check-bias-error-sigmas", "nan"],
           ["--no-such-option"], ["--platform", "linux", "--check-bias-error-deg-h", "30"],
           ["--start-at", "1700000000"],  # without --can nothing uses it
           ["--can", "vcan0", "--start-at", "1"],  # 1970: before this machine booted
           ["--can", "vcan0", "--start-at", "1e13"]]  # no monotonic time (was signed overflow)
    for args in bad:
        r = subprocess.run(emu + [fw] + args + ["--print-config"], capture_output=True,
                           text=True, timeout=60)
        if r.returncode != 2:
            fail(f"{' '.join(args)}: exit {r.returncode}, want 2 ({r.stderr.strip()})")
        if not r.stderr.strip():
            fail(f"{' '.join(args)}: refused without a message")
    print(f"{len(bad)} bad command lines refused with exit 2")
    print("PASS")


if __name__ == "__main__":
    main()
