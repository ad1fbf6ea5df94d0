#!/usr/bin/env python3
"""Writes crafted replays (issue #34) from a golden one, each chunk's CRC-32 fixed up, so that
only kenka's own checks stand between them and the step. They go into the replay corpus as
regression files: tests/cli/corpus_cli.sh runs every one through the CLI (exit 2 with a
one-line error, or 3 for the one without hashes). Python's zlib.crc32 is the same CRC-32
(IEEE 802.3) as the format's.
Usage: make_hostile_replays.py GOLDEN.kenkarpl OUT_DIR
The corpus's were made from tests/replays/pocket-chaos.kenkarpl (the smaller), but for
regress-keyframe-wrong-tick, which needs keyframes at ticks 0 and 1200: pocket-fighter-flier.
Given a version-2 replay (corpus/replay/short-60-ticks.kenkarpl), it writes the regress-v2-*
files instead, their zstd frames made with the zstd program (Debian's zstd package)."""
import os
import struct
import subprocess
import sys
import tempfile
import zlib


def chunks(b):
    assert b[:8] == b"KENKARPL"
    at, out = 8, []
    while at < len(b):
        t, n = struct.unpack_from("<II", b, at)
        out.append([t, b[at + 8:at + 8 + n]])
        at += 12 + n
    return out


def file_of(cs):
    b = bytearray(b"KENKARPL")
    for t, p in cs:
        body = struct.pack("<II", t, len(p)) + p
        b += body + struct.pack("<I", zlib.crc32(body))
    return bytes(b)


def with_config(cs, change):
    h = cs[0][1]
    build_len, = struct.unpack_from("<Q", h, 4)
    at = 12 + build_len
    text = h[at + 8:].decode()
    text = change(text)
    cs = [list(c) for c in cs]
    cs[0][1] = h[:at] + struct.pack("<Q", len(text)) + text.encode()
    return cs


def line(key, new):
    return lambda text: "\n".join(new if l.startswith(key + " ") else l for l in text.split("\n"))


def zstd_frame(data):
    # From a file, so that the frame says its size (from a pipe, zstd cannot know it).
    with tempfile.NamedTemporaryFile(delete=False) as f:
        f.write(data)
    try:
        return subprocess.run(["zstd", "-3", "-q", "-c", f.name], check=True, capture_output=True).stdout
    finally:
        os.unlink(f.name)


def version2(cs):
    """Frames that expand past their chunk's word, claim a match past its clock, or a form or
    size no keyframe has."""
    ends = [i for i, (t, p) in enumerate(cs) if t == 5]
    ticks, = struct.unpack_from("<Q", cs[ends[0]][1], 0)
    players, = struct.unpack_from("<I", next(p for t, p in cs if t == 2), 12)
    first_inputs = next(i for i, (t, p) in enumerate(cs) if t == 2)
    first_tick, count = struct.unpack_from("<QI", cs[first_inputs][1], 0)
    bomb = [list(c) for c in cs]
    bomb[first_inputs][1] = struct.pack("<QII", first_tick, count, players) + zstd_frame(bytes(64 << 20))
    long_match = [list(c) for c in cs[:ends[0]]]
    zeros = zstd_frame(bytes(7200 * players * 52))
    for i in range(100):
        long_match.append([2, struct.pack("<QII", ticks + 7200 * i, 7200, players) + zeros])
    long_match.append([5, struct.pack("<Q", ticks + 7200 * 100)])
    first_key = next(i for i, (t, p) in enumerate(cs) if t == 4)
    delta_first = [list(c) for c in cs]
    p = delta_first[first_key][1]
    delta_first[first_key][1] = p[:8] + b"\x01" + p[9:]
    terabyte = [list(c) for c in cs]
    p = terabyte[first_key][1]
    terabyte[first_key][1] = p[:9] + struct.pack("<Q", 1 << 40) + p[17:]
    return {
        "v2-inputs-bomb": bomb,
        "v2-past-the-match": long_match,
        "v2-delta-first": delta_first,
        "v2-keyframe-terabyte": terabyte,
    }


def main():
    golden, out = sys.argv[1], sys.argv[2]
    cs = chunks(open(golden, "rb").read())
    if struct.unpack_from("<I", cs[0][1], 0)[0] == 2:
        for name, c in version2(cs).items():
            with open(f"{out}/regress-{name}.kenkarpl", "wb") as f:
                f.write(file_of(c))
        return
    made = {
        "arena-etc-passwd": with_config(cs, line("arena", "arena ../../../../etc/passwd")),
        "arena-dev-zero": with_config(cs, line("arena", "arena /dev/zero")),
        "grid-4096": with_config(cs, line("grid", "grid 4096 4096 4096")),
        "tick-nan": with_config(cs, line("tick", "tick nan 2")),
        "kite-path": with_config(cs, lambda t: t.replace("|rectangle|", "|../kites/rectangle|", 1)),
        "inputs-no-players": [cs[0], [2, struct.pack("<QII", 0, 0xFFFFFFFF, 0)]] + cs[1:],
        "hash-far-future": cs[:2] + [[3, struct.pack("<QQ", 1 << 62, 0)]] + cs[2:],
        "no-hashes": [c for c in cs if c[0] != 3],
    }
    # A keyframe that says tick 0 holds the state of tick 1200 (the golden has both).
    k = {struct.unpack_from("<Q", p, 0)[0]: i for i, (t, p) in enumerate(cs) if t == 4}
    if 0 in k and 1200 in k:
        swapped = [list(c) for c in cs]
        swapped[k[0]][1] = struct.pack("<Q", 0) + cs[k[1200]][1][8:]
        made["keyframe-wrong-tick"] = swapped
    for name, c in made.items():
        with open(f"{out}/regress-{name}.kenkarpl", "wb") as f:
            f.write(file_of(c))


main()
