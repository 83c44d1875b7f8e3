#!/usr/bin/env python3
"""Independent reference margins for L(s) = K*38620/(s^2 + 88 s) * exp(-s T) (issue 4).

Closed forms, pure Python (no numpy):
  |L(jw)| = K*38620 / (w*sqrt(w^2 + 88^2))  -> gain crossover: w^2 = (-88^2 + sqrt(88^4 + 4(K*38620)^2))/2
  phase(w) = -pi/2 - atan(w/88) - w*T       (continuous, strictly decreasing)
  phase crossover: lowest w with phase(w) = -pi (bisection); none for T = 0 (phase > -pi for all w).
Run: python3 tests/core/analysis/margins_reference.py
"""
import math

B, A = 38620.0, 88.0


def margins(k, t):
    w_gc = math.sqrt((-A * A + math.sqrt(A ** 4 + 4 * (k * B) ** 2)) / 2)
    ph = -math.pi / 2 - math.atan(w_gc / A) - w_gc * t
    pm = math.degrees(ph) + 180.0
    pm = math.fmod(pm, 360.0)
    if pm <= -180: pm += 360
    if pm > 180: pm -= 360
    if t == 0:
        return w_gc, pm, None, None
    f = lambda w: -math.pi / 2 - math.atan(w / A) - w * t + math.pi
    lo, hi = 1e-9, 1.0
    while f(hi) > 0: hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0: lo = mid
        else: hi = mid
    w_pc = 0.5 * (lo + hi)
    gm = -20 * math.log10(k * B / (w_pc * math.sqrt(w_pc ** 2 + A * A)))
    return w_gc, pm, w_pc, gm


for k, t in [(1, 0), (1, 0.25), (0.05, 0.02), (0.01, 0.25)]:
    print(k, t, ["%.10g" % v if v is not None else None for v in margins(k, t)])
