"""Every engine call of the report, in one place.

Holds: the random disturbance of the Monte Carlo studies (:class:`DisturbanceModel`),
step responses of a closed loop and Monte Carlo summaries. The rest of the report calls
the engine only through these functions, so a change of the simulate API is made here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ...closedloop import ClosedLoop
from ...lti import StateSpace
from ...simulate import SummaryResult, TimeResponse, WhiteNoise, simulate_summary, step_response, time_grid

__all__ = ["DisturbanceModel", "steps", "monte_carlo"]


@dataclass(frozen=True)
class DisturbanceModel:
    """The random disturbance of the energy studies.

    Gaussian white noise of standard deviation ``std`` (in the model's deflection units)
    on every disturbance channel, each value held for ``hold`` seconds, integrated for
    ``t_end`` seconds at step ``dt`` (RK4); references zero. The cumulative energy is kept
    every ``every`` steps.
    """

    std: float = 1.0
    hold: float = 0.01
    t_end: float = 10.0
    dt: float = 1e-3
    every: int = 100

    def describe(self) -> str:
        """One sentence for the report."""
        return (f"zero-mean Gaussian white noise of standard deviation {self.std:g} on every disturbance channel, "
                f"independent, each value held {self.hold * 1e3:g} ms, added where the loop's disturbances enter; "
                f"references zero; {self.t_end:g} s at dt = {self.dt * 1e3:g} ms (RK4)")

    def noise(self, channels: Sequence[str]) -> WhiteNoise:
        """The engine's noise on ``channels``.

        Parameters
        ----------
        channels : sequence of str
            Disturbance inputs of the loop.
        """
        return WhiteNoise({c: self.std for c in channels}, hold=self.hold)


def steps(system: ClosedLoop | StateSpace, inputs: Sequence[str], t_end: float, dt: float) -> TimeResponse:
    """Unit-step responses of a loop's deflections, controller outputs and forces, or of every output of a plant.

    Parameters
    ----------
    system : ClosedLoop or StateSpace
        The loop, or an open-loop plant.
    inputs : sequence of str
        Inputs stepped one at a time.
    t_end, dt : float
        Horizon and step (s).

    Returns
    -------
    TimeResponse
        ``outputs[out, inp]`` is the response of ``out`` to a unit step on ``inp``.
    """
    outs = None
    if isinstance(system, ClosedLoop):
        outs = [o for o in system.system.outputs if o[:2] in ("y[", "u[", "f[")]
    return step_response(system, time_grid(t_end, dt)[1], input_indices=list(inputs), output_indices=outs)


def monte_carlo(cl: ClosedLoop, dm: DisturbanceModel, runs: int, seed: int, energy: Sequence[str],
                stats: Sequence[str] | None = None, trace: bool = True,
                groups: Mapping[str, Sequence[str]] | None = None) -> SummaryResult:
    """Runs of ``cl`` under the random disturbance, keeping energies, RMS and peaks.

    Parameters
    ----------
    cl : ClosedLoop
        The loop.
    dm : DisturbanceModel
        The disturbance.
    runs, seed : int
        Number of runs and noise seed (the same seed gives every design the same noise).
    energy : sequence of str
        Outputs whose squares are integrated.
    stats : sequence of str, optional
        Outputs whose RMS and peak are kept (default: the energy outputs).
    trace : bool, optional
        Keep the cumulative energy every ``dm.every`` steps.
    groups : mapping of str to sequence of str, optional
        Further energies of other outputs from the same runs (``result.group(name)``).
    """
    return simulate_summary(cl, t_end=dm.t_end, dt=dm.dt, runs=runs, noise=dm.noise(cl.delta_labels), seed=seed,
                            energy=list(energy), stats=None if stats is None else list(stats),
                            energy_interval=dm.every * dm.dt if trace else None,
                            energy_groups=None if groups is None else {k: list(v) for k, v in groups.items()})
