# Type stubs for the C extension wheelset._core (see wheelset/_core.c).
# Every ufunc takes the geometry (alpha, d0, R0, r) as its first four inputs
# and returns the core's status code per element as its last output.
from typing import Any

import numpy as np

_ufunc = np.ufunc

geometry: _ufunc          # (alpha,d0,R0,r) -> (h,d,R,z0,k,l,status)
position: _ufunc          # (...,psi,theta) -> (y,z,status)
B: _ufunc                 # (...,psi,theta,v) -> (B,status)
domain: _ufunc            # (...,psi,theta) -> (q^2,B denominator/rest,flank margin,status)
rates: _ufunc             # (...,psi,theta,v) -> (dpsi,dtheta,dphi,status)
field_pseudo: _ufunc      # (...,psi,theta) -> (psi',theta',status)
jacobian_pseudo: _ufunc   # (...,psi,theta) -> (J00,J01,J10,J11,status)
first_integral: _ufunc    # (...,psi,theta) -> (Phi,status)
frequencies: _ufunc       # (...,v) -> (omega,omega_K,status)
rotation: _ufunc          # (psi,theta,phi) -> (R00..R22,status), eq. (11); no geometry inputs
equivalent_conicity: _ufunc  # (...,v,omega) -> (h*,status)
joly_conicity: _ufunc     # (...,r_w) -> (h*,status)
linearise: _ufunc         # (...,v) -> (a01,b10,omega,a03,a21,b30,b12,lyapunov,spin_rate,status)
fixed_points: _ufunc      # (...) -> (nsaddle,psi_saddle,eig_saddle,eig_origin,psi_singular,status)
contact: _ufunc           # gufunc (...,psi,theta,phi,x) -> (packed[26],status)
orbit: _ufunc             # (...,kind,amplitude) -> (psi_max,theta_max,y_max,level,tau_period,wavelength,status)
orbit_point: _ufunc       # (...,psi_max,u) -> (psi,theta,status)
orbit_limits: _ufunc      # (...) -> (psi_lim,level_lim,status)

def geometry_from_hlk(h: float, l: float, k: float, d: float, /) -> tuple[float, float, float, float]: ...
def simulate(params: tuple[float, float, float, float], y0: tuple[float, float, float],
             t0: float, t1: float, v: float, x0: float, pseudo: bool,
             rtol: tuple[float, float, float, float], atol: tuple[float, float, float, float],
             max_step: float, max_steps: int, margin: float, t_eval: Any,
             events: list[tuple[int, float, int, int]], method: int, dense_output: bool,
             /) -> dict[str, Any]: ...
def simulate_many(params: tuple[float, float, float, float], y0s: np.ndarray, t0: float,
                  t1: float, v: float, x0: float, pseudo: bool,
                  rtol: tuple[float, float, float, float], atol: tuple[float, float, float, float],
                  max_step: float, max_steps: int, margin: float, t_eval: np.ndarray,
                  method: int, first: int, step: int, planes: np.ndarray, info: np.ndarray,
                  cancel: np.ndarray, /) -> None: ...
def dense_eval(dense: np.ndarray, n: int, t0: float, dir: float, T: float,
               shift: tuple[float, float, float, float], t: np.ndarray,
               /) -> tuple[np.ndarray, np.ndarray]: ...
def scalar(index: int, params: tuple[float, float, float, float], /,
           *inputs: float) -> tuple[Any, ...]: ...

SCALAR_INDEX: dict[str, int]

WS_OK: int
WS_EPARAM: int
WS_EDOMAIN: int
WS_ESINGULAR: int
WS_ENONFINITE: int
WS_EMAXSTEPS: int
WS_ESTEPSIZE: int
WS_ENOORBIT: int
WS_ECONVERGE: int
WS_ERHS: int
WS_EBUFFER: int
WS_EINTR: int
WS_WCONE: int
WS_WTERMINAL: int
WS_EV_PSI: int
WS_EV_THETA: int
WS_EV_Y: int
WS_EV_YAW_EXT: int
WS_EV_Y_EXT: int
WS_EV_PITCH_EXT: int
WS_EV_X: int
WS_TRAJ_NUSER: int
WS_AMP_PSI: int
WS_AMP_THETA: int
WS_AMP_Y: int
WS_AMP_LEVEL: int
WS_TRAJ_EV_SINGULAR: int   # offsets of the domain events after the user events
WS_TRAJ_EV_BSING: int
WS_TRAJ_EV_FLANK: int

# EN 15313 wheel dimensions in one pass (csrc/ws_dims.c)
def wheel_dims(x: np.ndarray, f: np.ndarray, /) -> tuple[int, float, float, float, float, float]: ...
WS_DIMS_ALL: int
WS_DIMS_NOTAPING: int
WS_DIMS_NOFLANGE: int
WS_DIMS_NOSD: int
WS_DIMS_NOQR: int
