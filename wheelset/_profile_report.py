"""The report's profile section: contact geometry and EN 15302 conicity of
real wheel and rail profiles (S1002 on 60E1 by default).

Figures in mm, as engineers read contact-point charts; everything computed by
:class:`wheelset._profile_wheelset.ProfileWheelset`.
"""
import math

import numpy as np

__all__ = ["profile_section", "exact_section", "default_profile_wheelsets", "AMPLITUDES_MM",
           "conicity_table", "resolve_profile"]

#: amplitudes of the conicity table [mm] (EN 15302 quotes 3 mm, fleets 1-6 mm)
AMPLITUDES_MM = (1, 2, 3, 4, 6)


def resolve_profile(spec, kind):
    """A built-in name (``S1002``, ``60E1``) or a file path to a profile."""
    from . import profiles
    key = str(spec).strip().upper().replace(" ", "")
    if kind == "wheel" and key in ("S1002",):
        return profiles.s1002()
    if kind == "rail" and key in ("60E1", "UIC60"):
        return profiles.rail_60e1()
    return profiles.read_wheel(spec) if kind == "wheel" else profiles.read_rail(spec)


def default_profile_wheelsets():
    """S1002 on 60E1 at 1:40 and 1:20, standard gauge (1435 mm, flange back 1360 mm)."""
    from . import Wheelset, profiles
    w, r = profiles.s1002(), profiles.rail_60e1()
    return [(f"S1002 / 60E1 1:{n}", Wheelset.from_profiles(w, r, inclination=1 / n))
            for n in (40, 20)]


def conicity_table(ws, amplitudes_mm=AMPLITUDES_MM):
    """``tan gamma_e`` (EN 15302) at the amplitudes, NaN where none exists.

    Returns
    -------
    list of (float, float, str)
        ``(amplitude_mm, tan_gamma_e, note)`` per amplitude.
    """
    out = []
    for a in amplitudes_mm:
        try:
            out.append((a, float(ws.equivalent_conicity(a * 1e-3)), ""))
        except ValueError as exc:
            out.append((a, float("nan"), str(exc)))
    return out


def _contact_chart(ctx, label, ws, cg, name):
    """The classic contact-point chart: the left wheel over the left rail,
    joined at the contact points for each lateral displacement."""
    import matplotlib.pyplot as plt
    from matplotlib import cm
    fig, ax = plt.subplots(figsize=(8.5, 5.2))
    (xwl, rwl), _, (xrl, zrl), _ = ws._pts
    sep = 12.0     # the wheel is drawn lifted by this much [mm]
    # wheel profile in the track frame at y = 0, roll 0: Z = zc0 - rho
    zc0 = ws._zc0
    ax.plot(1e3 * xwl, 1e3 * (zc0 - rwl) + sep, color="0.2", lw=1.4, label="left wheel (lifted)")
    ax.plot(1e3 * xrl, 1e3 * zrl, color="0.45", lw=1.4, label="left rail")
    ys = cg.y
    colors = cm.coolwarm((ys - ys.min()) / (np.ptp(ys) or 1.0))
    # the contact point on the wheel, drawn on the undisplaced wheel
    qw = cg.wheel_lateral[:, 0]
    yb = ws.taping_axial[0] + qw
    rho = np.interp(yb, xwl, rwl)
    for i in range(ys.size):
        ax.plot([1e3 * yb[i], 1e3 * cg.rail_lateral[i, 0]],
                [1e3 * (zc0 - rho[i]) + sep, 1e3 * cg.rail_height[i, 0]],
                color=colors[i], lw=0.8)
    lo = min(1e3 * cg.rail_lateral[:, 0].min(), 1e3 * yb.min()) - 12
    hi = max(1e3 * cg.rail_lateral[:, 0].max(), 1e3 * yb.max()) + 12
    ax.set_xlim(lo, hi)
    ax.set_ylim(-32, sep + 34)
    ax.set_xlabel("lateral position in the track, Y [mm] (left rail; field side to the right)")
    ax.set_ylabel("height [mm]")
    ax.set_title(f"{label}: contact points for y = {1e3 * ys.min():.0f} ... "
                 f"{1e3 * ys.max():+.0f} mm (blue to red)")
    sm = plt.cm.ScalarMappable(cmap=cm.coolwarm,
                               norm=plt.Normalize(1e3 * ys.min(), 1e3 * ys.max()))
    fig.colorbar(sm, ax=ax, label="lateral displacement y [mm]")
    ax.set_aspect("equal")
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    return ctx.save(fig, name)


def _functions_figure(ctx, label, ws, cg, name):
    import matplotlib.pyplot as plt
    y = 1e3 * cg.y
    fig, axs = plt.subplots(3, 1, figsize=(7.5, 8.0), sharex=True)
    axs[0].plot(y, 1e3 * cg.delta_r, color="C0")
    axs[0].set_ylabel("delta_r = r_left - r_right [mm]")
    axs[1].plot(y, np.degrees(cg.contact_angle[:, 0]), color="C1", label="left wheel")
    axs[1].plot(y, np.degrees(cg.contact_angle[:, 1]), color="C2", ls="--", label="right wheel")
    axs[1].axhline(math.degrees(cg.flange_angle), color="0.6", lw=0.8, ls=":")
    axs[1].text(y.min(), math.degrees(cg.flange_angle) + 1, "flange contact above",
                fontsize=8, color="0.4")
    axs[1].set_ylabel("contact angle [deg]")
    axs[1].legend(fontsize=8)
    axs[2].plot(y, 1e3 * cg.roll, color="C3")
    axs[2].set_ylabel("roll (theta) [mrad]")
    axs[2].set_xlabel("lateral displacement of the wheelset y [mm]")
    for ax in axs:
        for j in cg.jumps:
            ax.axvline(1e3 * j, color="0.75", lw=0.6, zorder=0)
        ax.grid(alpha=0.3)
    axs[0].set_title(f"{label}: contact geometry functions (grey: contact jumps)")
    fig.tight_layout()
    return ctx.save(fig, name)


def _conicity_figure(ctx, rows, name):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for label, amps, tg in rows:
        ax.plot(amps, tg, marker=".", label=label)
    ax.set_xlabel("lateral amplitude y_max [mm]")
    ax.set_ylabel("equivalent conicity tan gamma_e (EN 15302)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Equivalent conicity against the amplitude")
    fig.tight_layout()
    return ctx.save(fig, name)


def profile_section(ctx):
    """Report section: real profiles, contact geometry and EN 15302 conicity.

    Uses ``ctx.profile_wheelsets`` (a list of ``(label, ProfileWheelset)``),
    by default S1002 on 60E1 at 1:40.
    """
    from .report import Section, _md_table
    pairs = getattr(ctx, "profile_wheelsets", None) or default_profile_wheelsets()
    text, figs, conicity_rows = [], [], []
    text.append(
        "Real profiles: the wheels are surfaces of revolution of the given wheel profile, "
        "the rails prismatic with the given rail profile, placed by the flange-back spacing "
        "(taping lines 70 mm outside the back faces, EN 13715), the gauge 14 mm below the "
        "top of the rails (EN 13674-1) and the rail inclination. At zero yaw the contact is "
        "the rigid contact of the two profiles in the track's cross-section; the roll and "
        "the height of the wheelset follow from both wheels touching. The equivalent "
        "conicity is EN 15302's: the wavelength of `y'' + delta_r(y) / (2 e0 r0) = 0`, "
        "`tan gamma_e = e0 r0 (2 pi / lambda)^2`, computed exactly for the table of "
        "`delta_r` (split at the contact jumps).")
    for k, (label, ws) in enumerate(pairs):
        ctx.progress(f"profile contact geometry: {label}")
        y = np.linspace(-0.008, 0.008, 1601)
        cg = ws.contact_geometry(y)
        chart_y = np.linspace(-0.008, 0.008, 33)
        cg_chart = ws.contact_geometry(chart_y)
        f1 = _contact_chart(ctx, label, ws, cg_chart, f"profile_contact_points_{k}.png")
        f2 = _functions_figure(ctx, label, ws, cg, f"profile_functions_{k}.png")
        figs += [f1, f2]
        ctx.progress(f"EN 15302 conicity: {label}")
        rows = conicity_table(ws)
        amps = np.arange(0.5, 8.01, 0.5)
        tg = []
        for a in amps:
            try:
                tg.append(float(ws.equivalent_conicity(a * 1e-3)))
            except ValueError:
                tg.append(float("nan"))
        conicity_rows.append((label, amps, np.array(tg)))
        fl = cg.y[cg.flange.any(axis=-1)]
        flange_txt = (f"flange contact from |y| = {1e3 * np.min(np.abs(fl)):.2f} mm"
                      if fl.size else "no flange contact within +-8 mm")
        jumps = ", ".join(f"{1e3 * j:+.3f}" for j in cg.jumps) or "none"
        text.append(f"### {label}")
        text.append(
            f"Centred: contact points {2e3 * ws.e0:.2f} mm apart (2 e0), mean rolling radius "
            f"r0 = {1e3 * ws.r0:.2f} mm, contact on the wheels at "
            f"{1e3 * cg.wheel_lateral[800, 0]:+.2f} mm from the taping line. Contact jumps at "
            f"y = {jumps} mm; {flange_txt}; two-point contact (a second point within "
            f"{1e3 * cg.two_point_gap:g} mm) at {int(cg.two_point.sum())} of {cg.y.size} "
            "values of y (around the jumps).")
        text.append(f"![contact points]({f1})")
        text.append(f"![contact geometry functions]({f2})")
        text.append(_md_table(
            ["y_max [mm]", "tan gamma_e (EN 15302)", "wavelength [m]", "note"],
            [(f"{a:g}", f"{t:.4f}" if t == t else "n/a",
              f"{2 * math.pi * math.sqrt(ws.e0 * ws.r0 / t):.3f}" if t == t and t > 0 else "n/a",
              note or "") for a, t, note in rows]))
    f3 = _conicity_figure(ctx, conicity_rows, "profile_conicity.png")
    figs.append(f3)
    text.append(f"![equivalent conicity]({f3})")
    return Section("Real profiles: contact geometry and EN 15302 equivalent conicity", text, figs)


def _klingel(ws):
    """Nominal conicity h0 (tangent of the centred contact angle) and Klingel's wavelength."""
    h0 = float(np.mean(np.tan(ws.contact_geometry(np.zeros(1)).contact_angle[0])))
    return h0, (2 * math.pi * math.sqrt(ws.e0 * ws.r0 / h0) if h0 > 0 else float("nan"))


def _exact_row(ws, a, h0, lam_k):
    """Exact 3D wavelength, EN 15302 and Klingel at amplitude ``a`` [mm], and
    why the exact orbit does not exist ("" where it does)."""
    why = ""
    try:
        lam = float(ws.wavelength(a * 1e-3))
    except ValueError as exc:
        lam, why = float("nan"), str(exc)
    try:
        t_en = float(ws.equivalent_conicity(a * 1e-3))
    except ValueError:
        t_en = float("nan")
    lam_en = 2 * math.pi * math.sqrt(ws.e0 * ws.r0 / t_en) if t_en > 0 else float("nan")
    t_ex = ws.e0 * ws.r0 * (2 * math.pi / lam) ** 2 if lam == lam else float("nan")
    return dict(a=a, lam=lam, lam_en=lam_en, lam_k=lam_k, t_ex=t_ex, t_en=t_en, h0=h0), why


def _exact_rows(ws, amplitudes_mm):
    """Exact 3D wavelength, EN 15302 and Klingel (nominal conicity) per amplitude."""
    h0, lam_k = _klingel(ws)
    return [_exact_row(ws, a, h0, lam_k)[0] for a in amplitudes_mm]


def _amplitude_sweep(ws, step_mm=0.25, start_mm=1.0, stop_mm=10.0):
    """Exact and EN 15302 rows from ``start_mm`` in steps of ``step_mm`` up to
    the last amplitude whose exact orbit exists (it ends at flange contact,
    or where the single-point model ends); that limit, and why, as text."""
    h0, lam_k = _klingel(ws)
    rows = []
    for a in np.arange(start_mm, stop_mm + 1e-9, step_mm):
        row, why = _exact_row(ws, float(a), h0, lam_k)
        if why:
            return rows, why
        rows.append(row)
    return rows, ""


def _exact_figure(ctx, results, name):
    """Per pair (one row each): wavelength and tan gamma_e against the
    amplitude, exact 3D, EN 15302 and Klingel with the nominal conicity."""
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(len(results), 2, figsize=(11, 3.6 * len(results)), squeeze=False)
    for k, (label, rows) in enumerate(results):
        a = [r["a"] for r in rows]
        ax0, ax1 = axs[k]
        ax0.plot(a, [r["lam"] for r in rows], color="C0", marker="o", ms=3, label="exact 3D")
        ax0.plot(a, [r["lam_en"] for r in rows], color="C1", ls="--", label="EN 15302")
        ax0.axhline(rows[0]["lam_k"], color="C3", ls=":",
                    label=f"Klingel, nominal h0 = {rows[0]['h0']:.4f}")
        ax1.plot(a, [r["t_ex"] for r in rows], color="C0", marker="o", ms=3, label="exact 3D")
        ax1.plot(a, [r["t_en"] for r in rows], color="C1", ls="--", label="EN 15302")
        ax1.axhline(rows[0]["h0"], color="C3", ls=":", label="nominal h0 (Klingel)")
        ax0.set_ylabel("wavelength [m]")
        ax1.set_ylabel("tan gamma_e")
        ax0.set_title(f"{label}: kinematic wavelength")
        ax1.set_title(f"{label}: equivalent conicity")
        for ax in (ax0, ax1):
            ax.set_xlabel("lateral amplitude y_max [mm] (up to flange contact)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return ctx.save(fig, name)


def _shift_figure(ctx, pairs, name):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    psi = np.linspace(-0.01, 0.01, 41)
    for k, (label, ws) in enumerate(pairs):
        c = ws.contact(np.zeros_like(psi), psi)
        ax.plot(1e3 * psi, 1e3 * c.shift[:, 0], color=f"C{k}", label=f"{label}: left wheel")
        ax.plot(1e3 * psi, 1e3 * c.shift[:, 1], color=f"C{k}", ls="--",
                label=f"{label}: right wheel")
    ax.set_xlabel("yaw psi [mrad] (centred wheelset, y = 0)")
    ax.set_ylabel("contact ahead of the axle's vertical plane [mm]")
    ax.set_title("Yawed contact: longitudinal shift of the contact points")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return ctx.save(fig, name)


def exact_section(ctx):
    """Report section: the exact 3D kinematic oscillation with real profiles
    against EN 15302 and Klingel."""
    from .report import Section, _md_table
    pairs = getattr(ctx, "profile_wheelsets", None) or default_profile_wheelsets()
    text = [
        "The exact rigid kinematics of the wheelset with these profiles: both wheels roll "
        "without slip on their rails, the contact of each wheel with yaw is the full 3D "
        "contact of a surface of revolution with a prismatic rail, and the contact jumps are "
        "events of the motion. EN 15302 reduces this to the zero-yaw `delta_r` and Klingel's "
        "equation; Klingel's formula with the nominal conicity `h0` (the tangent of the "
        "contact angle of the centred wheelset) is the linear value. The exact conicity is "
        "`e0 r0 (2 pi / lambda)^2` with the exact wavelength."]
    results = []
    for label, ws in pairs:
        ctx.progress(f"exact 3D wavelengths: {label}")
        rows = _exact_rows(ws, (1, 2, 3, 4, 5, 6))
        sweep, why = _amplitude_sweep(ws)
        results.append((label, sweep or rows))
        limit = (f" The exact orbits exist up to y_max = {sweep[-1]['a']:g} mm (0.25 mm "
                 f"steps); beyond, {why.split(': ', 1)[-1]}" if sweep and why else "")
        text.append(f"**{label}** (nominal conicity h0 = {rows[0]['h0']:.4f}, Klingel's "
                    f"wavelength {rows[0]['lam_k']:.3f} m).{limit}")
        text.append(_md_table(
            ["y_max [mm]", "lambda exact [m]", "lambda EN 15302 [m]", "tan gamma_e exact",
             "tan gamma_e EN 15302", "exact / EN 15302"],
            [(f"{r['a']:g}", f"{r['lam']:.3f}" if r["lam"] == r["lam"] else "n/a (flange)",
              f"{r['lam_en']:.3f}" if r["lam_en"] == r["lam_en"] else "n/a",
              f"{r['t_ex']:.4f}" if r["t_ex"] == r["t_ex"] else "n/a",
              f"{r['t_en']:.4f}" if r["t_en"] == r["t_en"] else "n/a",
              f"{r['t_ex'] / r['t_en']:.4f}" if r["t_ex"] == r["t_ex"] and r["t_en"] > 0
              else "n/a") for r in rows]))
    f1 = _exact_figure(ctx, results, "profile_exact_wavelength.png")
    f2 = _shift_figure(ctx, pairs, "profile_yaw_shift.png")
    ctx.progress(f"exact orbits: {pairs[0][0]}")
    f3 = _portrait_figure(ctx, pairs[0][0], pairs[0][1], "profile_phase_portrait.png")
    text.append(f"![exact against EN 15302]({f1})")
    text.append(f"![longitudinal shift of the yawed contact]({f2})")
    text.append(f"![exact orbits]({f3})")
    return Section("Real profiles: the exact 3D kinematic oscillation against EN 15302", text,
                   [f1, f2, f3])


def _portrait_figure(ctx, label, ws, name):
    """Closed orbits of the exact motion in the (y, psi) plane, with the jumps."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for k, a in enumerate((0.5, 1, 2, 3, 4, 5, 6)):
        try:
            lam = float(ws.wavelength(a * 1e-3))
            tr = ws.simulate(a * 1e-3, 0.0, 1.0, np.linspace(0.0, lam, 401))
        except ValueError:
            continue
        ax.plot(1e3 * tr.y, 1e3 * tr.psi, color=f"C{k}", lw=1.1, label=f"y_max = {a:g} mm")
        ax.plot(1e3 * tr.jump_y, 1e3 * tr.jump_psi, "k.", ms=4)
    ax.plot([], [], "k.", label="contact jumps")
    ax.set_xlabel("lateral displacement y [mm]")
    ax.set_ylabel("yaw psi [mrad]")
    ax.set_title(f"{label}: exact kinematic orbits (one wavelength each)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    return ctx.save(fig, name)
