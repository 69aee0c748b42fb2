"""Input conversion and the mapping from the C core's status codes to exceptions.

The core never raises: each ufunc returns a status per element.  This module is
the one place that turns those codes into ``ValueError`` messages naming the
parameter and its allowed range.
"""
import numbers
import warnings

import numpy as np

from . import _core

#: messages for error statuses; ``{domain}`` is filled in by the caller
_MESSAGES = {
    _core.WS_EPARAM: "a parameter is outside its allowed range",
    _core.WS_EDOMAIN: "state outside the model's domain: it requires |psi| < pi/2 and "
                      "|h tan psi| < 1, i.e. |psi| < {psi_singular:.6g} rad (the singular lines)",
    _core.WS_ESINGULAR: "B(psi, theta) of eq. (43) is singular or negative here (its "
                        "denominator is <= 0): rolling without slip has no solution at this "
                        "state, which lies beyond the model's physical domain (check "
                        "Wheelset.contact(...).status: the contacts leave the cone flanks first)",
    _core.WS_ENONFINITE: "non-finite input (NaN or inf)",
    _core.WS_ENOORBIT: "no closed orbit exists at this amplitude: it lies beyond the "
                       "separatrix or the singular lines (largest closed orbit: psi_max < "
                       "{psi_lim:.6g} rad, first-integral level < {level_lim:.6g})",
    _core.WS_ECONVERGE: "the computation did not converge (too close to the separatrix?)",
}


class ModelDomainWarning(UserWarning):
    """A result exists mathematically but leaves the physical model's domain."""


def warn_cone(status, what):
    """Warn if any element has the core's WS_WCONE status."""
    n = int(np.sum(np.asarray(status) == _core.WS_WCONE))
    if n:
        warnings.warn(f"{what}: at {n} of {np.size(status)} elements a contact point leaves "
                      "its cone flank (passes a cone apex or the central ridge); the "
                      "single-contact bicone model does not describe that motion",
                      ModelDomainWarning, stacklevel=3)


def as_float_array(value, name):
    """Convert ``value`` to a float64 array, or raise naming ``name``.

    Accepts Python scalars, NumPy scalars and (nested, rectangular) sequences of
    real numbers.  Ragged lists, strings, complex numbers and objects raise
    ``TypeError`` or ``ValueError`` with the parameter's name.
    """
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a real number or an array of real numbers, "
                        f"not {type(value).__name__}")
    if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be real, not complex")
    try:
        arr = np.asarray(value)
    except ValueError as exc:   # ragged nested sequences
        raise ValueError(f"{name} must be a rectangular array of real numbers: {exc}") from None
    if arr.dtype.kind == "c":
        raise TypeError(f"{name} must be real, not complex")
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be a real number or an array of real numbers, "
                        f"not an array of dtype {arr.dtype}")
    return arr.astype(np.float64, copy=False)


def real_scalar(value, name, *, positive=False, finite=True):
    """A Python float from a real scalar, checked; raise naming ``name``."""
    arr = as_float_array(value, name)
    if arr.ndim != 0:
        raise TypeError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    x = float(arr)
    if finite and not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    if positive and not x > 0:
        raise ValueError(f"{name} must be > 0, got {x}")
    return x


def check_status(status, args, names, context=None):
    """Raise ``ValueError`` if any element of ``status`` is an error code.

    ``args``/``names`` are the broadcast inputs (for naming the first bad
    element); ``context`` fills placeholders in the messages.
    """
    status = np.asarray(status)
    bad = status < 0
    if not bad.any():
        return
    context = context or {}
    for a, n in zip(args, names):
        a = np.asarray(a)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{n} must be finite (got {a[~np.isfinite(a)].flat[0]})")
    idx = np.unravel_index(int(np.flatnonzero(bad)[0]), status.shape) if status.ndim else ()
    code = int(status[idx])
    where = ", ".join(
        f"{n}={float(np.broadcast_to(a, status.shape)[idx]):.6g}" for a, n in zip(args, names)
    )
    msg = _MESSAGES.get(code, f"C core error {code}").format(**context)
    count = int(bad.sum())
    tail = f" ({count} of {status.size} elements; first at index {idx}: {where})" \
        if status.ndim else f" (at {where})"
    raise ValueError(msg + tail)


def scalar_or_array(x):
    """Return a Python float for 0-d results, as NumPy ufuncs do for scalars."""
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x
