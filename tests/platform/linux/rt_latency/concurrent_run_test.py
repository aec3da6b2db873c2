#!/usr/bin/env python3
"""gimbal-rt-latency --concurrent-cpu end to end with the real cyclictest: two rounds of 1 s on
one CPU at SCHED_OTHER (skipped where cyclictest itself cannot run: it needs the rights to
set a scheduling policy even at -p0). Checks the sample counts, the phases written in the
JSON, and the refusals of an impossible phase plan (exit 2, message, nothing measured). It
does not check the ratio: that is the machine's figure (docs/performance.md)."""
import json
import os
import subprocess
import sys
import tempfile

tool = sys.argv[1]
failures = []

# cyclictest 2.40 sets its scheduling policy even at -p0 and exits without the rights to
# (an ordinary user without RLIMIT_RTPRIO): nothing to measure against, so skip (77).
probe = subprocess.run(["cyclictest", "-t1", "-p0", "-i1000", "-l1", "-q"], capture_output=True,
                       text=True, timeout=60)
if probe.returncode != 0:
    print("skipped: cyclictest cannot run as this user:", probe.stderr.strip())
    sys.exit(77)


def check(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "rt.json")
    base = [tool, "--period-us", "1000", "--loops", "1000", "--rounds", "2", "--priority", "0",
            "--cpu", "0", "--concurrent-cpu", "0"]
    r = subprocess.run(base + ["--json", out], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"run: exit {r.returncode}: {r.stderr}")
    if r.returncode == 0:
        j = json.load(open(out))
        check(j["scheduler"]["samples"] == 1000, f"scheduler samples {j['scheduler']['samples']}")
        check(j["cyclictest"]["samples"] == 1000, f"cyclictest samples {j['cyclictest']['samples']}")
        check(j["config"].get("scheduler_phase_us") == 250, f"scheduler phase {j['config']}")
        check(j["config"].get("cyclictest_phase_us") == 750, f"cyclictest phase {j['config']}")
        # The last round is odd: its cyclictest ran at the scheduler's even-round phase.
        check("--secaligned=250" in j["cyclictest"]["command"], j["cyclictest"]["command"])
        check("swapped in odd rounds" in r.stdout, r.stdout)
        # --priority 0 is SCHED_OTHER for both: cyclictest's -p0 alone would run at SCHED_FIFO 2.
        check("--policy=other" in j["cyclictest"]["command"], j["cyclictest"]["command"])

    for extra, message in ((["--scheduler-phase-us", "100", "--cyclictest-phase-us", "100"],
                            "wake together"),
                           (["--cyclictest-phase-us", "1000"], "not below the period")):
        r = subprocess.run(base + extra, capture_output=True, text=True, timeout=60)
        check(r.returncode == 2, f"{extra}: exit {r.returncode}")
        check(message in r.stderr, f"{extra}: stderr {r.stderr!r}")
        check("lateness us" not in r.stdout, f"{extra}: measured anyway: {r.stdout}")
    r = subprocess.run([tool, "--period-us", "300", "--loops", "10", "--concurrent-cpu", "0"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 2 and "does not divide one second" in r.stderr,
          f"period 300: exit {r.returncode}, stderr {r.stderr!r}")

for f in failures:
    print("FAIL:", f)
print("concurrent_run_test:", "FAILED" if failures else "passed")
sys.exit(1 if failures else 0)
