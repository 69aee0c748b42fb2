"""The fast path of the exact profile motion (issue 8, speed) against the
direct contact solution and against the previous slow path.

The motion integrates the half orbit once and evaluates every sample on the
stored dense output of its steps, and follows the contact along the motion
by one Newton iteration on all five unknowns (roll, and the surface point
of each wheel).  References, neither of which shares that code:

- ``ProfileWheelset.contact`` at each sample pose on its own: the direct
  ``ws_ycontact_solve`` (a global scan at the pose, nested iterations, and a
  global scan that verifies that each contact is the lowest point);
- the previous slow path, still in the core behind two switches of
  ``_core.ysimulate`` / ``_core.ywavelength``: ``dense_cap = 0`` integrates
  the half orbit a second time with the samples, ``nested = 1`` follows the
  contact by the nested iterations (roll around Yb around delta) alone.
  Together they are the implementation before the fast path, bit for bit.

Stated accuracy: the contact at every sample equals the direct solution to
1e-12 (m, rad; measured about 1e-15); the trajectory and the wavelength
equal the slow path's to well within the integration tolerance (the two
differ only by rounding in the contact iterations, which the step-size
control carries to about 1e-10 m on these orbits).
"""
import numpy as np
import pytest

import wheelset
from wheelset import _core
from wheelset import profiles as P

RTOL, ATOL, MAXJ = 1e-10, 1e-13, 100000


@pytest.fixture(scope="module")
def s1002():
    return wheelset.Wheelset.from_profiles(P.s1002(), P.rail_60e1(), inclination=1 / 40)


# (y0, psi0, periods): the benchmark's orbit over a span that is not a whole
# number of periods (every sample at its own place on the orbit), a start
# off the symmetric section, and a large orbit
CASES = [(3e-3, 0.0, 20.37), (2e-3, 1e-3, 7.3), (4e-3, 0.0, 3.1)]


@pytest.mark.parametrize("y0, psi0, periods", CASES)
def test_contact_at_every_sample_is_the_direct_solution(s1002, y0, psi0, periods):
    v = 30.0
    lam = s1002.wavelength(y0)
    t = np.linspace(0, periods * lam / v, 2001)
    tr = s1002.simulate(y0, psi0, v, t)
    assert tr.jump_t.size > 0
    c = tr.contact
    for i in range(t.size):
        ref = s1002.contact(tr.y[i], tr.psi[i])     # one pose: no neighbour seeds it
        assert abs(c.roll[i] - ref.roll) < 1e-12, i
        assert abs(c.z[i] - ref.z) < 1e-12, i
        assert np.max(np.abs(c.points[i] - ref.points)) < 1e-12, i
        assert np.max(np.abs(c.wheel_lateral[i] - ref.wheel_lateral)) < 1e-12, i
        assert np.max(np.abs(c.delta[i] - ref.delta)) < 1e-12, i
        assert np.max(np.abs(c.rolling_radius[i] - ref.rolling_radius)) < 1e-12, i
        assert np.max(np.abs(c.shift[i] - ref.shift)) < 1e-12, i
        assert np.max(np.abs(c.normals[i] - ref.normals)) < 1e-11, i
        assert np.max(np.abs(c.contact_angle[i] - ref.contact_angle)) < 1e-11, i


@pytest.mark.parametrize("y0, psi0, periods", CASES + [(1e-3, -5e-4, 20.37)])
def test_trajectory_against_the_previous_slow_path(s1002, y0, psi0, periods):
    lam0 = s1002.wavelength(y0)
    s = np.linspace(0, periods * lam0, 2001)
    x, tab, lam, jumps, st = _core.ysimulate(s1002._pair, y0, psi0, s, RTOL, ATOL, MAXJ)
    xs, tabs, lams, jumps_s, sts = _core.ysimulate(s1002._pair, y0, psi0, s, RTOL, ATOL, MAXJ,
                                                   0, 1)
    assert st == sts == 0
    assert lam == pytest.approx(lams, rel=1e-9)
    assert np.max(np.abs(x - xs)) < 1e-9
    # contact table: roll, height, points, normals, radii, ... (the second
    # gap is NaN on both where the contact was followed along its branch)
    assert np.array_equal(np.isnan(tab), np.isnan(tabs))
    assert np.nanmax(np.abs(tab - tabs)) < 1e-8
    # the same jumps, on the same wheels, between the same contact points
    assert jumps.shape == jumps_s.shape and jumps.shape[0] > 0
    assert np.array_equal(jumps[:, 3], jumps_s[:, 3])
    assert np.max(np.abs(jumps[:, 0] - jumps_s[:, 0])) < 1e-6
    assert np.max(np.abs(jumps[:, 1:3] - jumps_s[:, 1:3])) < 1e-9
    assert np.max(np.abs(jumps[:, 4:] - jumps_s[:, 4:])) < 1e-8


def test_wavelength_against_the_previous_slow_path(s1002):
    a = np.array([1e-3, 2e-3, 3e-3, 4e-3])
    lam, ymin, nj, st = _core.ywavelength(s1002._pair, a, RTOL, ATOL, 1000)
    lams, ymins, njs, sts = _core.ywavelength(s1002._pair, a, RTOL, ATOL, 1000, 0, 1)
    assert np.all(st == 0) and np.all(sts == 0)
    assert np.array_equal(nj, njs)
    assert np.max(np.abs(lam / lams - 1)) < 1e-9
    assert np.max(np.abs(ymin - ymins)) < 1e-9


def test_full_store_falls_back_on_two_integrations(s1002):
    """A dense store too small for the half orbit's steps: the motion is
    integrated twice, exactly as with no store at all."""
    s = np.linspace(0, 30.0, 301)
    small = _core.ysimulate(s1002._pair, 3e-3, 0.0, s, RTOL, ATOL, MAXJ, 2)
    none = _core.ysimulate(s1002._pair, 3e-3, 0.0, s, RTOL, ATOL, MAXJ, 0)
    for a, b in zip(small, none):
        assert np.array_equal(a, b, equal_nan=True)
    wl_small = _core.ywavelength(s1002._pair, np.array([3e-3]), RTOL, ATOL, 1000, 2)
    wl_none = _core.ywavelength(s1002._pair, np.array([3e-3]), RTOL, ATOL, 1000, 0)
    assert wl_small[0][0] == wl_none[0][0] == small[2]


def test_dense_cap_bad_input(s1002):
    s = np.linspace(0, 1.0, 3)
    with pytest.raises(ValueError, match="dense_cap"):
        _core.ysimulate(s1002._pair, 3e-3, 0.0, s, RTOL, ATOL, MAXJ, -1)
    with pytest.raises(ValueError, match="dense_cap"):
        _core.ywavelength(s1002._pair, np.array([3e-3]), RTOL, ATOL, 1000, 10 ** 7)
