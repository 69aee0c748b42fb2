"""Two contact jumps of one wheel within a few centimetres of track.

S1002 on 60E1 at 1:20 with an amplitude just above 6 mm: on its way back from
the turning point the left wheel's contact jumps twice in 25 mm of track
(tread -> flange root -> field side), and the mirror image happens on the
right wheel half an orbit later.  A jump located on the wrong one of several
other minima, or a second minimum reaching the contact right after a jump,
used to end the motion or put it on a wrong branch.  The reference here is
independent of the core's events: SciPy integrates the public rates, whose
contact is the global solve at every evaluation (no branches, no events).
"""
import numpy as np
import pytest

import wheelset
from wheelset import profiles

scipy_integrate = pytest.importorskip("scipy.integrate")


@pytest.fixture(scope="module")
def ws20():
    return wheelset.Wheelset.from_profiles(profiles.s1002(), profiles.rail_60e1(),
                                           inclination=1 / 20)


def _half_orbit_scipy(ws, y_max):
    def f(s, u):
        r = ws.rates(u[0], u[1], 1.0)
        return [float(r[3]), float(r[0])]
    ev = lambda s, u: u[1]
    ev.terminal, ev.direction = True, 1
    sol = scipy_integrate.solve_ivp(f, (0, 40), [y_max, 0.0], rtol=1e-10, atol=1e-14,
                                    events=ev, max_step=0.02, dense_output=True)
    assert sol.status == 1
    return sol


@pytest.mark.parametrize("y_max", [6.2e-3, 6.3e-3])
def test_wavelength_through_close_jumps(ws20, y_max):
    sol = _half_orbit_scipy(ws20, y_max)
    lam_ref = 2 * sol.t_events[0][0]
    lam = float(ws20.wavelength(y_max))
    assert lam == pytest.approx(lam_ref, rel=2e-6)
    # the orbit is symmetric: the half orbit ends at -y_max
    assert sol.y_events[0][0][0] == pytest.approx(-y_max, abs=1e-8)
    # and it is far shorter than just below the first jump (6.0 mm: 35.8 m)
    assert lam < 0.5 * float(ws20.wavelength(6.0e-3))


def test_jumps_on_the_trajectory_match_the_global_contact(ws20):
    y_max = 6.2e-3
    sol = _half_orbit_scipy(ws20, y_max)
    lam = float(ws20.wavelength(y_max))
    tr = ws20.simulate(y_max, 0.0, 1.0, np.linspace(0.0, lam / 2, 201))
    # where the global contact's lateral position changes by more than 1 mm
    # between samples of the independent solution
    s = np.linspace(0.0, sol.t_events[0][0], 8001)
    u = sol.sol(s)
    wl = ws20.contact(u[0], u[1]).wheel_lateral
    moved = np.flatnonzero((np.abs(np.diff(wl, axis=0)) > 1e-3).any(axis=1))
    s_ref = 0.5 * (s[moved] + s[moved + 1])
    assert len(s_ref) == 4
    # simulate at v = 1 m/s: the jumps' times are their distances along the track
    got = np.sort(np.asarray(tr.jump_t))
    assert len(got) == 4
    assert np.allclose(got, s_ref, atol=2 * (s[1] - s[0]))


@pytest.mark.parametrize("psi0", [1.5e-3, 1e-3])
def test_start_off_the_turning_point(ws20, psi0):
    # a start with yaw, whose orbit crosses the double jump: the distance
    # between two yaw zeros of SciPy's motion (global contact at every
    # evaluation) is half the wavelength the core finds.  psi0 = 1 mrad turns
    # less than 1 um past the second jump (at about 6.0745 mm): the orbit
    # meets the jump's locus almost tangentially, the gap dips below the
    # contact's between two step ends, and the core finds it only by probing
    # inside such steps (it missed it, and the wavelength by 0.4 %, before)
    y0 = 3e-3
    lam = ws20.simulate(y0, psi0, 1.0, [0.0, 1.0]).wavelength

    def f(s, u):
        r = ws20.rates(u[0], u[1], 1.0)
        return [float(r[3]), float(r[0])]
    ev = lambda s, u: u[1]
    sol = scipy_integrate.solve_ivp(f, (0, 60), [y0, psi0], rtol=1e-10, atol=1e-14,
                                    events=ev, max_step=0.02)
    s0, s1 = sol.t_events[0][:2]
    assert lam == pytest.approx(2 * (s1 - s0), rel=2e-6)


def test_start_into_the_steep_flange_ends_at_the_flange(ws20):
    # 3 mrad of yaw at the centre of a 1:20 pair is an orbit of some 18 mm:
    # it runs onto the flange, where the single-point model ends (a status
    # naming the flange, not a failed contact iteration)
    with pytest.raises(ValueError, match="flange"):
        ws20.simulate(0.0, 3e-3, 1.0, [0.0, 1.0])
