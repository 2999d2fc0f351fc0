#!/usr/bin/env python3
"""Writes crates/auvpf-sim/src/batch/sincostab.rs: the table of glibc's sin/cos
(sysdeps/ieee754/dbl-64, `__sincostab`) generated from its definition, for the lane
port in crates/auvpf-sim/src/batch/glibc.rs.

Entry i (0 <= i < 110) is X_i = i/128 and four doubles: sn = sin X_i rounded to nearest,
ssn = (sin X_i - sn) rounded to nearest, cs = cos X_i rounded, ccs = (cos X_i - cs)
rounded, from mpmath at 300 bits. (glibc's own table was computed with a little less
precision: 18 of its 220 low words differ from these by 1 to 32 units in their last
place, at most 2^-110 absolute; see the module documentation of glibc.rs.)

  python3 scripts/gen-sincostab.py     (needs mpmath: pip install mpmath)
"""
import os
import struct

import mpmath

mpmath.mp.prec = 300
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "crates", "auvpf-sim", "src", "batch", "sincostab.rs")


def split(v):
    hi = float(v)
    lo = float(v - mpmath.mpf(hi))
    return hi, lo


def bits(v):
    return struct.unpack("<Q", struct.pack("<d", v))[0]


lines = [
    "//! glibc's sin/cos table (`__sincostab`) generated from its definition by",
    "//! `scripts/gen-sincostab.py` (do not edit): for X_i = i/128, i = 0 … 109, the four",
    "//! doubles sin X_i and its remainder, cos X_i and its remainder, each rounded to",
    "//! nearest (mpmath, 300 bits). Used by [`super::glibc`].",
    "",
    "/// [sin X_i, sin X_i − sn, cos X_i, cos X_i − cs] for X_i = i/128, as bit patterns.",
    "#[rustfmt::skip]",
    "pub(super) const SINCOSTAB: [u64; 440] = [",
]
for i in range(110):
    x = mpmath.mpf(i) / 128
    sh, sl = split(mpmath.sin(x))
    ch, cl = split(mpmath.cos(x))
    lines.append("    " + " ".join(f"0x{bits(v):016x}," for v in (sh, sl, ch, cl)))
lines.append("];")
with open(OUT, "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"wrote {OUT}")
