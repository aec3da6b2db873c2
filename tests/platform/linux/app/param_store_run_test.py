#!/usr/bin/env python3
"""gimbal-fw with --param-store: what it found is in its report, and a bad store never stops it.

1. An empty directory: store "empty"; with --save-params the run ends by saving a record (its
   number printed), and the next run finds it: store "loaded".
2. A slot file of bytes that are no record: store "corrupt", and the run still starts and
   ticks on the config (the firmware's fall-back, with GMB_TlmStatus's FlagParamStore).
3. --save-params without --param-store, and a --param-store that is not a directory: exit 2
   before anything runs.

Usage: param_store_run_test.py GIMBAL_FW_SIM [EMULATOR...]
"""
import json
import os
import subprocess
import sys
import tempfile


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def run(cmd, args, d, name):
    stats = os.path.join(d, f"{name}.json")
    p = subprocess.run(cmd + ["--platform", "sim", "--duration", "2", "--quiet", "--stats-json",
                              stats] + args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail(f"{name}: exit {p.returncode}: {p.stderr.strip()}")
    with open(stats) as f:
        return json.load(f), p


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    cmd = [a for a in sys.argv[2:] if a] + [sys.argv[1]]
    with tempfile.TemporaryDirectory() as d:
        store = os.path.join(d, "store")
        os.mkdir(store)
        j, _ = run(cmd, ["--param-store", store, "--save-params"], d, "first")
        if j["params"]["store"] != "empty":
            fail(f"first run: store {j['params']['store']}, wanted empty")
        if not os.listdir(store):
            fail("first run: --save-params wrote no slot file")
        j, _ = run(cmd, ["--param-store", store], d, "second")
        if j["params"]["store"] != "loaded":
            fail(f"second run: store {j['params']['store']}, wanted loaded")
        print(f"PASS: saved, then loaded ({j['params']['store_keys_loaded']} keys changed)")

        bad = os.path.join(d, "bad")
        os.mkdir(bad)
        for name in sorted(os.listdir(store)):
            with open(os.path.join(bad, name), "wb") as f:
                f.write(b"GMBS" + bytes(range(60)))
        j, _ = run(cmd, ["--param-store", bad], d, "corrupt")
        if j["params"]["store"] != "corrupt":
            fail(f"corrupt store: store {j['params']['store']}, wanted corrupt")
        # The mode is not asserted: under an emulator or a sanitizer the 2-kHz loop can stall
        # (SAFE), which is the host's, not the store's. The run must start and tick.
        if j["ticks"] < 1:
            fail(f"corrupt store: {j['ticks']} ticks, wanted a running firmware")
        print("PASS: a corrupt store is reported and the run goes on on the config")

        for args in (["--save-params"], ["--param-store", os.path.join(d, "nowhere")],
                     ["--param-store", os.path.join(d, "first.json")]):
            p = subprocess.run(cmd + ["--platform", "sim", "--duration", "1"] + args,
                               capture_output=True, text=True, timeout=60)
            if p.returncode != 2:
                fail(f"{' '.join(args)}: exit {p.returncode}, wanted 2")
        print("PASS: bad store options exit 2")


if __name__ == "__main__":
    main()
