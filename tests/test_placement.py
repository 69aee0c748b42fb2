"""Placement helpers of the profile wheelset (issue 10 made them vectorised):
against the obvious point-by-point loop."""
import math

import numpy as np
import pytest

from wheelset import _profile_wheelset as pw
from wheelset import profiles as P


def _loop_run(u, z):
    """The longest run around the highest point along which u increases by
    more than 1e-9 and |dz| < MAX_RAIL_SLOPE * du, walked point by point."""
    top = int(np.argmax(z))

    def ok(i, j):
        du = u[j] - u[i]
        return du > 1e-9 and abs(z[j] - z[i]) < pw.MAX_RAIL_SLOPE * du

    lo = top
    while lo > 0 and ok(lo - 1, lo):
        lo -= 1
    hi = top
    while hi < len(u) - 1 and ok(hi, hi + 1):
        hi += 1
    return lo, hi


def _rails():
    r = P.rail_60e1()
    out = []
    for inc in (0.0, 1 / 40, 1 / 20, 0.1, 0.2):
        for rr in (r, r.mirrored(), P.circle(0.3)):
            out.append(pw._incline(np.asarray(rr.lateral), np.asarray(rr.height),
                                   math.atan(inc)))
    # a head with a vertical step and a backward point on each side of the top
    u = np.linspace(-0.03, 0.03, 61)
    z = -u ** 2
    u[10] = u[9]
    u[50] = u[49] - 1e-4
    out.append((u, z))
    z2 = z.copy()
    z2[45] -= 0.01                    # a near-vertical drop: slope 100 > 50
    out.append((np.linspace(-0.03, 0.03, 61), z2))
    return out


@pytest.mark.parametrize("k", range(len(_rails())))
def test_monotone_run_equals_the_point_by_point_loop(k):
    u, z = _rails()[k]
    lo, hi = _loop_run(u, z)
    if hi - lo + 1 < 5:
        with pytest.raises(ValueError, match="fewer than 5 points"):
            pw._monotone_run(u, z, "rail")
        return
    ru, rz = pw._monotone_run(u, z, "rail")
    np.testing.assert_array_equal(ru, u[lo:hi + 1])
    np.testing.assert_array_equal(rz, z[lo:hi + 1])


def test_monotone_run_too_short():
    u = np.array([0.0, 1e-3, 1e-3, 2e-3, 2e-3, 3e-3])
    z = np.array([0.0, 1e-4, 2e-4, 1e-4, 0.0, -1e-4])
    assert _loop_run(u, z)[1] - _loop_run(u, z)[0] + 1 < 5
    with pytest.raises(ValueError, match="fewer than 5 points"):
        pw._monotone_run(u, z, "left rail profile")
