#!/usr/bin/env python3
"""Coefficients of the branch-free atan of include/dbm/detail/fast_math.hpp.

atan(u) = u + u^3 P(u^2) for |u| <= tan(pi/8); P of degree DEG is fitted by
least squares of the relative error of atan on Chebyshev nodes, in 50-digit
arithmetic (mpmath), then its worst relative error on a fine grid is printed.
Run: /usr/bin/python3 scripts/fit_atan.py [DEG]
"""
import sys
import mpmath as mp

mp.mp.dps = 50
DEG = int(sys.argv[1]) if len(sys.argv) > 1 else 9
umax = mp.tan(mp.pi / 8)
zmax = umax ** 2
N = 4 * (DEG + 1)
nodes = [zmax * (1 - mp.cos(mp.pi * (k + 0.5) / N)) / 2 for k in range(N)]


def g(z):  # (atan(u) - u) / u^3, u = sqrt(z)
    if z == 0:
        return mp.mpf(-1) / 3
    u = mp.sqrt(z)
    return (mp.atan(u) - u) / (u * z)


# Relative error of atan: (u^3 (P - g)) / atan(u) ~ z (P - g): weight z.
rows = []
rhs = []
for z in nodes:
    w = z / (1 + z / 3)
    rows.append([w * z ** k for k in range(DEG + 1)])
    rhs.append(w * g(z))
A = mp.matrix(rows)
b = mp.matrix(rhs)
c = mp.lu_solve(A.T * A, A.T * b)
coef = [float(c[k]) for k in range(DEG + 1)]
worst = 0
for k in range(1, 2001):
    u = umax * k / 2000
    z = u * u
    p = mp.mpf(0)
    for a in reversed(coef):
        p = p * z + mp.mpf(a)
    approx = u + u * z * p
    worst = max(worst, abs(approx / mp.atan(u) - 1))
print("degree", DEG, "worst relative error", mp.nstr(worst, 3))
for a in coef:
    print(repr(a))
