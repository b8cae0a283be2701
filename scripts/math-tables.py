#!/usr/bin/env python3
"""The tables of crates/slidemode-core/src/math/log.rs (LN2_HI, LN2_LO, LOG_TABLE) and atan.rs
(ATAN_LOW, ATAN_HIGH), from mpmath at 300 bits; literals as Python's repr (they round-trip).
The entries equal to pi/4 and pi/2 are written as core::f64::consts in the sources (clippy).
Usage: scripts/math-tables.py"""
import struct

import mpmath

mpmath.mp.prec = 300


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def double(b):
    return struct.unpack("<d", struct.pack("<Q", b))[0]


N = 128
OFF = 0x3FE6A00000000000  # about sqrt(1/2), the low 45 bits zero: 1.0 starts interval 75
S43 = mpmath.mpf(2) ** 43
rows, max_r = [], 0
for i in range(N):
    lo, hi = double(OFF + (i << 45)), double(OFF + ((i + 1) << 45))
    centre = (mpmath.mpf(lo) + mpmath.mpf(hi)) / 2
    if i in (74, 75):
        invc = 1.0  # the two intervals next to 1: ln x near 1 cancels nothing
    elif centre < 1:
        invc = float(mpmath.nint(N / centre) / N)
    else:
        invc = float(mpmath.nint(2 * N / centre) / (2 * N))
    m = bits(invc) & ((1 << 52) - 1) | (1 << 52)
    assert 53 - ((m & -m).bit_length() - 1) <= 9, (i, invc)  # 1/c on at most 9 bits
    lnc = -mpmath.log(mpmath.mpf(invc))
    lnc_hi = float(mpmath.nint(lnc * S43) / S43)
    for z in (lo, double(bits(hi) - 1)):
        max_r = max(max_r, abs(mpmath.mpf(z) * invc - 1))
    rows.append((invc, lnc_hi, float(lnc - lnc_hi)))
assert max_r < 2**-7, max_r
ln2 = mpmath.log(2)
ln2_hi = float(mpmath.nint(ln2 * S43) / S43)
print(f"const LN2_HI: f64 = {ln2_hi!r};\nconst LN2_LO: f64 = {float(ln2 - ln2_hi)!r};")
print("static LOG_TABLE: [(f64, f64, f64); 128] = [")
for r in rows:
    print("    (%r, %r, %r)," % r)
print("];")
for name, f in (
    ("ATAN_LOW", lambda i: mpmath.atan(mpmath.mpf(i) / N)),
    ("ATAN_HIGH", lambda i: mpmath.pi / 2 if i == 0 else mpmath.atan(mpmath.mpf(N) / i)),
):
    print(f"static {name}: [(f64, f64); {N + 1}] = [")
    for i in range(N + 1):
        v = f(i)
        h = float(v)
        print(f"    ({h!r}, {float(v - h)!r}),")
    print("];")
