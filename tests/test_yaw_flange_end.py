"""The exact motion ends where a contact reaches the flange (issue 8: where
the single-point model ends, a status and a message).  The reference is the
zero-yaw contact geometry of the same pair (ws_pcontact2d, no code shared
with the motion): it says from which lateral displacement a wheel touches
with its flange (contact angle above 45 degrees)."""
import numpy as np
import pytest

import wheelset
from wheelset import _core
from wheelset import profiles as P


@pytest.fixture(scope="module")
def s1002():
    return wheelset.Wheelset.from_profiles(P.s1002(), P.rail_60e1(), inclination=1 / 40)


def _flange_from(ws):
    y = np.linspace(0.0, 0.01, 2001)
    fl = ws.contact_geometry(y).flange.any(axis=-1)
    return float(y[np.flatnonzero(fl)[0]])


def test_orbit_starting_on_the_flange_is_refused(s1002):
    yf = _flange_from(s1002)
    assert 5e-3 < yf < 8e-3
    for a in (yf + 2.5e-4, yf + 1e-3):
        with pytest.raises(ValueError, match="flange"):
            s1002.wavelength(a)
        with pytest.raises(ValueError, match="flange"):
            s1002.simulate(a, 0.0, 30.0, np.linspace(0, 1.0, 11))


def test_orbits_below_the_flange_never_touch_it(s1002):
    """The largest orbits that exist keep every contact below 45 degrees
    (the motion would have stopped there), and reach close to the flange."""
    yf = _flange_from(s1002)
    for a in (yf - 1e-3, yf - 2.5e-4):
        lam = s1002.wavelength(a)
        t = np.linspace(0, 1.37 * lam / 30.0, 1501)
        tr = s1002.simulate(a, 0.0, 30.0, t)
        assert np.all(tr.contact.contact_angle < np.pi / 4)
        assert not tr.contact.flange.any()
    # a yaw at the start that carries the orbit over yf: stopped too
    with pytest.raises(ValueError, match="flange"):
        s1002.simulate(yf - 2.5e-4, 4e-3, 30.0, np.linspace(0, 1.0, 11))
    st = _core.ysimulate(s1002._pair, yf - 2.5e-4, 4e-3, np.linspace(0, 30.0, 11), 1e-10, 1e-13,
                         1000)[4]
    assert st == _core.WS_EDOMAIN
