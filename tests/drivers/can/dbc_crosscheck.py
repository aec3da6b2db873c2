#!/usr/bin/python3
"""Cross-checks the C++ CAN codec against drivers/can/gimbal.dbc with decoders the project
did not write: Debian's python3-canmatrix (DBC) and python3-can (candump logs).

1. C++ -> canmatrix: can_dbc_vectors writes frames of every message as a candump log and prints
   the values it encoded; python-can reads the log, canmatrix decodes each frame with the DBC,
   and every signal must match within half a resolution step. The E2E CRC is recomputed here.
2. canmatrix -> C++: canmatrix encodes random in-range values of every DBC message (plus a
   CRC computed here), python-can writes a candump log, can_dbc_vectors decodes it, and every
   signal must match within one resolution step (canmatrix truncates when encoding). Frames
   with a flipped bit must fail the CRC, and raw values outside a signal's range must be
   reported out of range.
Run with /usr/bin/python3 (the Debian interpreter that sees python3-canmatrix).
Usage: dbc_crosscheck.py <can_dbc_vectors> <gimbal.dbc> [EMULATOR [ARG...]]
EMULATOR: what runs can_dbc_vectors in a cross build (ctest passes the toolchain's
CMAKE_CROSSCOMPILING_EMULATOR, e.g. qemu-aarch64 -L /); none on the host.
"""
import decimal
import os
import random
import subprocess
import sys
import tempfile

try:
    import canmatrix
    import canmatrix.formats
except ImportError:
    print("dbc_crosscheck: FAIL: python3-canmatrix is not installed for %s; install it "
          "(apt-get install python3-canmatrix; tools/ensure-deps) and run with /usr/bin/python3"
          % sys.executable, file=sys.stderr)
    sys.exit(1)
try:
    import can
except ImportError:
    print("dbc_crosscheck: FAIL: python3-can is not installed for %s; install it "
          "(apt-get install python3-can; tools/ensure-deps) and run with /usr/bin/python3"
          % sys.executable, file=sys.stderr)
    sys.exit(1)

E2E = ("Crc", "Counter")
failures = []


def fail(msg):
    failures.append(msg)
    if len(failures) <= 40:
        print("FAIL:", msg, file=sys.stderr)


def crc8_p11(data_id, data):
    """AUTOSAR E2E profile 11 CRC: poly 0x1D, start 0x00, final XOR 0x00, over the Data ID
    (low byte, high byte) and bytes 1..7 (written here from the profile's definition)."""
    crc = 0x00
    for b in [data_id & 0xFF, (data_id >> 8) & 0xFF] + list(data[1:8]):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def parse_values(text):
    out = {}
    for item in text.split(";"):
        if item:
            name, value = item.split("=")
            out[name] = float(value)
    return out


def payload_signals(frame, mux=None):
    """The frame's signals but the E2E ones; of a multiplexed frame, those of mux (the
    multiplexor and the common ones with them)."""
    return [s for s in frame.signals if s.name not in E2E
            and (mux is None or s.is_multiplexer or s.mux_val is None or s.mux_val == mux)]


def multiplexor(frame):
    return next((s for s in frame.signals if s.is_multiplexer), None)


def cxx_to_canmatrix(db, vectors, tmp):
    log = os.path.join(tmp, "cxx.log")
    out = subprocess.run(vectors + ["encode", log], check=True, capture_output=True, text=True)
    lines = out.stdout.splitlines()
    messages = list(can.io.CanutilsLogReader(log))
    if len(messages) != len(lines):
        fail("encode: %d frames in the log, %d value lines" % (len(messages), len(lines)))
    seen = set()
    muxes_seen = {}
    checked = 0
    for msg, line in zip(messages, lines):
        id_hex, name, values = line.split(" ", 2)
        expected = parse_values(values)
        frame = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id))
        if frame is None:
            fail("encode: C++ sent 0x%03X (%s), not in the DBC" % (msg.arbitration_id, name))
            continue
        seen.add(frame.name)
        if frame.name != name:
            fail("encode: 0x%03X is %s in the DBC, %s in C++" % (msg.arbitration_id, frame.name, name))
        if msg.dlc != frame.size:
            fail("encode: %s dlc %d, DBC %d" % (name, msg.dlc, frame.size))
        decoded = frame.decode(bytearray(msg.data))
        if int(decoded["Crc"].raw_value) != crc8_p11(msg.arbitration_id, msg.data):
            fail("encode: %s CRC 0x%02X, expected 0x%02X" % (
                name, int(decoded["Crc"].raw_value), crc8_p11(msg.arbitration_id, msg.data)))
        if not 0 <= int(decoded["Counter"].raw_value) <= 14:
            fail("encode: %s counter %s" % (name, decoded["Counter"].raw_value))
        mux_sig = multiplexor(frame)
        mux = int(decoded[mux_sig.name].raw_value) if mux_sig is not None else None
        if mux is not None:
            muxes_seen.setdefault(frame.name, set()).add(mux)
        dbc_names = {s.name for s in payload_signals(frame, mux)}
        if dbc_names != set(expected):
            fail("encode: %s signals differ: DBC only %s, C++ only %s" % (
                name, sorted(dbc_names - set(expected)), sorted(set(expected) - dbc_names)))
        for sig in payload_signals(frame, mux):
            if sig.name not in expected:
                continue
            got = float(decoded[sig.name].phys_value)
            tol = float(sig.factor) / 2 + 1e-9
            if abs(got - expected[sig.name]) > tol:
                fail("encode: %s.%s canmatrix %.10g, C++ encoded %.10g (tol %.3g)" % (
                    name, sig.name, got, expected[sig.name], tol))
            checked += 1
    missing = {f.name for f in db.frames} - seen
    if missing:
        fail("encode: DBC messages the C++ codec did not encode: %s" % sorted(missing))
    for frame in db.frames:
        if frame.is_multiplexed:
            want = {s.mux_val for s in frame.signals if s.mux_val is not None}
            if not want <= muxes_seen.get(frame.name, set()):
                fail("encode: %s operations with signals the C++ codec did not encode: %s" % (
                    frame.name, sorted(want - muxes_seen.get(frame.name, set()))))
    print("C++ -> canmatrix: %d frames, %d signal values compared" % (len(messages), checked))


def random_phys(sig, rng):
    lo, hi = float(sig.min), float(sig.max)
    if float(sig.factor) == 1.0 and float(sig.offset) == 0.0:
        return decimal.Decimal(rng.randint(int(lo), int(hi)))
    return decimal.Decimal(repr(rng.uniform(lo, hi)))


def canmatrix_to_cxx(db, vectors, tmp):
    rng = random.Random(20261212)
    log = os.path.join(tmp, "py.log")
    expected = []  # (id, name, {sig: phys}, expect crc_ok, expect ok)
    writer = can.io.CanutilsLogWriter(log, channel="vcan0")
    t = 1.0
    counter = 0
    for frame in db.frames:
        mux_sig = multiplexor(frame)
        for k in range(24):
            mux = None
            if mux_sig is not None:  # every operation in turn, then random ones
                ops = sorted({s.mux_val for s in frame.signals if s.mux_val is not None})
                mux = ops[k] if k < len(ops) else int(random_phys(mux_sig, rng))
            phys = {s.name: random_phys(s, rng) for s in payload_signals(frame, mux)}
            if mux_sig is not None:
                phys[mux_sig.name] = decimal.Decimal(mux)
            raw = {name: frame.signal_by_name(name).phys2raw(v) for name, v in phys.items()}
            raw["Crc"] = 0
            raw["Counter"] = counter
            counter = (counter + 1) % 15
            data = bytearray(frame.encode(raw))
            data[0] = crc8_p11(frame.arbitration_id.id, data)
            crc_ok, in_range = True, True
            if k == 22:  # one flipped bit: the CRC must catch it
                data[1 + rng.randrange(7)] ^= 1 << rng.randrange(8)
                crc_ok = False
            if k == 23:  # a raw value outside a ranged signal, with a valid CRC
                ranged = [s for s in payload_signals(frame, mux)
                          if float(s.max) < (2 ** (s.size - (1 if s.is_signed else 0)) - 1) * float(s.factor) - 1e-9]
                if not ranged:
                    continue
                sig = ranged[0]
                raw[sig.name] = 2 ** (sig.size - 1) - 1 if sig.is_signed else 2 ** sig.size - 1
                data = bytearray(frame.encode(raw))
                data[0] = crc8_p11(frame.arbitration_id.id, data)
                in_range = False
            writer.on_message_received(can.Message(timestamp=t, arbitration_id=frame.arbitration_id.id,
                                                   is_extended_id=False, data=data))
            t += 0.001
            expected.append((frame.arbitration_id.id, frame.name, phys, crc_ok, in_range))
    writer.stop()
    out = subprocess.run(vectors + ["decode", log], check=True, capture_output=True, text=True)
    lines = out.stdout.splitlines()
    if len(lines) != len(expected):
        fail("decode: %d frames written, C++ printed %d lines" % (len(expected), len(lines)))
    checked = 0
    for (fid, name, phys, crc_ok, in_range), line in zip(expected, lines):
        parts = line.split(" ", 4)
        if len(parts) < 4 or int(parts[0], 16) != fid or parts[1] != name:
            fail("decode: expected %03X %s, C++ printed %r" % (fid, name, line))
            continue
        if (parts[2] == "crc_ok") != crc_ok:
            fail("decode: %s CRC verdict %s, expected %s" % (name, parts[2], crc_ok))
            continue
        if not crc_ok:
            continue
        if (parts[3] == "ok") != in_range:
            fail("decode: %s range verdict %s, expected %s" % (name, parts[3], in_range))
            continue
        if not in_range:
            continue
        got = parse_values(parts[4] if len(parts) > 4 else "")
        frame = db.frame_by_name(name)
        for sig_name, value in phys.items():
            if sig_name not in got:
                fail("decode: %s.%s missing in the C++ decode" % (name, sig_name))
                continue
            tol = float(frame.signal_by_name(sig_name).factor) + 1e-9
            if abs(got[sig_name] - float(value)) > tol:
                fail("decode: %s.%s C++ %.10g, canmatrix encoded %.10g (tol %.3g)" % (
                    name, sig_name, got[sig_name], float(value), tol))
            checked += 1
    print("canmatrix -> C++: %d frames, %d signal values compared" % (len(expected), checked))


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    vectors, dbc = sys.argv[3:] + [sys.argv[1]], sys.argv[2]
    db = canmatrix.formats.loadp_flat(dbc)
    if db is None or not db.frames:
        print("dbc_crosscheck: FAIL: canmatrix read no messages from %s" % dbc, file=sys.stderr)
        return 1
    for frame in db.frames:
        for name, start, size in (("Crc", 0, 8), ("Counter", 8, 4)):
            s = frame.signal_by_name(name)
            if s is None or s.start_bit != start or s.size != size:
                fail("%s: %s must be bits %d..%d" % (frame.name, name, start, start + size - 1))
        if not frame.is_little_endian if hasattr(frame, "is_little_endian") else False:
            fail("%s: not Intel byte order" % frame.name)
        for s in frame.signals:
            if not s.is_little_endian:
                fail("%s.%s: not Intel byte order" % (frame.name, s.name))
    with tempfile.TemporaryDirectory() as tmp:
        cxx_to_canmatrix(db, vectors, tmp)
        canmatrix_to_cxx(db, vectors, tmp)
    if failures:
        print("dbc_crosscheck: FAIL (%d mismatches)" % len(failures), file=sys.stderr)
        return 1
    print("dbc_crosscheck: PASS (%d DBC messages)" % len(db.frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
