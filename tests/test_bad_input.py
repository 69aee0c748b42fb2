"""Bad input: ValueError/TypeError naming the parameter; never a crash or a silent NaN."""
import math

import numpy as np
import pytest

import wheelset

GOOD = dict(alpha=0.2, d0=0.75, R0=0.46, r=0.3)
BAD_SCALARS = ["0.1", b"0.1", 0.1 + 0j, 1j, [0.1], (0.1,), np.array([0.1, 0.2]), None,
               object(), {"a": 1}]


def raises_naming(name, fn, *args, **kw):
    with pytest.raises((ValueError, TypeError)) as exc:
        fn(*args, **kw)
    assert name in str(exc.value), f"{name!r} not in message {str(exc.value)!r}"
    return exc.value


# ------------------------------------------------------------- constructor
@pytest.mark.parametrize("alpha", [0.0, -0.1, math.pi / 2, 2.0, math.nan, math.inf, -math.inf])
def test_bad_alpha(alpha):
    e = raises_naming("alpha", wheelset.Wheelset, **{**GOOD, "alpha": alpha})
    assert isinstance(e, ValueError)


@pytest.mark.parametrize("name", ["d0", "R0", "r"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf, -math.inf])
def test_bad_lengths(name, value):
    e = raises_naming(name, wheelset.Wheelset, **{**GOOD, name: value})
    assert isinstance(e, ValueError)


@pytest.mark.parametrize("name", ["alpha", "d0", "R0", "r"])
@pytest.mark.parametrize("value", BAD_SCALARS, ids=lambda v: type(v).__name__)
def test_bad_scalar_types(name, value):
    raises_naming(name, wheelset.Wheelset, **{**GOOD, name: value})


def test_numpy_scalars_accepted():
    g = wheelset.Wheelset(np.float32(0.2), np.float64(0.75), np.int64(1), 0.3)
    assert g.R0 == 1.0


@pytest.mark.parametrize("h,l,k,name", [
    (0.2, 0.0, 3.0, "l"), (0.2, 1.0, 3.0, "l"), (0.2, -0.1, 3.0, "l"), (0.2, 1.5, 3.0, "l"),
    (0.2, math.nan, 3.0, "l"), (0.2, 0.5, 0.5, "k"), (0.2, 0.1, 0.5, "k"),
    (0.2, 0.1, math.nan, "k"), (0.2, 0.1, math.inf, "k"), (0.0, 0.1, 3.0, "h"),
    (-0.2, 0.1, 3.0, "h"), (math.nan, 0.1, 3.0, "h"), (math.inf, 0.1, 3.0, "h"),
])
def test_bad_dimensionless(h, l, k, name):
    raises_naming(name, wheelset.Wheelset.from_dimensionless, h, l, k)


def test_k_equal_one_minus_l_in_decimal():
    """k = 1 - l written in decimal (k=0.9, l=0.1) means R0 = 0: must raise, not give
    a geometry with R0 ~ 5.6e-18 m from rounding of k - 1 + l."""
    raises_naming("k", wheelset.Wheelset.from_dimensionless, 0.2, 0.1, 0.9)


def test_bad_dimensionless_d():
    raises_naming("d", wheelset.Wheelset.from_dimensionless, 0.2, 0.1, 3.0, d=0.0)
    raises_naming("d", wheelset.Wheelset.from_dimensionless, 0.2, 0.1, 3.0, d=math.nan)
    raises_naming("h", wheelset.Wheelset.from_dimensionless, "0.2", 0.1, 3.0)


# ------------------------------------------------------------- pointwise
G = wheelset.fig5()            # h = 0.5: singular lines at atan(2) = 1.1071
PSI_OUT = [1.2, -1.2, math.atan(2.0) + 1e-12, math.pi / 2, -math.pi / 2, 2.0, 10.0]

CALLS = {
    "position": lambda psi, theta: G.position(psi, theta),
    "contact": lambda psi, theta: G.contact(psi, theta),
    "contact_points": lambda psi, theta: G.contact_points(psi, theta),
    "rates": lambda psi, theta: G.rates(psi, theta, 1.0),
    "B": lambda psi, theta: G.B(psi, theta, 1.0),
    "field": lambda psi, theta: G.field(psi, theta),
    "jacobian": lambda psi, theta: G.jacobian(psi, theta),
    "first_integral": lambda psi, theta: G.first_integral(psi, theta),
}


@pytest.mark.parametrize("call", CALLS)
@pytest.mark.parametrize("psi", PSI_OUT)
def test_state_outside_domain(call, psi):
    e = raises_naming("psi", CALLS[call], psi, 0.0)
    assert isinstance(e, ValueError)
    # also inside an array with good elements
    raises_naming("psi", CALLS[call], np.array([0.0, 0.1, psi]), 0.0)


@pytest.mark.parametrize("call", CALLS)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nonfinite_state(call, bad):
    raises_naming("psi", CALLS[call], bad, 0.0)
    raises_naming("theta", CALLS[call], 0.0, bad)
    raises_naming("theta", CALLS[call], 0.1, np.array([0.0, bad]))


@pytest.mark.parametrize("call", CALLS)
def test_bad_array_inputs(call):
    fn = CALLS[call]
    raises_naming("psi", fn, [[0.1, 0.2], [0.3]], 0.0)            # ragged
    raises_naming("theta", fn, 0.1, [[0.1, 0.2], [0.3]])
    raises_naming("psi", fn, np.array([0.1 + 1j, 0.2]), 0.0)      # complex arrays
    raises_naming("theta", fn, 0.1, np.array([0.0j]))
    raises_naming("psi", fn, 0.1 + 0j, 0.0)
    raises_naming("psi", fn, np.array([0.1, None], dtype=object), 0.0)   # object arrays
    raises_naming("theta", fn, 0.1, np.array([0.1, 0.2], dtype=object))
    raises_naming("psi", fn, "0.1", 0.0)
    raises_naming("theta", fn, 0.1, ["a", "b"])


def test_bad_speed():
    raises_naming("v", G.rates, 0.1, 0.0, math.nan)
    raises_naming("v", G.rates, 0.1, 0.0, "1")
    raises_naming("v", G.B, 0.1, 0.0, 1j)
    raises_naming("v", G.linearise, math.inf)
    raises_naming("v", G.omega, math.nan)


def test_B_singular_at_saddle():
    with pytest.raises(ValueError) as exc:
        G.rates(1.0, 0.0, 1.0)
    assert "B" in str(exc.value)
    with pytest.raises(ValueError) as exc:
        G.B(1.0, 0.0, 1.0)
    assert "B" in str(exc.value)


def test_no_nan_inside_domain():
    for g in (G, wheelset.standard_gauge(0.05), wheelset.standard_gauge(0.4),
              wheelset.Wheelset(0.55, 0.5, 0.3, 0.5)):
        lim = 0.98 * g.psi_singular
        psi = np.linspace(-lim, lim, 41)[:, None]
        theta = np.linspace(-0.3, 0.3, 31)[None, :]
        y, z = g.position(psi, theta)
        c = g.contact(psi, theta)
        F = g.field(psi, theta)
        Phi = g.first_integral(psi, theta)
        J = g.jacobian(psi, theta)
        for arr in (y, z, c.points, c.normals, c.chi, c.xi, c.gamma, c.delta,
                    c.rolling_radius, c.contact_angle, F[0], F[1], Phi, J):
            assert np.all(np.isfinite(arr))
        # physical rates: finite wherever B is regular; B singular raises instead
        if len(g.fixed_points().saddles) == 0:
            for arr in g.rates(psi * 0.5, theta * 0.1, 3.0):
                assert np.all(np.isfinite(arr))
