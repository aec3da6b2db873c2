#!/usr/bin/env python3
"""What gimbal-rt-latency's PhasePlan assumes of cyclictest --secaligned=PHASE, checked on the
real cyclictest under strace: its first absolute deadline on CLOCK_MONOTONIC is a whole second
plus PHASE plus one interval, and the next one whole intervals later (one, unless the host kept
cyclictest from waking in time). Skipped (77) where cyclictest
cannot run as this user or strace cannot trace it."""
import re
import subprocess
import sys

PERIOD_US = 1000
PHASE_US = 750
failures = []

cmd = ["strace", "-f", "-e", "trace=clock_nanosleep", "cyclictest", "-t1", "-p0",
       "--policy=other", f"-i{PERIOD_US}", "-l3", "-q", f"--secaligned={PHASE_US}"]
try:
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
except FileNotFoundError as e:
    print("skipped:", e)
    sys.exit(77)
if r.returncode != 0:
    print("skipped: strace or cyclictest cannot run here:", r.stderr.strip()[-300:])
    sys.exit(77)
deadlines = [(int(s), int(ns)) for s, ns in re.findall(
    r"clock_nanosleep\(CLOCK_MONOTONIC, TIMER_ABSTIME, \{tv_sec=(\d+), tv_nsec=(\d+)\}",
    r.stderr)]
if len(deadlines) < 2:
    print("FAIL: fewer than 2 absolute deadlines traced:\n", r.stderr[-2000:])
    sys.exit(1)
(s0, ns0), (s1, ns1) = deadlines[0], deadlines[1]
expected_ns = (PHASE_US + PERIOD_US) * 1000
if ns0 != expected_ns:
    failures.append(f"first deadline {s0}.{ns0:09d}: tv_nsec is not phase + interval "
                    f"({expected_ns})")
# The next deadline is on the same grid: a whole number of intervals later. One interval when
# cyclictest woke in time; when the host kept it from waking (a loaded machine, seen on
# 2026-12-25: 3 and 7 intervals) cyclictest steps its deadline on by whole intervals, which keeps
# the phase PhasePlan relies on. How soon it woke is the host's, not cyclictest's, behaviour.
step_ns = (s1 * 10**9 + ns1) - (s0 * 10**9 + ns0)
if step_ns <= 0 or step_ns % (PERIOD_US * 1000) != 0:
    failures.append(f"second deadline {s1}.{ns1:09d} is not a whole number of intervals after "
                    f"the first")
for f in failures:
    print("FAIL:", f)
print("cyclictest_alignment_test:", "FAILED" if failures else "passed",
      f"(first deadlines {s0}.{ns0:09d}, {s1}.{ns1:09d})")
sys.exit(1 if failures else 0)
