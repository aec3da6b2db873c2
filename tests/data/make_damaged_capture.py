#!/usr/bin/env python3
"""Makes tests/data/damaged_paper_4s.log from the first 4 s of paper_seed1_10s.log, with every
kind of bad input a capture can hold (issue 5, "Bad input"), at fixed places so the result is
the same on every run. The replay must skip or reject each one with its line number and go on:
tests/replay checks the counts, CI compares the estimator's history with the golden file.

Usage: tests/data/make_damaged_capture.py [source.log] [out.log]
"""
import sys
from pathlib import Path

here = Path(__file__).resolve().parent
src = Path(sys.argv[1]) if len(sys.argv) > 1 else here / "paper_seed1_10s.log"
out = Path(sys.argv[2]) if len(sys.argv) > 2 else here / "damaged_paper_4s.log"


def t_of(line: str) -> float:
    return float(line[1:line.index(")")])


lines = src.read_text().splitlines()
# The damaged capture keeps the legacy header form, "# gimbal: key=value ..." lines in the
# capture itself, made from the source's metadata sidecar (SOURCE.meta, one line each): the
# reader must still take it (docs/protocols/capture.md, "Metadata"), and the damaged capture is
# no python-can input anyway. A source with the legacy lines gives them as they are.
meta = Path(str(src) + ".meta")
header = [l for l in lines if l.startswith("#")]
if meta.exists():
    header += [f"# gimbal: {l}" for l in meta.read_text().splitlines() if l and not l.startswith("#")]
frames = [l for l in lines if l.startswith("(") and t_of(l) <= 4.0]

damaged = []
crc_flips = {100: "100", 2000: "183", 5001: "101", 7000: "180", 9000: "102"}
ins_ids = ("100#", "101#", "102#", "103#")
for i, line in enumerate(frames):
    t = t_of(line)
    # An INS silence of 0.3 s: 2.50 <= t < 2.80 (the estimator coasts, then resumes).
    if 2.5 <= t < 2.8 and any(f" {p}" in line for p in ins_ids):
        continue
    # A corrupted payload byte (bad CRC) in a few frames of several kinds.
    if i in crc_flips:
        head, data = line.split("#", 1)
        payload, rest = data[:16], data[16:]
        byte = int(payload[6:8], 16) ^ 0x5A
        line = f"{head}#{payload[:6]}{byte:02X}{payload[8:]}{rest}"
    damaged.append(line)
    stamp = line[:line.index(")") + 1]
    if i == 1000:
        damaged += [
            f"{stamp} can0 12G#00",                             # bad identifier
            f"{stamp} can0 100#ZZ00000000000000",               # bad hex
            f"{stamp} can0 100#ABC",                            # odd number of digits
            f"{stamp} can0 100#001122334455667788",             # 9 bytes
            f"{stamp} can0 100##1001122",                       # CAN FD
            f"{stamp} can0 20000004#0000000000000000",          # error frame
            f"{stamp} can0 100#R",                              # remote frame
            f"{stamp} can0 555#0011223344556677",               # unknown identifier
            f"{stamp} can0 12345678#0011",                      # extended identifier
            f"({t - 0.25:017.6f}) can0 100#0000000000000000",   # timestamp backwards
            "(0000000900.000000) can0 100#0000000000000000",    # a jump of 15 minutes
            f"{stamp} can0 100#" + "00" * 300,                  # over-long line
            "not a capture line at all",                        # a comment for can-utils
            f"{stamp} thisinterfacenameistoolong 100#00",       # interface name too long
            "(12.34) can0 100#00",                              # bad timestamp
        ]
    if i == 3000:
        damaged.append("\x00\x01\xfe\xff binary garbage")
text = "\n".join(header + damaged) + "\n"
# The file ends inside its last line (a capture cut off by a crash or a full disk).
text += "(0000000004.000500) can0 100#00112233"
out.write_bytes(text.encode("latin-1"))
print(f"{out}: {len(damaged) + len(header) + 1} lines")
