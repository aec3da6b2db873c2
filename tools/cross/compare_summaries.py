#!/usr/bin/env python3
"""Compares two gimbal-sim output folders, a board build's against the host's
(tools/run-cross-tests, docs/toolchains.md "Same results as the host").

Every number of summary.json must agree within a relative tolerance (default 1e-9; wall_s, the
run's wall-clock time, is left out), every other value exactly, and the CSV series files must
be byte for byte the same. Prints the largest relative difference and where it is.
Exit 0: the same; 1: a difference beyond the tolerance; 2: a folder or file missing.
Usage: compare_summaries.py HOST_DIR BOARD_DIR [--rel-tol X]
"""
import argparse
import json
import math
import pathlib
import sys

SKIP = {"wall_s"}


def walk(a, b, path, worst, problems, rel_tol):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            problems.append(f"{path or '/'}: keys differ: {sorted(a.keys() ^ b.keys())}")
        for k in sorted(a.keys() & b.keys()):
            if k not in SKIP:
                walk(a[k], b[k], f"{path}/{k}", worst, problems, rel_tol)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            problems.append(f"{path}: {len(a)} vs {len(b)} items")
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]", worst, problems, rel_tol)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not (
            isinstance(a, bool) or isinstance(b, bool)):
        if math.isnan(a) and math.isnan(b):
            return
        scale = max(abs(a), abs(b))
        rel = abs(a - b) / scale if scale > 0 else 0.0
        if rel > worst[0]:
            worst[0], worst[1] = rel, path
        if not rel <= rel_tol:
            problems.append(f"{path}: host {a!r}, board {b!r} (relative {rel:.3g})")
    elif a != b:
        problems.append(f"{path}: host {a!r}, board {b!r}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("host_dir", type=pathlib.Path)
    p.add_argument("board_dir", type=pathlib.Path)
    p.add_argument("--rel-tol", type=float, default=1e-9)
    a = p.parse_args()
    try:
        host = json.loads((a.host_dir / "summary.json").read_text())
        board = json.loads((a.board_dir / "summary.json").read_text())
        csvs = sorted(f.name for f in a.host_dir.glob("*.csv"))
        if not csvs:
            raise FileNotFoundError(f"no CSV series in {a.host_dir}")
        different_csvs = [n for n in csvs
                          if (a.host_dir / n).read_bytes() != (a.board_dir / n).read_bytes()]
    except (OSError, ValueError) as e:
        print(f"compare_summaries: {e}", file=sys.stderr)
        return 2
    worst = [0.0, ""]
    problems = []
    walk(host, board, "", worst, problems, a.rel_tol)
    problems += [f"{n}: differs" for n in different_csvs]
    print(f"summary.json: largest relative difference {worst[0]:.3g} ({worst[1] or '-'}), "
          f"tolerance {a.rel_tol:g}; CSV series byte-identical: {len(csvs) - len(different_csvs)}"
          f" of {len(csvs)}")
    for line in problems:
        print(f"  DIFFERENT {line}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
