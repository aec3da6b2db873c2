#!/usr/bin/python3
"""python-can side of the capture interop test (tests/capture/capture_interop_test.cpp).

  python_can_interop.py read LOG OUT    read LOG with can.io.CanutilsLogReader, write one
                                        line per message to OUT
  python_can_interop.py write SPEC LOG  build one can.Message per SPEC line, write them to LOG
                                        with can.io.CanutilsLogWriter

Line format of OUT and SPEC (space separated, integers in decimal, data in hex, "-" when
empty): time_us id extended remote error dlc data direction(R|T|-)
"""
import sys

import can


def read(log_path, out_path):
    n = 0
    with open(out_path, "w", encoding="ascii") as out:
        for msg in can.io.CanutilsLogReader(log_path):
            time_us = round(msg.timestamp * 1e6)
            data = bytes(msg.data).hex().upper() if msg.data else "-"
            direction = "R" if msg.is_rx else "T"
            out.write(
                f"{time_us} {msg.arbitration_id} {int(msg.is_extended_id)} "
                f"{int(msg.is_remote_frame)} {int(msg.is_error_frame)} {msg.dlc} {data} "
                f"{direction}\n"
            )
            n += 1
    print(f"python-can read {n} messages from {log_path}")


def write(spec_path, log_path):
    n = 0
    writer = can.io.CanutilsLogWriter(log_path, channel="vcan0")
    with open(spec_path, encoding="ascii") as spec:
        for line in spec:
            t, can_id, ext, remote, error, dlc, data, direction = line.split()
            payload = b"" if data == "-" else bytes.fromhex(data)
            msg = can.Message(
                timestamp=int(t) / 1e6,
                arbitration_id=int(can_id),
                is_extended_id=ext == "1",
                is_remote_frame=remote == "1",
                is_error_frame=error == "1",
                dlc=int(dlc),
                data=None if remote == "1" else payload,
                is_rx=direction != "T",
                channel="vcan0",
            )
            writer.on_message_received(msg)
            n += 1
    writer.stop()
    print(f"python-can wrote {n} messages to {log_path}")


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("read", "write"):
        print(__doc__, file=sys.stderr)
        return 2
    (read if sys.argv[1] == "read" else write)(sys.argv[2], sys.argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main())
