"""The EN 15313 wheel dimensions as ``wheelset.profiles`` measured them in
pure Python before the C core's ``ws_dims.c`` (issue 10): the slow, obviously
correct reference that tests/test_profiles.py compares the core against.

The algorithm is kept here verbatim (a natural cubic spline, the flange tip
by golden section, each crossing by bisection on quarter knot intervals), and
can run on a second, independent natural spline (SciPy's), so that a change
in either the spline or the search shows.
"""
import math

import numpy as np
from scipy.interpolate import CubicSpline

from wheelset.profiles import _banded_spd_solve, _qt_times, _reinsch_matrices


class Spline:
    """Natural cubic interpolating spline of samples (x strictly increasing);
    ``scipy=True`` evaluates SciPy's natural spline instead of the LDL^T one."""

    def __init__(self, x, y, scipy=False):
        self.x = x
        self.y = y
        n = x.size
        self.m = np.zeros(n)
        self.sp = CubicSpline(x, y, bc_type="natural") if scipy else None
        if n > 2 and not scipy:
            h, qa, qb, qc, r0, r1 = _reinsch_matrices(x)
            self.m[1:-1] = _banded_spd_solve(r0, r1, np.zeros(max(n - 4, 0)),
                                             _qt_times(qa, qb, qc, y))

    def __call__(self, t):
        if self.sp is not None:
            return self.sp(np.asarray(t, dtype=np.float64))
        x, y, m = self.x, self.y, self.m
        t = np.asarray(t, dtype=np.float64)
        i = np.minimum(np.maximum(np.searchsorted(x, t, side="right") - 1, 0), x.size - 2)
        h = x[i + 1] - x[i]
        a = (x[i + 1] - t) / h
        b = (t - x[i]) / h
        return (a * y[i] + b * y[i + 1]
                + ((a ** 3 - a) * m[i] + (b ** 3 - b) * m[i + 1]) * h * h / 6.0)

    def crossings(self, level, lo, hi):
        """Sorted laterals in [lo, hi] where the spline equals ``level``."""
        x = self.x
        knots = x[(x > lo) & (x < hi)]
        grid = np.concatenate(([lo], knots, [hi]))
        frac = np.array([0.0, 0.25, 0.5, 0.75])
        fine = np.append((grid[:-1, None] + np.diff(grid)[:, None] * frac).ravel(), grid[-1])
        f = self(fine) - level
        out = list(fine[f == 0.0])
        idx = np.nonzero(f[:-1] * f[1:] < 0)[0]
        a, b = fine[idx].copy(), fine[idx + 1].copy()
        fa = f[idx]
        for _ in range(48):
            c = 0.5 * (a + b)
            fc = self(c) - level
            left = np.sign(fc) == np.sign(fa)
            a = np.where(left, c, a)
            fa = np.where(left, fc, fa)
            b = np.where(left, b, c)
        out.extend(0.5 * (a + b))
        return np.sort(np.array(out, dtype=np.float64))

    def maximum(self, lo, hi):
        """(lateral, value) of the spline's largest value on [lo, hi]."""
        x = self.x
        inside = np.nonzero((x >= lo) & (x <= hi))[0]
        k = inside[np.argmax(self.y[inside])]
        a, b = x[max(k - 1, 0)], x[min(k + 1, x.size - 1)]
        a, b = max(a, lo), min(b, hi)
        g = (math.sqrt(5.0) - 1.0) / 2.0
        c, d = b - g * (b - a), a + g * (b - a)
        fc, fd = float(self(c)), float(self(d))
        for _ in range(60):
            if fc > fd:
                b, d, fd = d, c, fc
                c = b - g * (b - a)
                fc = float(self(c))
            else:
                a, c, fc = c, d, fd
                d = a + g * (b - a)
                fd = float(self(d))
        t = 0.5 * (a + b)
        v = float(self(t))
        if self.y[k] > v:
            return float(x[k]), float(self.y[k])
        return t, v


def dimensions(wheel, scipy=False):
    """``{"flange_height": Sh, "flange_thickness": Sd, "qr": qR}`` of a
    profiles.Wheel, each a float or the ValueError's message."""
    lat = np.asarray(wheel.lateral)
    out = {}
    if not lat[0] < 0.0 < lat[-1]:
        return dict.fromkeys(("flange_height", "flange_thickness", "qr"), "taping line")
    sp = Spline(lat, np.asarray(wheel.height), scipy=scipy)
    h0 = float(sp(0.0))
    tip_lat, tip_h = sp.maximum(lat[0], 0.0)
    if not tip_lat < 0.0 or tip_h - h0 <= 0.010:
        return dict.fromkeys(("flange_height", "flange_thickness", "qr"), "no flange")
    out["flange_height"] = tip_h - h0
    roots = sp.crossings(h0 + 0.010, tip_lat, 0.0)
    if roots.size == 0:
        out["flange_thickness"] = out["qr"] = "flange thickness"
        return out
    x_sd = float(roots[0])
    out["flange_thickness"] = x_sd - float(lat[0])
    roots = sp.crossings(tip_h - 0.002, tip_lat, x_sd)
    out["qr"] = "qR" if roots.size == 0 else x_sd - float(roots[0])
    return out
