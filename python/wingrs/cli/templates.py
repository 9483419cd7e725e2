"""The commented templates of ``wingrs init --beam`` and ``wingrs init --modal``.

Holds: :func:`beam_template` (the Goland wing as a ``[beam]`` file with a ``[flutter]`` table) and
:func:`modal_template` (a modal model of the same wing, its forces tabulated from the exact
Theodorsen function in a CSV file beside it).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["beam_template", "modal_template", "TEMPLATE_K"]

#: Reduced frequencies of the modal template's table (an MKAERO1-like list, dense where flutter is).
TEMPLATE_K = (0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.7, 0.8, 1.0, 1.5, 2.0, 3.0,
              4.0, 6.0)

_FLUTTER = """
# The p-k analysis of `wingrs analyze` (NASTRAN SOL 145 style), optional:
[flutter]
velocities = {start = 60.0, stop = 200.0, count = 29}   # or a list [60.0, 70.0, ...]
airspeed = "equivalent"     # the velocities are equivalent airspeeds ("true": true airspeeds)
altitudes = [0.0, 3000.0]   # m, standard atmosphere (or densities = [1.225] in kg/m^3)
# machs = [0.0]             # Mach numbers of the aerodynamics; or matched = true (Mach = V / a)
g = 0.02                    # structural damping, one value or one per generalised coordinate
damping = "viscous"         # NASTRAN KDAMP = 1; "structural" for K (1 + i g)
dive_speed = 110.0          # V_D (EAS, m/s): the CS/FAR 25.629 verdict, flutter-free up to 1.15 V_D
"""

_BEAM = """\
# wingrs beam wing model file (TOML). Edit the numbers, then run:  wingrs analyze --model <this file>
#
# A cantilevered beam wing (clamped at y = 0) built from its spanwise properties: assumed modes
# (clamped-free bending and torsion modes, Rayleigh-Ritz) and strip theory (Theodorsen's loads per
# strip). Units are SI. Any property may be a list of values at `stations` (linear between them).
# The wing model is the state-space form at `density`; the p-k analysis of the [flutter] table uses
# the exact Theodorsen function. This template is the Goland wing (Goland 1945: flutter 137.2 m/s
# at 70.7 rad/s; with these modes 136.95 m/s at 70.02 rad/s).
version = 1
name = "my beam wing"
notes = "the Goland wing's properties (M. Goland, J. Appl. Mech. 12, 1945)"
speed_range = [0.0, 250.0]   # m/s: flutter and divergence searches end at the top

[beam]
span = 6.096                 # semi-span L (m)
chord = 1.8288               # m
elastic_axis = 0.33          # fraction of the chord aft of the leading edge
mass_centre = 0.43           # fraction of the chord aft of the leading edge
mass = 35.71                 # kg/m
inertia = 8.64               # pitch inertia about the elastic axis (kg m, per unit span)
EI = 9.77e6                  # bending stiffness (N m^2)
GJ = 0.987e6                 # torsional stiffness (N m^2)
# stations = [0.0, 3.048, 6.096]   # m, from the root to the tip, for tabulated properties
modes = [2, 2]               # bending and torsion modes; the flutter speed changes by 1e-5 from 2 + 2 to 8 + 8
density = 1.225              # kg/m^3, of the state-space wing model
aero = "theodorsen-jones"    # "steady", "quasi-steady", "theodorsen-jones" or "theodorsen-rfa" (with lags = N)

# Trailing-edge flaps (optional): the model's control surfaces, deflection in rad, trailing edge down
[[beam.flaps]]
name = "aileron"
start = 4.5                  # m of span
end = 6.096
hinge = 0.8                  # fraction of the chord aft of the leading edge
"""

_MODAL = """\
# wingrs modal model file (TOML). Edit it, then run:  wingrs analyze --model <this file>
#
# Generalised mass, damping and stiffness with generalised aerodynamic forces per unit dynamic
# pressure Q(ik, Mach), k = omega b / V, as a finite-element and doublet-lattice code gives them
# (NASTRAN SOL 145: MHH, BHH, KHH, QHH). The forces are a CSV table beside this file, one row per
# entry: mach,k,row,col,real,imag (row and col from 1; leave out mach for one Mach-independent
# table); or NASTRAN OP4 matrices: op4 = "model.op4", mass = "MHH", stiffness = "KHH",
# gaf = "QHHL" (m rows, the m columns of each (Mach, k) pair one after another, Mach-major) with
# k = [...] and machs = [...] listed here. The wing model is an RFA fit of the table (density,
# lags, fit, fit_mach). This template is the Goland wing (2 bending + 2 torsion assumed modes),
# its forces tabulated from the exact Theodorsen function at 21 reduced frequencies.
"""


def beam_template() -> str:
    """The ``[beam]`` template's TOML text (the Goland wing, which loads back as a model)."""
    return _BEAM + _FLUTTER


def modal_template(path: Path) -> tuple[str, Path]:
    """The ``[modal]`` template's TOML text and the CSV force table it names (written beside ``path``).

    Parameters
    ----------
    path : Path
        The TOML file to be written; the table goes to ``<stem>.gaf.csv`` in its folder.
    """
    import numpy as np

    from ..modal import GafTable, ModalModel, write_modal
    from ..models import goland_beam

    bw = goland_beam((2, 2))
    k = np.array(TEMPLATE_K)
    M, _, K = bw.structure()
    mm = ModalModel(M, K, GafTable(k, bw.forces(k)), reference_length=bw.reference_length, name="my modal wing",
                    dofs=bw.dofs, units={"speed": "m/s", "length": "m", "time": "s"},
                    notes="the Goland wing's assumed modes, forces from the exact Theodorsen function (strip theory)")
    write_modal(mm, path, fit={"density": 1.225, "lags": 2, "fit": "roger"})
    text = path.read_text(encoding="utf-8")
    text = text.replace("[modal]\n", "[modal]\n# b of k = omega b / V; the matrices; the CSV force table beside "
                        "this file\n")
    text = text.replace("density = ", "# the wing model: an RFA fit of the table (Roger's form; "
                        "\"minimum-state\" for Karpel's)\ndensity = ")
    head = _MODAL + "version = 1\nspeed_range = [0.0, 250.0]\n"
    return head + text + _FLUTTER, path.with_name(path.stem + ".gaf.csv")
