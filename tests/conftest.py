"""Shared fixtures: random geometries and states from a fixed seed, and the
independent reference machinery of :mod:`reference` importable as a module."""
import math
import os
import sys

import numpy as np
import pytest

# The tests run against the installed package.  `python -m pytest` from the
# repository root puts the root first on sys.path, where the source folder
# wheelset/ (without its compiled _core after a plain `pip install .`) would
# shadow the installed package; drop the root unless the source tree itself
# is built in place (an editable install).
_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if not any(f.startswith("_core") for f in os.listdir(os.path.join(_ROOT, "wheelset"))
           if f.endswith((".so", ".pyd"))):
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _ROOT]

sys.path.insert(0, os.path.dirname(__file__))

import reference as ref  # noqa: E402
import wheelset  # noqa: E402

SEED = 20150601


@pytest.fixture
def rng():
    return np.random.default_rng(SEED)


def on_flanks(G, psi, theta, margin=0.05):
    """True if, by the reference solver, each contact lies on its own cone
    (0 < chi+ < R/h, -R/h < chi- < 0, with a margin of ``margin * d``): the
    model's domain."""
    try:
        c = ref.solve_contact(G, psi, theta)
    except RuntimeError:       # no touching configuration found from rest
        return False
    apex = G.R / G.h
    return (margin * G.d < c.chi[0] < apex - margin * G.d
            and -apex + margin * G.d < c.chi[1] < -margin * G.d)


def random_cases(n, seed=SEED, psi_max=0.3, theta_max=0.05):
    """n (reference geometry, package geometry, psi, theta) tuples.

    States whose contacts would leave their cone flanks (large pitch at small
    conicity pushes |y| beyond d0) are outside the single-contact model and
    are redrawn; :func:`test_geometry.test_off_flank_flagged` covers them.
    """
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        G = ref.random_geometry(rng)
        psi, theta = ref.random_state(rng, G, psi_max, theta_max)
        if not on_flanks(G, psi, theta):
            continue
        g = wheelset.Wheelset(G.alpha, G.d0, G.R0, G.r)
        out.append((G, g, psi, theta))
    return out


#: geometries for the large-angle checks (the first is the paper's Fig. 5 set)
LARGE_ANGLE_GEOMETRIES = [(math.atan(0.5), 0.9, 0.23, 0.2236), (0.4, 0.75, 0.46, 0.3),
                          (0.55, 0.6, 0.35, 0.45)]


def large_angle_states(G, seed):
    """Endless random states up to 0.98 of the singular yaw (|h tan psi| < 0.95)
    and |theta| up to 0.3 that keep both contacts on their flanks."""
    rng = np.random.default_rng(seed)
    while True:
        psi = rng.uniform(-0.98, 0.98) * math.atan(1 / G.h)
        theta = rng.uniform(-0.3, 0.3)
        if abs(G.h * math.tan(psi)) < 0.95 and on_flanks(G, psi, theta):
            yield psi, theta
