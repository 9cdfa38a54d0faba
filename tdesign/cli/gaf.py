"""``tdesign gaf``: generalized aerodynamic forces on the modes, quasi-steady or Q(k)."""

from __future__ import annotations

import argparse
import json
import math

from .options import EXIT_OK, unsteady_values


def _matrix_text(name: str, matrix, labels) -> list[str]:
    import numpy as np

    rows = [f"  {name}"]
    matrix = np.atleast_2d(matrix)
    for label, row in zip(labels, matrix):
        rows.append(f"    {label:<34s}" + " ".join(f"{v: .4e}" for v in row))
    return rows


def command_gaf(args: argparse.Namespace) -> int:
    """``tdesign gaf``: the generalized aerodynamic forces on the modes."""
    from ..aero.flight import FlightCondition  # lazy: start-up
    from ..coupling.generalized import GeneralizedForces, linearisation_base  # lazy: start-up
    from ..structure.assembly import assemble  # lazy: start-up
    from ..structure.modes import modal_analysis  # lazy: start-up
    from ..io.model_file import load_model  # lazy: start-up

    loaded = load_model(args.model, args.refine)
    model = loaded.aeroelastic().with_setting(math.radians(args.phi_st_deg))
    condition = FlightCondition(1.0, 1.0, math.radians(args.alpha_deg),
                                math.radians(args.beta_deg),
                                {name: math.radians(v) for name, v in args.deflection},
                                args.mach)
    assembly = assemble(model.structure)
    modes = modal_analysis(assembly, args.modes)
    modes.check_restrained()
    # on the modes directly: the exact linearisation differentiates per column
    base = linearisation_base(model, condition, args.linearization, assembly)
    cq, cqdot = base.linearise(modes.shapes)
    generalized = GeneralizedForces(C0=base.steady_force(modes.shapes), Cq=cq, Cqdot=cqdot,
                                    linearization=args.linearization,
                                    condition=base.condition)
    labels = [f"{i + 1} {label.symmetry[:4]} {label.description}"
              for i, label in enumerate(modes.labels)]
    if args.aerodynamics == "unsteady":
        return _unsteady_gaf(args, loaded, model, condition, assembly, modes, base, labels)
    if args.json:
        print(json.dumps({
            "alpha_deg": args.alpha_deg, "beta_deg": args.beta_deg,
            "phi_st_deg": args.phi_st_deg, "linearization": args.linearization,
            "scaling": "C0, Cq at rho U^2 = 1; Cqdot at rho U = 1",
            "modes": [{"mode": i + 1, "frequency_hz": float(f), "symmetry": label.symmetry,
                       "description": label.description}
                      for i, (f, label) in enumerate(zip(modes.frequencies_hz, modes.labels))],
            "C0": generalized.C0.tolist(), "Cq": generalized.Cq.tolist(),
            "Cqdot": generalized.Cqdot.tolist()}, indent=2))
        return EXIT_OK
    print(f"{loaded.spec.name}: generalized aerodynamic forces, {args.linearization} "
          f"linearisation, alpha = {args.alpha_deg:g} deg, beta = {args.beta_deg:g} deg, "
          f"phi_st = {args.phi_st_deg:g} deg; per unit rho U^2 (C0, Cq) and rho U (Cqdot)")
    lines = _matrix_text("C0", generalized.C0[:, None], labels)
    lines += _matrix_text("Cq", generalized.Cq, labels)
    lines += _matrix_text("Cqdot", generalized.Cqdot, labels)
    print("\n".join(lines))
    return EXIT_OK


def _unsteady_gaf(args, loaded, model, condition, assembly, modes, base, labels) -> int:
    """``gaf --aerodynamics unsteady``: the Q(k) table on the modes and its RFA fit."""
    from ..aeroelastic.rational import roger_fit  # lazy: start-up
    from ..aeroelastic.unsteady_settings import UnsteadySettings  # lazy: start-up
    from ..coupling.unsteady import unsteady_forces  # lazy: start-up

    table = UnsteadySettings(**unsteady_values(args))
    half_chord = 0.5 * model.geometry.reference.chord
    reduced = table.reduced_frequencies()
    forces = unsteady_forces(model, condition, args.linearization, assembly, modes.shapes,
                             reduced / half_chord, table.mach,
                             base=None if args.linearization == "classical" else base)
    fit = roger_fit(forces.wavenumbers, forces.matrices, table.rfa_lags)
    if args.json:
        print(json.dumps({
            "alpha_deg": args.alpha_deg, "beta_deg": args.beta_deg,
            "phi_st_deg": args.phi_st_deg, "linearization": args.linearization,
            "aerodynamics": "unsteady", "mach": table.mach, "half_chord_m": half_chord,
            "scaling": "Q(k) at rho U^2 = 1; k = omega b / U",
            "reduced_frequencies": reduced.tolist(),
            "Q_real": forces.matrices.real.tolist(), "Q_imag": forces.matrices.imag.tolist(),
            "rfa_lags": table.rfa_lags, "rfa_betas_per_m": fit.betas.tolist(),
            "rfa_fit_error": fit.fit_error}, indent=2))
        return EXIT_OK
    print(f"{loaded.spec.name}: unsteady generalized forces Q(k) (doublet lattice"
          f"{'' if args.linearization == 'classical' else ' plus the load terms'}), "
          f"{args.linearization} linearisation, alpha = {args.alpha_deg:g} deg, phi_st = "
          f"{args.phi_st_deg:g} deg, Mach {table.mach:g}; per unit rho U^2, k = omega b / U "
          f"with b = {half_chord:g} m")
    lines = []
    for k, matrix in zip(reduced, forces.matrices):
        lines += _matrix_text(f"Re Q(k = {k:.4g})", matrix.real, labels)
        lines += _matrix_text(f"Im Q(k = {k:.4g})", matrix.imag, labels)
    print("\n".join(lines))
    print(f"Roger's approximation, {table.rfa_lags} lags: fit error "
          f"{100 * fit.fit_error:.3g} %")
    return EXIT_OK
