#!/usr/bin/env python3
"""Prints the trajectory hash of each trajectory.csv given: the number the browser
playground shows for its run, so a run of `auvpf run` can be compared with it exactly.

64-bit FNV-1a over the 8 little-endian bytes of every value's IEEE-754 bits, row after
row in column order, header excluded; every NaN as 0x7ff8000000000000 (the definition
is crates/auvpf-web/src/hash.rs; this is a second, independent implementation). The
CSV's floats are in shortest round-trip form, so float() gives back the exact bits.

    scripts/trajectory-hash.py runs/uncertain/trajectory.csv
"""
import math
import struct
import sys

OFFSET, PRIME, MASK = 0xCBF29CE484222325, 0x100000001B3, (1 << 64) - 1
NAN = struct.pack("<Q", 0x7FF8000000000000)


def trajectory_hash(path):
    h, rows = OFFSET, 0
    with open(path, encoding="utf-8") as f:
        f.readline()  # header
        for line in f:
            for cell in line.rstrip("\n").split(","):
                v = float(cell)
                for b in NAN if math.isnan(v) else struct.pack("<d", v):
                    h = ((h ^ b) * PRIME) & MASK
            rows += 1
    return h, rows


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for path in sys.argv[1:]:
        h, rows = trajectory_hash(path)
        print(f"{h:016x}  {rows} rows  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
