"""Command line: ``python -m wheelset {report,reference,compare,fleet} ...``.

``main(argv)`` returns the exit code: 0 success, 1 a comparison tolerance
failed, 2 bad input (a one-line message on stderr, no traceback, nothing
half-written).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

__all__ = ["main"]

DEFAULT_SPEED = 30.0


class UsageError(Exception):
    """Bad input: reported as one line on stderr with exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):   # one line instead of usage + message, exit code 2
        raise UsageError(f"{self.prog}: error: {message}")


def _number(name, positive=False):
    """An argparse type: a finite float (> 0 if ``positive``), errors naming ``name``."""
    def conv(s):
        try:
            x = float(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {s!r}") from None
        if not math.isfinite(x):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {s}")
        if positive and not x > 0:
            raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {s}")
        return x
    return conv


def _positive(name):
    return _number(name, positive=True)


def _real(name):
    return _number(name)


def _geometry_options(p, many=False):
    grp = p.add_argument_group("geometry (default: standard gauge R0=0.46 m, d0=0.75 m, r=0.3 m)")
    ex = grp.add_mutually_exclusive_group()
    nargs = "+" if many else None
    ex.add_argument("--conicity", "-c", type=_positive("--conicity"), nargs=nargs, metavar="H",
                    help="conicity h = tan(alpha)" + (" (one or more)" if many else ""))
    ex.add_argument("--alpha", type=_positive("--alpha"), nargs=nargs, metavar="RAD",
                    help="half cone angle alpha [rad]")
    ex.add_argument("--alpha-deg", type=_positive("--alpha-deg"), nargs=nargs, metavar="DEG",
                    help="half cone angle alpha [deg]")
    grp.add_argument("--d0", type=_positive("--d0"), default=None, help="semi-gauge d0 [m] (0.75)")
    grp.add_argument("--R0", type=_positive("--R0"), default=None,
                     help="nominal rolling radius R0 [m] (0.46)")
    grp.add_argument("--r", type=_positive("--r"), default=None, help="rail radius r [m] (0.3)")


def _slope(name):
    """argparse type of a rail inclination: '1/40', '1:40', '0.025' or '0'."""
    def parse(text):
        t = str(text).strip()
        try:
            if "/" in t or ":" in t:
                a, b = t.replace(":", "/").split("/")
                val = float(a) / float(b)
            else:
                val = float(t)
        except (ValueError, ZeroDivisionError):
            raise argparse.ArgumentTypeError(
                f"{name} must be a slope such as 1/40, 1:20 or 0.025, got {text!r}") from None
        if not (math.isfinite(val) and 0.0 <= val <= 0.2):
            raise argparse.ArgumentTypeError(
                f"{name} must be a slope in [0, 0.2] (1/40 = 0.025), got {text!r}")
        return val
    return parse


def _profile_options(p):
    grp = p.add_argument_group("real profiles (default: S1002 on 60E1 at 1:40, gauge 1.435 m, "
                               "flange back 1.360 m)")
    grp.add_argument("--wheel", default=None, metavar="S1002|FILE",
                     help="wheel profile: S1002, or a SIMPACK .prw / CSV file")
    grp.add_argument("--rail", default=None, metavar="60E1|FILE",
                     help="rail profile: 60E1, or a SIMPACK .prr / CSV file (not inclined, "
                          "unless --inclination 0)")
    grp.add_argument("--inclination", type=_slope("--inclination"), default=None,
                     metavar="SLOPE", help="rail inclination, e.g. 1/40 (default) or 1/20")
    grp.add_argument("--gauge", type=_positive("--gauge"), default=None,
                     help="track gauge 14 mm below the top of the rails [m] (1.435)")
    grp.add_argument("--flange-back", type=_positive("--flange-back"), default=None,
                     help="flange-back spacing [m] (1.360)")
    grp.add_argument("--wheel-radius", type=_positive("--wheel-radius"), default=None,
                     help="rolling radius at the taping line [m] (0.46)")


_PROFILE_KEYS = ("wheel", "rail", "inclination", "gauge", "flange_back", "wheel_radius")
_BICONE_KEYS = ("conicity", "alpha", "alpha_deg", "d0", "R0", "r")


def _profile_spec(args):
    """The profile options as given (None: no profile option)."""
    if all(getattr(args, k, None) is None for k in _PROFILE_KEYS):
        return None
    return {"wheel": args.wheel or "S1002", "rail": args.rail or "60E1",
            "inclination": 1 / 40 if args.inclination is None else args.inclination,
            "gauge": args.gauge or 1.435, "flange_back": args.flange_back or 1.360,
            "R0": args.wheel_radius or 0.46}


def _not_both(args):
    """Bicone geometry options and profile options describe different wheelsets."""
    bic = [k for k in _BICONE_KEYS if getattr(args, k, None) is not None]
    prof = [k for k in _PROFILE_KEYS if getattr(args, k, None) is not None]
    if bic and prof:
        name = lambda k: "--" + k.replace("_", "-")
        raise UsageError(f"give either bicone options ({', '.join(map(name, bic))}) or profile "
                         f"options ({', '.join(map(name, prof))}), not both: they describe "
                         "different wheelsets")


def _profile_wheelsets(args, spec=None):
    """The report's profile wheelsets from the options, or None for the default."""
    from . import Wheelset
    from ._profile_report import resolve_profile
    spec = spec if spec is not None else _profile_spec(args)
    if spec is None:
        return None
    wspec, rspec, inc = str(spec["wheel"]), str(spec["rail"]), spec["inclination"]
    for opt, given, names in (("--wheel", wspec, "S1002"), ("--rail", rspec, "60E1")):
        if given.strip().upper() not in (names, "UIC60") and not os.path.exists(given):
            raise UsageError(f"{opt} {given}: neither a built-in profile ({names}) nor an "
                             "existing file (profile file not found)")
    try:
        wheel = resolve_profile(wspec, "wheel")
        rail = resolve_profile(rspec, "rail")
    except FileNotFoundError as exc:
        raise UsageError(f"profile file not found: {exc.filename}") from None
    except (ValueError, OSError) as exc:
        raise UsageError(f"cannot read the profile: {exc}") from None
    try:
        ws = Wheelset.from_profiles(wheel, rail, inclination=inc, gauge=spec["gauge"],
                                    flange_back=spec["flange_back"], R0=spec["R0"])
    except (ValueError, TypeError) as exc:
        raise UsageError(f"cannot place the profiles: {exc}") from None
    label = f"{os.path.basename(str(wspec))} / {os.path.basename(str(rspec))}" + \
        (f" 1:{1 / inc:.0f}" if inc > 0 else " (inclined in the file)")
    return [(label, ws)]


def _geometries(args):
    """The list of Wheelset objects the options describe, or None if none was given."""
    from . import Wheelset
    d0 = 0.75 if args.d0 is None else args.d0
    R0 = 0.46 if args.R0 is None else args.R0
    r = 0.3 if args.r is None else args.r
    if args.conicity is not None:
        vals = np.atleast_1d(args.conicity)
        alphas, what = [math.atan(h) for h in vals], [f"--conicity {h:g}" for h in vals]
    elif args.alpha is not None:
        vals = np.atleast_1d(args.alpha)
        alphas, what = list(vals), [f"--alpha {a:g}" for a in vals]
    elif args.alpha_deg is not None:
        vals = np.atleast_1d(args.alpha_deg)
        alphas, what = [math.radians(a) for a in vals], [f"--alpha-deg {a:g}" for a in vals]
    elif args.d0 is None and args.R0 is None and args.r is None:
        return None
    else:
        from . import DEFAULT_CONICITIES
        alphas = [math.atan(h) for h in DEFAULT_CONICITIES]
        what = [f"conicity {h:g}" for h in DEFAULT_CONICITIES]
    out = []
    for a, w in zip(alphas, what):
        try:
            out.append(Wheelset(float(a), d0, R0, r))
        except (ValueError, TypeError) as exc:
            raise UsageError(f"geometry outside the model's domain ({w}, d0={d0:g}, R0={R0:g}, "
                             f"r={r:g}): {exc}") from None
    return out


def _build_parser():
    p = _Parser(prog="python -m wheelset",
                description="Exact kinematic oscillation of a conical railway wheelset "
                            "(Antali, Stepan & Hogan 2015): report, reference trajectories, "
                            "and checks of multibody (MBS) results.")
    sub = p.add_subparsers(dest="command", metavar="{report,reference,compare,fleet}",
                           parser_class=_Parser)

    rp = sub.add_parser("report", help="write report.md with figures (Klingel vs exact, phase "
                                       "portrait, amplitude dependence, corrections)")
    rp.add_argument("--out", "-o", default="wheelset-report", help="output directory "
                    "(default ./wheelset-report; replaced only once the new report is complete)")
    rp.add_argument("--speed", "-v", type=_positive("--speed"), default=DEFAULT_SPEED,
                    help="speed for the frequencies [m/s] (default 30)")
    rp.add_argument("--html", action="store_true", help="also write report.html beside report.md (needs the [html] extra)")
    rp.add_argument("--quiet", "-q", action="store_true", help="no progress messages")
    _geometry_options(rp, many=True)
    _profile_options(rp)

    fp = sub.add_parser("reference", help="write an exact reference trajectory (.csv, .npz, .json)")
    fp.add_argument("--out", "-o", required=True, help="output file: .csv, .npz or .json")
    fp.add_argument("--speed", "-v", type=_positive("--speed"), default=DEFAULT_SPEED,
                    help="forward speed [m/s] (default 30)")
    fp.add_argument("--psi0", type=_real("--psi0"), default=None, help="initial yaw [rad]")
    fp.add_argument("--theta0", type=_real("--theta0"), default=None,
                    help="initial roll theta [rad] (the paper's pitch; bicone only: for "
                         "profiles the contact fixes the roll)")
    fp.add_argument("--y0", type=_real("--y0"), default=None,
                    help="initial lateral position [m] (bicone: sets theta0 from psi0 and y0)")
    fp.add_argument("--y-max", type=_positive("--y-max"), default=3e-3,
                    help="if no initial state is given: start at the lateral extremum of the "
                         "orbit with this amplitude [m] (default 0.003; for profiles measured "
                         "from the equilibrium)")
    dur = fp.add_mutually_exclusive_group()
    dur.add_argument("--periods", type=_positive("--periods"), default=None,
                     help="length in periods (default 10)")
    dur.add_argument("--duration", type=_positive("--duration"), default=None,
                     help="length in seconds")
    fp.add_argument("--samples", type=int, default=None,
                    help="number of samples, 10 to 10000000 (default 200 per period)")
    fp.add_argument("--rtol", type=_positive("--rtol"), default=1e-11, help="integrator rtol")
    _geometry_options(fp)
    _profile_options(fp)

    cp = sub.add_parser("compare", help="compare a time history from another code with the "
                                        "exact solution; exit 1 if a tolerance fails")
    cp.add_argument("file", help="CSV (header t,y,psi[,x,theta]; '# units:' line or y[mm] "
                                 "style names), .npz or .json")
    cp.add_argument("--speed", "-v", type=_positive("--speed"), default=None,
                    help="forward speed [m/s] (needed if the file has no x column)")
    cp.add_argument("--tol-wavelength", type=_positive("--tol-wavelength"), default=None,
                    help="relative wavelength tolerance per cycle (default 0.01)")
    cp.add_argument("--tol-growth", type=_positive("--tol-growth"), default=None,
                    help="amplitude growth/decay per cycle (default 0.002)")
    cp.add_argument("--tol-phase", type=_positive("--tol-phase"), default=None,
                    help="phase drift over the record [deg] (default 10)")
    cp.add_argument("--tol-amplitude", type=_positive("--tol-amplitude"), default=None,
                    help="relative error of yaw/lateral amplitude ratio (default 0.02)")
    cp.add_argument("--skip-cycles", default="auto",
                    help="cycles to skip at the start (start transient): a number or 'auto'")
    cp.add_argument("--max-bytes", type=int, default=None, metavar="N",
                    help="largest file read [bytes] (default 1 GiB); only regular files are "
                         "read (no FIFO or device)")
    cp.add_argument("--units", default=None,
                    help="units of the columns, e.g. 'y=mm,psi=deg' (overrides the file)")
    cp.add_argument("--plot", default=None, help="write a PNG of the per-cycle results")
    cp.add_argument("--json", dest="json_out", default=None,
                    help="write the result as JSON to this file")
    _geometry_options(cp)
    _profile_options(cp)

    # fleet: wheelset.fleet owns the options and the command
    from . import fleet
    fleet.add_cli_arguments(sub.add_parser(
        "fleet", help="conicity, contact jumps and dimensions of every wheelset of a fleet "
                      "(pairs of wheel profile files) into a .csv/.parquet table"))
    return p


def _atomic_write(path, write):
    """:func:`wheelset._atomic.write_file`, with its errors as one-line usage errors."""
    from ._atomic import write_file
    try:
        return write_file(path, write)
    except OSError as exc:
        raise UsageError(f"cannot write {os.path.abspath(path)}: {exc.strerror or exc}") from None


# ------------------------------------------------------------------- report
def _cmd_report(args):
    from . import report
    geoms = _geometries(args)
    pws = _profile_wheelsets(args)
    progress = None if args.quiet else report._default_progress
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise UsageError("the report needs matplotlib: pip install 'wheelset[plot]'") from None
    if args.html:
        try:
            import markdown  # noqa: F401
        except ImportError:
            raise UsageError("--html needs markdown: pip install 'wheelset[html]'") from None
    out = os.path.abspath(args.out)
    if os.path.exists(out) and not os.path.isdir(out):
        raise UsageError(f"--out {out} exists and is not a directory")
    parent = os.path.dirname(out)
    if not os.path.isdir(parent):
        raise UsageError(f"--out {out}: the parent directory {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise UsageError(f"--out {out}: the directory {parent} is not writable")
    try:
        path = report.build_report(out, geoms, args.speed, html_report=args.html,
                                   progress=progress, profile_wheelsets=pws)
    except OSError as exc:
        raise UsageError(f"cannot write the report to {out}: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise UsageError(f"cannot compute the report for this geometry: {exc}") from None
    print(path)
    return 0


# ---------------------------------------------------------------- reference
def _cmd_reference(args):
    from . import mbs as cmp
    _not_both(args)
    spec = _profile_spec(args)
    if spec is not None:
        if args.theta0 is not None:
            raise UsageError("--theta0 is for the bicone: a profile wheelset's state is "
                             "(y, psi), its roll is solved by the contact (give --y0, --psi0)")
        g = _profile_wheelsets(args, spec)[0][1]
    else:
        geoms = _geometries(args)
        g = geoms[0] if geoms else None
    if g is None:
        from . import standard_gauge
        g = standard_gauge(0.2)
    ext = os.path.splitext(args.out)[1].lower()
    if ext not in (".csv", ".npz", ".json"):
        raise UsageError(f"--out {args.out}: the extension must be .csv, .npz or .json")
    if args.samples is not None and not 10 <= args.samples <= cmp.MAX_SAMPLES:
        raise UsageError(f"--samples must be between 10 and {cmp.MAX_SAMPLES}, "
                         f"got {args.samples}")
    try:
        if spec is not None:
            from ._reference import profile_reference_trajectory
            data, meta = profile_reference_trajectory(
                g, v=args.speed, psi0=args.psi0, y0=args.y0, y_max=args.y_max,
                periods=args.periods, duration=args.duration, samples=args.samples,
                rtol=args.rtol, spec=spec)
        else:
            data, meta = cmp.reference_trajectory(
                g, v=args.speed, psi0=args.psi0, theta0=args.theta0, y0=args.y0,
                y_max=args.y_max, periods=args.periods, duration=args.duration,
                samples=args.samples, rtol=args.rtol)
    except ValueError as exc:
        raise UsageError(f"cannot compute the reference trajectory: {exc}") from None
    _atomic_write(args.out, lambda tmp: cmp.write_table(tmp, data, meta, fmt=ext[1:]))
    print(os.path.abspath(args.out))
    return 0


# ------------------------------------------------------------------ compare
def _cmd_compare(args):
    from . import mbs as cmp
    _not_both(args)
    spec = _profile_spec(args)
    geoms = None if spec is not None else _geometries(args)
    max_bytes = cmp.MAX_BYTES if args.max_bytes is None else args.max_bytes
    if max_bytes <= 0:
        raise UsageError(f"--max-bytes must be a positive number of bytes, got {max_bytes}")
    try:
        table = cmp.read_table(args.file, units=args.units, max_bytes=max_bytes)
    except (OSError, ValueError) as exc:
        raise UsageError(f"cannot read {args.file}: {exc}") from None
    if spec is not None:
        g = _profile_wheelsets(args, spec)[0][1]
    elif geoms is None:
        g = cmp.geometry_from_metadata(table.metadata)
        meta_spec = table.metadata.get("profiles") if isinstance(table.metadata, dict) else None
        if g is None and isinstance(meta_spec, dict):
            try:
                g = _profile_wheelsets(args, dict(
                    wheel=meta_spec["wheel"], rail=meta_spec["rail"],
                    inclination=float(meta_spec["inclination"]),
                    gauge=float(meta_spec["gauge"]), flange_back=float(meta_spec["flange_back"]),
                    R0=float(meta_spec["R0"])))[0][1]
            except (KeyError, TypeError, ValueError):
                raise UsageError("the file's 'profiles' metadata is incomplete: give the "
                                 "profile options (--wheel, --rail, --inclination)") from None
        if g is None:
            raise UsageError("no geometry: give --conicity (or --alpha) and --d0, --R0, --r, "
                             "or --wheel/--rail/--inclination for real profiles (the file has "
                             "no wheelset geometry metadata)")
    else:
        g = geoms[0]
    skip = args.skip_cycles
    if skip != "auto":
        try:
            skip = int(skip)
            if skip < 0:
                raise ValueError
        except ValueError:
            raise UsageError(f"--skip-cycles must be 'auto' or an integer >= 0, got {skip!r}") \
                from None
    tol = {k: getattr(args, f"tol_{k}") for k in ("wavelength", "growth", "phase", "amplitude")}
    tol = {k: v for k, v in tol.items() if v is not None}
    try:
        res = cmp.compare(table, g, v=args.speed, skip_cycles=skip, **{f"tol_{k}": v
                                                                        for k, v in tol.items()})
    except ValueError as exc:
        raise UsageError(f"cannot compare {args.file}: {exc}") from None
    if args.json_out:
        _atomic_write(args.json_out, lambda tmp: _dump_json(tmp, res.to_dict()))
    if args.plot:
        try:
            import matplotlib
        except ImportError:
            raise UsageError("--plot needs matplotlib: pip install 'wheelset[plot]'") from None
        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot as plt
        from . import plot

        def save(tmp):
            axes = plot.plot_comparison(res)
            axes[0].figure.savefig(tmp, dpi=110, format="png")
            plt.close(axes[0].figure)
        _atomic_write(args.plot, save)
    print(res.summary())
    return 0 if res.passed else 1


def _cmd_fleet(args):
    from . import fleet
    try:
        return fleet.run_cli(args)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _dump_json(path, obj):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1)


def main(argv=None):
    """Run the command line; return the exit code (0 ok, 1 tolerance failed, 2 bad input)."""
    parser = _build_parser()
    args = None
    try:
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:   # --help
            return int(exc.code or 0)
        if args.command is None:
            parser.print_help(sys.stderr)
            return 2
        return {"report": _cmd_report, "reference": _cmd_reference,
                "compare": _cmd_compare, "fleet": _cmd_fleet}[args.command](args)
    except UsageError as exc:
        msg = str(exc).replace("\n", " ")
        if not msg.startswith("python -m wheelset"):
            cmd = getattr(args, "command", None)
            msg = f"python -m wheelset{' ' + cmd if cmd else ''}: error: {msg}"
        print(msg, file=sys.stderr)
        return 2
    except MemoryError:
        cmd = getattr(args, "command", None)
        print(f"python -m wheelset{' ' + cmd if cmd else ''}: error: out of memory (a smaller "
              f"input or fewer samples?)", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("python -m wheelset: interrupted", file=sys.stderr)
        return 130
