"""The ``tdesign`` command.

Exit codes: 0 success; 2 bad input (one line on stderr naming the file and field); 3 an
analysis could not be carried out.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from .. import __version__
from ..errors import InputError, TdesignError
from ..threads import one_blas_thread
from .gaf import command_gaf
from .options import (EXIT_ANALYSIS, EXIT_INPUT, EXIT_OK, Parser, angle, count, deflection,
                      mach_option, positive, ranged, refine_option, unsteady_options,
                      unsteady_values,
                      writable_file, writable_folder)

LINEARIZATION_CHOICES = ("full", "classical", "corrected", "exact")


def _cmd_aero(args: argparse.Namespace) -> int:
    from ..aero.analysis import strip_loads  # lazy: start-up
    from ..aero.flight import condition_from_degrees  # lazy: start-up
    from ..analyses.aero import analyse  # lazy: start-up
    from ..io.model_file import load_model  # lazy: start-up

    strips = writable_file(args.strips, "--strips")
    model = load_model(args.model, args.refine)
    condition = condition_from_degrees(args.alpha_deg, args.beta_deg, dict(args.deflection),
                                       args.speed, args.density, args.mach)
    state, loads = analyse(model, condition)
    if strips:
        strip_loads(state).to_csv(strips, index=False)
    result = loads.to_dict()
    if args.json:
        print(json.dumps(result, indent=2))
        return EXIT_OK
    print(f"{model.spec.name}: {loads.n_panels} panels, U = {condition.speed:g} m/s, "
          f"rho = {condition.density:g} kg/m^3, alpha = {args.alpha_deg:g} deg, "
          f"beta = {args.beta_deg:g} deg")
    for key in ("CL", "CY", "CD_induced_nearfield", "CD_induced_trefftz", "Cl_roll",
                "Cm_pitch", "Cn_yaw"):
        print(f"  {key:<22s} {result[key]: .6f}")
    fx, fy, fz = result["force_N"]
    mx, my, mz = result["moment_Nm"]
    print(f"  force  [N]   {fx: .4f} {fy: .4f} {fz: .4f}")
    print(f"  moment [N m] {mx: .4f} {my: .4f} {mz: .4f}")
    return EXIT_OK


def _cmd_modes(args: argparse.Namespace) -> int:
    from ..analyses.modes import analyse  # lazy: start-up
    from ..io.model_file import load_model  # lazy: start-up

    model = load_model(args.model)
    try:
        result, breakdown = analyse(model.aeroelastic(), args.count)
    except InputError as error:
        raise error.located(file=args.model) from None
    table = result.to_dataframe()
    total = float(breakdown.total_kg.sum())
    mechanisms = [f"mode {i + 1}: {result.labels[i].description} (zero frequency)"
                  for i in result.mechanisms]
    if args.json:
        print(json.dumps({
            "modes": [{"mode": int(r.mode), "frequency_hz": float(r.frequency_hz),
                       "symmetry": r.symmetry, "description": r.description, "unit": r.unit,
                       "motion": r.motion} for r in table.itertuples()],
            "total_mass_kg": total, "mass_breakdown": breakdown.to_dict(orient="records"),
            "mechanisms": mechanisms}, indent=2))
        return EXIT_OK
    print(f"{model.spec.name}: {len(table)} modes, total mass {total:.3f} kg")
    print(f"  {'mode':>4} {'f [Hz]':>10}  {'symmetry':<13} description")
    for row in table.itertuples():
        print(f"  {row.mode:>4} {row.frequency_hz:>10.4f}  {row.symmetry:<13} {row.description}")
    for line in mechanisms:
        print(f"  note: {line}")
    print("  mass [kg]: " + ", ".join(f"{r.unit} {r.total_kg:.3f}"
                                      for r in breakdown.itertuples()))
    return EXIT_OK


def _aeroelastic_inputs(args: argparse.Namespace):
    from ..aero.analysis import check_geometry_clearance  # lazy: start-up
    from ..aero.flight import condition_from_degrees  # lazy: start-up
    from ..io.model_file import load_model  # lazy: start-up

    loaded = load_model(args.model, args.refine)
    condition = condition_from_degrees(args.alpha_deg, args.beta_deg, dict(args.deflection),
                                       getattr(args, "speed", 1.0), args.density, args.mach)
    model = loaded.aeroelastic()
    # the lattice at the asked setting must be clear of itself before anything is written
    check_geometry_clearance(model.with_setting(math.radians(args.phi_st_deg)).geometry)
    return loaded, model, condition


def _cmd_flutter(args: argparse.Namespace) -> int:
    from ..aeroelastic.analysis import FlutterSettings  # lazy: start-up
    from ..analyses.flutter import analyse  # lazy: start-up

    loaded, model, condition = _aeroelastic_inputs(args)
    out = writable_folder(args.out)      # after the inputs are checked, before the analysis
    from ..aeroelastic.unsteady_settings import UnsteadySettings  # lazy: start-up

    settings = FlutterSettings(speed_max=args.speed_max, n_speeds=args.speeds,
                               n_modes=args.modes, damping=args.damping, density=args.density,
                               linearization=args.linearization, deformed=args.deformed,
                               symmetry=args.symmetry, aerodynamics=args.aerodynamics,
                               unsteady=UnsteadySettings(**unsteady_values(args)),
                               full_sweep=args.full_sweep, dense_to=args.dense_to)
    result = analyse(model, condition, math.radians(args.phi_st_deg), settings)
    output = result.to_dict()
    output.update({"alpha_deg": args.alpha_deg, "beta_deg": args.beta_deg,
                   "phi_st_deg": args.phi_st_deg, "vg_table": None, "vg_plot": None})
    if out:
        from ..report.plots import vg_figure  # lazy: start-up

        table_path, plot_path = out / "vg.csv", out / "vg.png"
        result.table.to_csv(table_path, index=False)
        title = (f"{loaded.spec.name}: alpha {args.alpha_deg:g} deg, phi_st "
                 f"{args.phi_st_deg:g} deg, {args.linearization}"
                 f"{', deformed' if args.deformed else ''}")
        vg_figure(result.table, title, result.flutter_speed, result.divergence_speed,
                  result.critical_branch).savefig(plot_path, dpi=110)
        output.update({"vg_table": str(table_path), "vg_plot": str(plot_path)})
    if args.json:
        print(json.dumps(output, indent=2))
        return EXIT_OK
    geometry = "deformed" if args.deformed else "initial"
    print(f"{loaded.spec.name}: alpha = {args.alpha_deg:g} deg, beta = {args.beta_deg:g} deg, "
          f"phi_st = {args.phi_st_deg:g} deg, {args.linearization} linearisation, {geometry} "
          f"geometry, {settings.n_modes} modes, zeta = {settings.damping:g}, "
          f"{args.aerodynamics.replace('_', '-')} aerodynamics")
    print(f"  {result.message}")
    if result.flutter_speed is not None:
        print(f"  flutter speed      {result.flutter_speed:.4f} m/s")
        print(f"  flutter frequency  {result.flutter_frequency_hz:.4f} Hz")
        print(f"  critical branch    {result.critical_mode}")
    divergence = result.divergence_speed
    print("  divergence speed   " + (f"{divergence:.4f} m/s" if divergence is not None
                                     else f"none up to {settings.speed_max:g} m/s"))
    if args.deformed:
        print(f"  static solves      {result.static_solves}")
    if args.aerodynamics == "unsteady":
        extra = result.extra
        if extra.get("reduced_frequency") is not None:
            print(f"  reduced frequency  {extra['reduced_frequency']:.4f} (omega b / U)")
            print(f"  state space (RFA)  {extra['rfa_flutter_speed_mps']:.4f} m/s, "
                  f"{extra['rfa_flutter_frequency_hz']:.4f} Hz")
        print(f"  RFA fit error      {100 * extra['rfa_fit_error']:.3g} % with "
              f"{extra['rfa_lags']} lags")
    for key in ("vg_table", "vg_plot"):
        if output[key]:
            print(f"  wrote {output[key]}")
    return EXIT_OK


def _cmd_static(args: argparse.Namespace) -> int:
    from ..analyses.static import analyse  # lazy: start-up

    loaded, model, condition = _aeroelastic_inputs(args)
    out = writable_folder(args.out)      # after the inputs are checked, before the analysis
    result = analyse(model.with_setting(math.radians(args.phi_st_deg)), condition,
                     args.method, args.modes)
    output = result.to_dict()
    output["phi_st_deg"] = args.phi_st_deg
    output["section_rotations"] = None
    if out:
        path = out / "section_rotations.csv"
        result.section_rotations().to_csv(path, index=False)
        output["section_rotations"] = str(path)
    if args.json:
        print(json.dumps(output, indent=2))
        return EXIT_OK
    print(f"{loaded.spec.name}: static aeroelastic equilibrium ({result.method}) at "
          f"{condition.speed:g} m/s, alpha = {args.alpha_deg:g} deg, phi_st = "
          f"{args.phi_st_deg:g} deg: {result.message}")
    for row in result.tip_displacements().itertuples():
        print(f"  tip of {row.surface:<18s} dx {1e3 * row.dx_m: 8.2f}  dy {1e3 * row.dy_m: 8.2f}"
              f"  dz {1e3 * row.dz_m: 8.2f} mm")
    if result.divergence_speed is not None:
        print(f"  divergence speed estimate {result.divergence_speed:.4g} m/s")
    if output["section_rotations"]:
        print(f"  wrote {output['section_rotations']}")
    return EXIT_OK


def _cmd_validate(args: argparse.Namespace) -> int:
    from ..study.study_file import load_study  # lazy: start-up

    study = load_study(args.study)
    print(f"{args.study}: valid ({study.spec.analysis.kind} study of model "
          f"{study.model.spec.name})")
    return EXIT_OK


def _cmd_run(args: argparse.Namespace) -> int:
    from ..analyses import kind  # lazy: start-up
    from ..report.report import write_report  # lazy: start-up
    from ..study.runner import run_study  # lazy: start-up
    from ..study.study_file import load_study  # lazy: start-up

    study = load_study(args.study)
    out = writable_folder(args.out or str(Path("results") / study.spec.name))
    print(f"{study.spec.name}: {study.spec.analysis.kind} study of {study.model.spec.name} "
          f"-> {out}", flush=True)
    result = run_study(study, out, workers=args.workers, scheduler=args.scheduler,
                       fresh=args.fresh)
    written = write_report(out, tuple(study.spec.outputs.report))
    summary = result.summary
    print(f"  {summary['cases']} cases: {result.computed} computed, {result.reused} reused "
          "from the results store")
    print("  status: " + ", ".join(f"{n} {s}" for s, n in summary["status"].items()))
    if "lowest_flutter_speed_mps" in summary:
        row = result.table.loc[result.table.case == summary["lowest_flutter_case"]].iloc[0]
        print(f"  lowest flutter speed {summary['lowest_flutter_speed_mps']:.3f} m/s "
              f"(case {row.case}: alpha {row.alpha_deg:g} deg, phi_st {row.phi_st_deg:g} deg, "
              f"{row.critical_mode})")
    for line in kind(study.spec.analysis.kind).console_lines(summary, result.table):
        print(f"  {line}")
    for path in (*result.files, *[w for w in written if w.suffix in (".html", ".md")]):
        print(f"  wrote {path}")
    failed = result.table[result.table.status == "error"]
    for row in failed.itertuples():
        print(f"  case {row.case} failed: {row.message}", file=sys.stderr)
    return EXIT_ANALYSIS if len(failed) else EXIT_OK


def _cmd_report(args: argparse.Namespace) -> int:
    from ..report.report import write_report  # lazy: start-up

    out = Path(args.out_dir)
    if not (out / "manifest.json").is_file() or not (out / "results.csv").is_file():
        raise InputError("not a study output folder (no manifest.json / results.csv)",
                         file=str(out))
    for path in write_report(out):
        if path.suffix in (".html", ".md"):
            print(f"wrote {path}")
    return EXIT_OK


_EXAMPLES = """examples:
  tdesign aero studies/models/ttail_aero.yaml --alpha-deg 4 --speed 25 --json
  tdesign modes studies/models/dsm_ttail_calibrated.yaml
  tdesign flutter studies/models/dsm_ttail.yaml --phi-st-deg 6 --deformed --out results/vg
  tdesign run studies/dsm_envelope_quick.yaml
  tdesign report results/dsm_envelope_quick

exit codes: 0 success, 2 bad input (one line naming the file, line and field),
3 an analysis that could not be carried out"""


def build_parser() -> argparse.ArgumentParser:
    # the study schema's defaults, so a command and a study run the same case alike
    from ..io.study_schema import SettingsSpec  # lazy: start-up

    settings = SettingsSpec().model_dump()
    parser = Parser(prog="tdesign", description="T-tail flutter analysis and sizing.",
                    formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EXAMPLES)
    parser.add_argument("--version", action="version", version=f"tdesign {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    aero = commands.add_parser("aero", help="steady vortex-lattice totals of a model")
    aero.add_argument("model", help="model YAML file")
    aero.add_argument("--alpha-deg", type=angle, default=0.0, help="angle of attack (deg)")
    aero.add_argument("--beta-deg", type=angle, default=0.0, help="sideslip angle (deg)")
    aero.add_argument("--speed", type=positive, default=1.0, help="freestream speed (m/s)")
    aero.add_argument("--density", type=positive, default=settings["density_kgpm3"],
                      help="air density (kg/m^3)")
    aero.add_argument("--deflection", type=deflection, action="append", default=[],
                      metavar="NAME=DEG", help="control deflection, repeatable")
    mach_option(aero)
    aero.add_argument("--strips", metavar="CSV", help="write the spanwise loads to CSV")
    aero.add_argument("--json", action="store_true", help="print one JSON object")
    refine_option(aero)
    aero.set_defaults(handler=_cmd_aero)

    modes = commands.add_parser("modes", help="natural modes and mass breakdown of a model")
    modes.add_argument("model", help="model YAML file with a structure part")
    modes.add_argument("--count", type=count, default=12, help="number of modes (default 12)")
    modes.add_argument("--json", action="store_true", help="print one JSON object")
    modes.set_defaults(handler=_cmd_modes)

    gaf = commands.add_parser("gaf", help="generalized aerodynamic forces C0, Cq, Cqdot")
    gaf.add_argument("model", help="model YAML file with a structure part")
    gaf.add_argument("--alpha-deg", type=angle, default=0.0, help="angle of attack (deg)")
    gaf.add_argument("--beta-deg", type=angle, default=0.0, help="sideslip angle (deg)")
    gaf.add_argument("--phi-st-deg", type=angle, default=0.0, help="stabilizer setting (deg)")
    gaf.add_argument("--deflection", type=deflection, action="append", default=[],
                     metavar="NAME=DEG", help="control deflection, repeatable")
    gaf.add_argument("--linearization", choices=LINEARIZATION_CHOICES, default="full",
                     help="the paper's eq. 12 (full, default), the classical small-angle one, "
                     "eq. 12 corrected for the rotation of the steady induced velocity, or "
                     "the exact derivative of the nonlinear steady forces")
    gaf.add_argument("--modes", type=count, default=8, help="number of modes (default 8)")
    unsteady_options(gaf, settings["unsteady"])
    gaf.add_argument("--json", action="store_true", help="print one JSON object")
    refine_option(gaf)
    gaf.set_defaults(handler=command_gaf)

    def aeroelastic_options(command):
        command.add_argument("model", help="model YAML file with a structure part")
        command.add_argument("--alpha-deg", type=angle, default=0.0,
                             help="angle of attack (deg)")
        command.add_argument("--beta-deg", type=angle, default=0.0, help="sideslip angle (deg)")
        command.add_argument("--phi-st-deg", type=angle, default=0.0,
                             help="stabilizer setting angle (deg)")
        command.add_argument("--deflection", type=deflection, action="append", default=[],
                             metavar="NAME=DEG", help="control deflection, repeatable")
        command.add_argument("--density", type=positive, default=settings["density_kgpm3"],
                             help="air density (kg/m^3)")
        command.add_argument("--out", help="folder for tables and figures")
        command.add_argument("--json", action="store_true", help="print one JSON object")
        refine_option(command)

    flutter = commands.add_parser(
        "flutter", help="critical flutter speed (eq. 18-19)",
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=(
            "example (the reference T-tail's antisymmetric flutter on its converged lattice):\n"
            "  tdesign flutter studies/models/dsm_ttail_calibrated.yaml --refine 4 "
            "--modes 32 \\\n      --symmetry antisymmetric --out results/flutter"))
    aeroelastic_options(flutter)
    flutter.add_argument("--deformed", action="store_true",
                         help="linearise about the static equilibrium at every speed")
    flutter.add_argument("--full-sweep", action="store_true",
                         help="with --deformed: the equilibria of the whole speed grid, for the "
                         "V-g table and a divergence above flutter (default: stride where "
                         "damped, stop one grid speed past the first crossing)")
    flutter.add_argument("--dense-to", type=positive, default=None, metavar="V",
                         help="with --deformed: every grid speed's equilibrium below V m/s, "
                         "strided above (a damping margin's V-g table up to V_D)")
    flutter.add_argument("--linearization", choices=LINEARIZATION_CHOICES, default="full",
                         help="full (eq. 12, default), classical, corrected or exact")
    flutter.add_argument("--speed-max", type=positive, default=settings["speed_max_mps"],
                         help="m/s (default %(default)g)")
    flutter.add_argument("--speeds", type=count, default=settings["n_speeds"],
                         help="sweep points (default %(default)d)")
    flutter.add_argument("--modes", type=count, default=settings["n_modes"],
                         help="modes (default %(default)d)")
    flutter.add_argument("--damping", type=ranged(0.0, 1.0, "a damping ratio", False),
                         default=settings["damping"],
                         help="structural damping ratio of every mode (default %(default)g)")
    flutter.add_argument("--symmetry", choices=("all", "antisymmetric", "symmetric"),
                         default="all", help="flutter of the modes of one symmetry about 0xy "
                         "only (symmetric conditions; default all)")
    unsteady_options(flutter, settings["unsteady"])
    flutter.set_defaults(handler=_cmd_flutter)

    static = commands.add_parser("static", help="static aeroelastic equilibrium (eq. 17)")
    aeroelastic_options(static)
    static.add_argument("--speed", type=positive, required=True, help="m/s")
    mach_option(static)
    static.add_argument("--method", choices=("modal", "full"), default="modal",
                        help="modal (default) or all FE DOFs")
    static.add_argument("--modes", type=count, default=settings["n_modes"],
                        help="modes of the modal solution (default %(default)d)")
    static.set_defaults(handler=_cmd_static)

    validate = commands.add_parser("validate", help="check a study file and its model")
    validate.add_argument("study", help="study YAML file")
    validate.set_defaults(handler=_cmd_validate)

    run = commands.add_parser(
        "run", help="run a study", formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n  tdesign run studies/dsm_envelope_quick.yaml\n"
               "  tdesign run studies/dsm_sizing.yaml --workers 2 --out results/sizing\n"
               "  tdesign run studies/dsm_envelope.yaml --scheduler tcp://10.0.0.5:8786")
    run.add_argument("study", help="study YAML file")
    run.add_argument("--out", help="output folder (default results/<study name>)")
    run.add_argument("--workers", type=count, help="local worker processes")
    run.add_argument("--scheduler", help="Dask scheduler address (runs on that cluster)")
    run.add_argument("--fresh", action="store_true",
                     help="discard results of a changed study or model in the output folder")
    run.set_defaults(handler=_cmd_run)

    report = commands.add_parser("report", help="rebuild the report of a study output folder")
    report.add_argument("out_dir", help="output folder of `tdesign run`")
    report.set_defaults(handler=_cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exit_request:   # argparse: --help, --version or a usage error
        return int(exit_request.code or 0)
    try:
        with one_blas_thread():   # as in every study case (tdesign/threads.py says why)
            return args.handler(args)
    except BrokenPipeError:   # output piped into `head` and the like: not an error
        sys.stdout = open(os.devnull, "w")
        return EXIT_OK
    except InputError as error:
        # a model check made during the analysis names the model file the command was given
        if getattr(args, "model", None):
            error = error.located(file=args.model)
        print(f"tdesign: error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except TdesignError as error:
        print(f"tdesign: analysis failed: {error}", file=sys.stderr)
        return EXIT_ANALYSIS
    except OSError as error:       # a file or folder the system refused: the user's to fix
        where = f" {error.filename}" if error.filename else ""
        print(f"tdesign: error:{where}: {error.strerror or error}", file=sys.stderr)
        return EXIT_INPUT
    except MemoryError:
        print("tdesign: analysis failed: not enough memory for this model (fewer panels: "
              "a smaller --refine or panel counts)", file=sys.stderr)
        return EXIT_ANALYSIS
    except Exception as error:     # a bug: one line, the exit code, the way to the traceback
        if os.environ.get("TDESIGN_TRACEBACK"):
            raise
        print(f"tdesign: internal error: {type(error).__name__}: {error} (set "
              "TDESIGN_TRACEBACK=1 for the traceback, and please report it)", file=sys.stderr)
        return EXIT_ANALYSIS

