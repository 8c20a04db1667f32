#!/usr/bin/env python3
"""Constants and minimax polynomials of the vector maths (src/lane/vmath.h).

Prints, as C, every constant the kernels use: the split constants of the range
reductions (ln 2, pi/2, pi/4) and the polynomial coefficients, each rounded to
the nearest double, with the weighted error of the rounded polynomial on its
interval. The polynomials come from a Remez exchange on the relative error of
the final result; the functions are evaluated at 80 decimal digits.

Usage: python3 scripts/vmath_coeffs.py [--check-reduction]
Needs mpmath (Debian: apt-get install python3-mpmath). --check-reduction also
runs the sin/cos reduction, in doubles as the C code does, on the doubles
nearest to k*pi/2 for every k < 2^18 (the inputs whose reduced argument is
smallest) and prints the largest error of the reduced argument in its ulps,
and the 24 hardest |x| <= 4.1e5 for the test.
"""
import math
import sys

import mpmath as mp

mp.mp.dps = 80


def remez(F, W, a, b, n, iters=40, grid=4000):
    """P of degree n (coefficients low first) minimising max |W (F - P)| on [a, b]."""
    pts = [(a + b) / 2 - (b - a) / 2 * mp.cos(mp.pi * i / (n + 1)) for i in range(n + 2)]
    # a reference point where the weight (nearly) vanishes carries no equation: move it
    # halfway to its right-hand neighbour
    wmax = max(abs(W(p)) for p in pts)
    for i in range(n + 1):
        if abs(W(pts[i])) < wmax * mp.mpf("1e-6"):
            pts[i] = (pts[i] + pts[i + 1]) / 2
    zs = [a + (b - a) * mp.mpf(i) / grid for i in range(grid + 1)]
    zs = [z if W(z) != 0 else z + (b - a) / grid / 1000 for z in zs]
    for _ in range(iters):
        A = mp.matrix(n + 2, n + 2)
        rhs = mp.matrix(n + 2, 1)
        for i, z in enumerate(pts):
            w = W(z)
            for j in range(n + 1):
                A[i, j] = w * z**j
            A[i, n + 1] = (-1) ** i
            rhs[i] = w * F(z)
        sol = mp.lu_solve(A, rhs)
        c = [sol[j] for j in range(n + 1)]
        E = abs(sol[n + 1])

        def err(z):
            return W(z) * (F(z) - mp.polyval(c[::-1], z))

        es = [err(z) for z in zs]
        segs, cur = [], [0]
        for i in range(1, len(zs)):
            if (es[i] >= 0) == (es[cur[0]] >= 0):
                cur.append(i)
            else:
                segs.append(cur)
                cur = [i]
        segs.append(cur)
        ext = []
        for s in segs:
            i = max(s, key=lambda k: abs(es[k]))
            lo, hi = zs[max(i - 1, 0)], zs[min(i + 1, grid)]
            g = (mp.sqrt(5) - 1) / 2
            x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
            for _ in range(50):
                if abs(err(x1)) > abs(err(x2)):
                    hi, x2 = x2, x1
                    x1 = hi - g * (hi - lo)
                else:
                    lo, x1 = x1, x2
                    x2 = lo + g * (hi - lo)
            zb = (lo + hi) / 2
            ext.append(zb if abs(err(zb)) >= abs(es[i]) else zs[i])
        while len(ext) > n + 2:
            if abs(err(ext[0])) < abs(err(ext[-1])):
                ext.pop(0)
            else:
                ext.pop()
        if len(ext) < n + 2:
            raise RuntimeError("Remez: alternation lost")
        emax = max(abs(err(z)) for z in ext)
        pts = ext
        if emax - E < E * mp.mpf("1e-8"):
            break
    return c


def max_err(F, W, a, b, c, n=6000):
    """max |W (F - P)| of P with the given (double) coefficients, on a fine grid."""
    m = mp.mpf(0)
    for i in range(n + 1):
        z = a + (b - a) * mp.mpf(i) / n
        if W(z) == 0:
            continue
        m = max(m, abs(W(z) * (F(z) - mp.polyval([mp.mpf(x) for x in c[::-1]], z))))
    return m


def minimax(F, W, a, b, n, fixed=3):
    """remez, its coefficients rounded to doubles one at a time from the lowest degree: after
    each rounding the higher ones are fitted again to (F - rounded part)/z^j (the first
    `fixed` of them; the rest are rounded as they come)"""
    got = []
    for j in range(min(fixed, n) + 1):
        def Fj(z, j=j):
            return (F(z) - mp.polyval([mp.mpf(x) for x in got[::-1]], z)) / z**j if j else F(z)

        def Wj(z, j=j):
            return W(z) * z**j

        c = remez(Fj, Wj, a, b, n - j)
        if j == min(fixed, n):
            return got + [float(x) for x in c]
        got.append(float(c[0]))


def split(v, bits):
    """v rounded to a double with at most `bits` significant bits (toward zero)."""
    e = int(mp.floor(mp.log(abs(v), 2)))
    q = mp.floor(abs(v) * mp.mpf(2) ** (bits - 1 - e))
    return float(mp.sign(v) * q * mp.mpf(2) ** (e - bits + 1))


def cdouble(x):
    return "%.17g" % x if x != 0 else "0.0"


out = []


def const(name, x, note=""):
    out.append("#define %s %s%s" % (name, cdouble(x), ("  // " + note) if note else ""))


def poly(name, c, err, note):
    out.append("// %s: weighted error 2^%.1f" % (note, math.log2(float(err))))
    out.append("static const double %s[%d] = {" % (name, len(c)))
    for x in c:
        out.append("    %s," % cdouble(x))
    out.append("};")


def sq(z):
    return mp.sqrt(z)


# exp(r) = 1 + r + r^2 Q(r), |r| <= ln2/2 (a little more: k from a rounded product)
R = mp.log(2) / 2 * mp.mpf("1.0005")
Fe = lambda r: (mp.exp(r) - 1 - r) / (r * r) if r != 0 else mp.mpf(1) / 2
We = lambda r: r * r / mp.exp(r)
ce = minimax(Fe, We, -R, R, 9)
poly("QV_EXP_C", ce, max_err(Fe, We, -R, R, ce), "exp: Q(r), exp(r) = 1 + r + r^2 Q(r), |r| <= ln2/2, relative")

# log(1 + f) = f - f^2/2 + s (f^2/2 + z P(z)), s = f/(2 + f), z = s^2; z P(z) = (log((1+s)/(1-s)) - 2s)/s
smax = (mp.sqrt(2) - 1) / (mp.sqrt(2) + 1) * mp.mpf("1.0001")
Fl = lambda z: (mp.log((1 + sq(z)) / (1 - sq(z))) - 2 * sq(z)) / (sq(z) * z)
Wl = lambda z: z / 2
cl = minimax(Fl, Wl, mp.mpf(0), smax**2, 6)
poly("QV_LOG_C", cl, max_err(Fl, Wl, mp.mpf(0), smax**2, cl), "log: P(z), |s| <= 3 - 2 sqrt 2, relative to 2s")

# sin(r) = r + r z S(z), cos(r) = 1 - z/2 + z^2 C(z), z = r^2, |r| <= pi/4
RT = mp.pi / 4 * mp.mpf("1.0001")
Fs = lambda z: (mp.sin(sq(z)) / sq(z) - 1) / z
Ws = lambda z: sq(z) * z / mp.sin(sq(z)) if z > 0 else mp.mpf(0)
cs = minimax(Fs, Ws, mp.mpf(0), RT**2, 5)
poly("QV_SIN_C", cs, max_err(Fs, Ws, mp.mpf(0), RT**2, cs), "sin: S(z), |r| <= pi/4, relative")
Fc = lambda z: (mp.cos(sq(z)) - 1 + z / 2) / (z * z)
Wc = lambda z: z * z / mp.cos(sq(z))
cc = minimax(Fc, Wc, mp.mpf(0), RT**2, 5)
poly("QV_COS_C", cc, max_err(Fc, Wc, mp.mpf(0), RT**2, cc), "cos: C(z), |r| <= pi/4, relative")

# asin(s) = s + s z P(z), z = s^2 <= 1/4
Fa = lambda z: (mp.asin(sq(z)) - sq(z)) / (sq(z) * z)
Wa = lambda z: sq(z) * z / mp.asin(sq(z)) if z > 0 else mp.mpf(0)
ca = minimax(Fa, Wa, mp.mpf(0), mp.mpf(1) / 4, 12)
poly("QV_ASIN_C", ca, max_err(Fa, Wa, mp.mpf(0), mp.mpf(1) / 4, ca), "asin: P(z), |s| <= 1/2, relative")

# atan(u) = u + u z P(z), z = u^2, |u| <= 1/2 (t <= 1/2 as it is, above (t - 1)/(t + 1))
ZT = mp.mpf(1) / 4 * mp.mpf("1.0001")
Ft = lambda z: (mp.atan(sq(z)) - sq(z)) / (sq(z) * z)
Wt = lambda z: sq(z) * z / mp.atan(sq(z)) if z > 0 else mp.mpf(0)
ct = minimax(Ft, Wt, mp.mpf(0), ZT, 11)
poly("QV_ATAN_C", ct, max_err(Ft, Wt, mp.mpf(0), ZT, ct), "atan: P(z), |u| <= 1/2, relative")

# reduction constants
ln2 = mp.log(2)
l2h = split(ln2, 42)
const("QV_LN2_HI", l2h, "42 bits: k ln2_hi exact for |k| < 2^11")
const("QV_LN2_LO", float(ln2 - l2h))
const("QV_LOG2E", float(1 / ln2))
pio2 = mp.pi / 2
p1 = split(pio2, 36)  # 35 significant: its 36th bit is 0
p2 = split(pio2 - p1, 36)  # 35 significant
p3 = float(pio2 - p1 - p2)
const("QV_PIO2_1", p1, "35 bits: k pio2_1 exact for |k| < 2^18")
const("QV_PIO2_2", p2, "35 bits")
const("QV_PIO2_3", p3)
const("QV_2OPI", float(2 / mp.pi))
ph = float(pio2)
const("QV_PIO2_HI", ph)
const("QV_PIO2_LO", float(pio2 - ph))
q4 = split(mp.pi / 4, 50)
const("QV_PIO4_HI", q4, "50 bits: k pio4_hi exact for k <= 4")
const("QV_PIO4_LO", float(mp.pi / 4 - q4))
print("\n".join(out))

if "--check-reduction" in sys.argv:
    # the C reduction, in doubles (Python floats are IEEE doubles, no contraction)
    SH = 6755399441055744.0  # 1.5 * 2^52

    def reduce(x):
        kd = (x * float(2 / mp.pi) + SH) - SH
        t1, w2 = x - kd * p1, kd * p2
        t2 = t1 - w2
        e2 = (t1 - t2) - w2
        return t2 - (kd * p3 - e2), kd

    worst, hard = 0.0, []
    for k in range(1, 2**18):
        v = k * pio2
        for x in (float(v), math.nextafter(float(v), 0), math.nextafter(float(v), math.inf)):
            r, kd = reduce(x)
            exact = mp.mpf(x) - kd * pio2
            e = abs(mp.mpf(r) - exact) / math.ulp(float(exact))
            worst = max(worst, float(e))
            if x <= 4.1e5:
                hard.append((abs(float(exact)), x))
    hard.sort()
    print("// reduction: max error of r on the hardest x, |x| < 2^18 pi/2: %.3f ulp(r)" % worst)
    print("// hardest |x| <= 4.1e5: " + ", ".join(repr(x) for _, x in hard[:24]))
