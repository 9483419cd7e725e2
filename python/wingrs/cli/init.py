"""``wingrs init``: write a commented model-file template that a user edits.

Holds: the template text and the subcommand (``--beam``: a spanwise beam wing, ``--modal``: a modal
model with a force table; :mod:`wingrs.cli.templates`).
"""

from __future__ import annotations

import argparse

HEADER = """\
wingrs wing model file (TOML). Edit the numbers, then run:  wingrs analyze --model <this file>

The model is  [A0 s^2 + (A1 + v B) s + (A2 + v^2 C)] q = f  with m degrees of freedom q
(1 <= m <= 16), m force inputs f and the air speed v. Every matrix is m x m, written as a
list of rows. Write 0 for a term that is absent; B and C may be left out (zero).
Aliases: mass = A0, damping = A1, stiffness = A2, aero_damping = B, aero_stiffness = C.
Optional fields: name, notes, dofs, inputs, outputs (m names each), design_speed,
speed_range = [low, high] (flutter and divergence searches end at high), [units].
Unsteady aerodynamics (optional): reference_length = b (a top-level field, before the tables)
and one [[lags]] table per lag term v^2 D s / (s + beta v / b), with beta = ... (> 0) and
D = [[...]] (m x m), or E (m x r) and F (r x m) with D = E F.
Gust input (optional; `wingrs report` compares Dryden and von Karman turbulence with it): a
[gust] table with force = [...] (m entries: the gust loads are f = v force Psi(s b / v) w_g,
force per unit gust angle of attack w_g / v per v^2), sigma_w (gust intensity, speed unit),
L_w (scale length, length unit), kussner = true (Psi = Kussner's approximation, needs
reference_length) or false (Psi = 1), form = "MIL-HDBK-1797" (L = 2 L_w) or "MIL-F-8785C"
(L = L_w), and optionally speeds = [...] (> 0) to compare at.

This template is Hodges & Pierce's typical section (Introduction to Structural Dynamics
and Aeroelasticity, 2nd ed., chapter 5) with steady aerodynamics in nondimensional form:
it flutters at v = U/(b omega_theta) = 1.843 and diverges at v = 2.828. Its gust force is
the section's lift 2 pi rho U b w_g at the quarter chord (wingrs.models.section_gust_force);
sigma_w = 0.02 and L_w = 250 are example values (about 1 m/s and 250 m for a semichord
b = 1 m and omega_theta = 50 rad/s): edit them. Undamped and with steady aerodynamics the
section's poles lie on the imaginary axis below flutter, so it has no stationary gust response
until damping (A1, B) or unsteady aerodynamics (lags) are added."""

#: The template's example turbulence (nondimensional: speed b omega_theta, length b).
EXAMPLE_TURBULENCE = {"sigma_w": 0.02, "L_w": 250.0}


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    p = sub.add_parser("init", help="write a commented wing-model template (TOML)")
    p.add_argument("path", metavar="FILE", help="the file to write (must end in .toml)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    kind = p.add_mutually_exclusive_group()
    kind.add_argument("--beam", action="store_true",
                      help="a beam wing from spanwise properties (the Goland wing) instead of matrices")
    kind.add_argument("--modal", action="store_true",
                      help="a modal model with a table of generalised aerodynamic forces (FILE and FILE's "
                           "<stem>.gaf.csv)")
    p.set_defaults(func=run)


def template() -> str:
    """The template's TOML text (a typical section that loads back as a model)."""
    from ..modelfile import to_toml
    from ..models import HODGES_PIERCE_EXAMPLE, typical_section

    data = typical_section(**HODGES_PIERCE_EXAMPLE, gust=EXAMPLE_TURBULENCE).to_dict()
    data["matrices"] = {k: [[float(f"{x:.12g}") for x in row] for row in v] for k, v in data["matrices"].items()}
    data.update(name="my wing", design_speed=1.0, speed_range=[0.0, 5.0])
    return to_toml(data, header=HEADER)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..errors import InputError
    from ..loader import load_model

    path = Path(args.path)
    if path.suffix.lower() != ".toml":
        raise InputError(f"{path}: `wingrs init` writes a TOML model file; the name must end in .toml")
    if path.is_dir():
        raise InputError(f"{path}: is a directory")
    if not path.parent.is_dir():
        raise InputError(f"{path}: the directory {path.parent} does not exist")
    table = path.with_name(path.stem + ".gaf.csv") if getattr(args, "modal", False) else None
    for target in (path, table):
        if target is not None and target.exists() and not args.force:
            raise InputError(f"{target}: exists; use --force to overwrite it")
    try:
        if getattr(args, "beam", False):
            from .templates import beam_template

            path.write_text(beam_template(), encoding="utf-8")
        elif table is not None:
            from .templates import modal_template

            text, _ = modal_template(path)
            path.write_text(text, encoding="utf-8")
        else:
            path.write_text(template(), encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot be written ({exc.strerror or exc})") from None
    loaded = load_model(path)
    model = loaded.wing
    assert model is not None
    also = f" and {table}" if table is not None else ""
    what = {"beam": "a beam-wing", "modal": "a modal-model", "matrices": "a"}[loaded.kind]
    print(f"wrote {path}{also}: {what} {model.size}-DOF template; edit it, then run: wingrs analyze --model {path}")
    return 0
