"""Scale-out of a sweep: the same sweep on this process, on a Dask cluster of 1 worker and of N workers.

Three contenders run the same sweep (same designs, speeds, runs, seed, so the same table, which
is checked exactly): ``local`` (this process, the engine on all cores), ``dask x1`` (a
``LocalCluster`` of one worker process with one thread) and ``dask xN`` (N worker processes with
one thread each; every task runs the engine on one thread). The clusters are started before the
timing; the contenders alternate within every repeat (their order rotating), and the ratios are
taken within a repeat, so load that comes and goes on the machine shifts all of them together.
Reported: every time, the throughput in runs per second, the median ratio and its spread (min,
max) of ``dask xN`` over ``dask x1`` (the scale-out, ideally N) and over ``local`` (the cost of
distributing, ideally 1 on the same cores), with the machine's core count and load average. Each
contender's time is also logged (``wingrs.sweep``, INFO) as it comes.

Holds: :class:`ScaleoutResult`, :func:`scaleout`.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .._validation import as_int, check_kwargs
from ..errors import InputError
from . import sweep
from ._progress import log

__all__ = ["ScaleoutResult", "scaleout"]


@dataclass
class ScaleoutResult:
    """Times of the contenders of :func:`scaleout`, one list per contender (one entry per repeat).

    Attributes
    ----------
    runs : int
        Runs in the whole sweep (all cells).
    workers : int
        Worker processes of the larger cluster.
    seconds : dict of str to list of float
        Wall time of each contender in each repeat.
    cpu_seconds : dict of str to list of float
        CPU time the contender's processes used in each repeat (this process, plus the
        workers for Dask), so ``cpu / wall`` is the number of cores it actually got.
    info : dict
        The sweep settings, the machine (cores, load average before and after).
    """

    runs: int
    workers: int
    seconds: dict[str, list[float]] = field(default_factory=dict)
    cpu_seconds: dict[str, list[float]] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)

    def throughput(self, contender: str) -> float:
        """Median runs per second of a contender.

        Parameters
        ----------
        contender : str
            ``"local"``, ``"dask x1"`` or ``"dask xN"``.
        """
        return self.runs / statistics.median(self.seconds[contender])

    def ratios(self, faster: str, slower: str) -> list[float]:
        """Per-repeat throughput ratio of ``faster`` over ``slower`` (``slower``'s time / ``faster``'s).

        Parameters
        ----------
        faster, slower : str
            Contender names.
        """
        return [s / f for f, s in zip(self.seconds[faster], self.seconds[slower], strict=True)]

    def cores(self, contender: str) -> float:
        """Median number of cores a contender got (its CPU time over its wall time).

        Parameters
        ----------
        contender : str
            Contender name.
        """
        return statistics.median(c / w for c, w in zip(self.cpu_seconds[contender], self.seconds[contender],
                                                       strict=True))

    def summary(self) -> dict[str, float]:
        """Median and spread of the two ratios, the throughputs and the cores each contender got."""
        big = f"dask x{self.workers}"
        out: dict[str, float] = {f"{k} runs/s": self.throughput(k) for k in self.seconds}
        out.update({f"{k} cores": self.cores(k) for k in self.seconds})
        out.update({f"{k} runs per cpu s": self.runs / statistics.median(v) for k, v in self.cpu_seconds.items()})
        for name, other in (("scale-out", "dask x1"), ("vs local", "local")):
            r = self.ratios(big, other)
            out[f"{name} median"] = statistics.median(r)
            out[f"{name} min"] = min(r)
            out[f"{name} max"] = max(r)
        return out

    def to_text(self) -> str:
        """A table of the times, throughputs and ratios."""
        big = f"dask x{self.workers}"
        i = self.info
        lines = [f"sweep scale-out: {self.runs:,} runs ({i['cells']} cell(s), {i['steps']} steps of {i['dt']:g} s), "
                 f"chunks of {i['chunk_runs']} runs, {len(self.seconds['local'])} interleaved repeats",
                 f"machine: {i['cores']} cores, load average {i['load_before']} before, {i['load_after']} after; "
                 f"{i['python']}",
                 f"{'contender':36s} {'median s':>9s} {'runs/s':>10s} {'cores':>6s} {'runs/cpu s':>10s}  times (s)"]
        labels = {"local": "local (1 process, all cores)", "dask x1": "dask x1 (1 worker, 1 thread)",
                  big: f"dask x{self.workers} ({self.workers} workers, 1 thread each)"}
        s = self.summary()
        for k, ts in self.seconds.items():
            times = " ".join(f"{t:.3f}" for t in ts)
            lines.append(f"{labels[k]:36s} {statistics.median(ts):9.3f} {self.throughput(k):10.4g} "
                         f"{s[k + ' cores']:6.2f} {s[k + ' runs per cpu s']:10.4g}  {times}")
        lines.append(f"throughput {big} / dask x1: median {s['scale-out median']:.3f} (min {s['scale-out min']:.3f}, "
                     f"max {s['scale-out max']:.3f}); ideal {self.workers}")
        lines.append(f"throughput {big} / local:   median {s['vs local median']:.3f} (min {s['vs local min']:.3f}, "
                     f"max {s['vs local max']:.3f}); ideal 1 on the same cores")
        lines.append("cores: CPU time / wall time of the contender's processes (what the machine gave it)")
        lines.append("tables: identical (assert_frame_equal, exact) across all contenders and repeats")
        return "\n".join(lines)


def _cpu(client: Any) -> float:
    """CPU seconds used so far by this process and, with a client, by its workers."""
    own = time.process_time()
    return own if client is None else own + sum(client.run(time.process_time).values())


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover - not available on this platform
        return "n/a"


def scaleout(designs: Mapping[str, Any], velocities: Any, runs: int, t_end: float, dt: float = 1e-3, *,
             disturbance: Any = None, seed: int = 0, workers: int = 2, repeats: int = 3,
             chunk_runs: int | None = None, reduced: bool = False, **kwargs: Any) -> ScaleoutResult:
    """Time one sweep on this process, on 1 Dask worker process and on ``workers`` of them, interleaved.

    Parameters
    ----------
    designs : mapping of str to design
        As :func:`wingrs.sweep`.
    velocities : array_like
        Plant speeds.
    runs : int
        Runs per cell.
    t_end, dt : float
        Horizon and step (seconds).
    disturbance : WhiteNoise, optional
        As :func:`wingrs.sweep`.
    seed : int, optional
        Seed of the noise streams.
    workers : int, optional
        Worker processes of the larger cluster (>= 2).
    repeats : int, optional
        Interleaved repeats (>= 1).
    chunk_runs : int, optional
        Runs per chunk, the same for every contender (default: the Dask default).
    reduced : bool, optional
        As :func:`wingrs.sweep`.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    ScaleoutResult
    """
    import pandas as pd

    check_kwargs("scaleout", kwargs)
    nw = as_int(workers, "workers", minimum=2)
    reps = as_int(repeats, "repeats", minimum=1)
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - exercised only without dask installed
        raise InputError("scaleout needs dask.distributed: pip install 'wingrs[dask]'") from None
    vs = list(velocities) if not isinstance(velocities, (int, float)) else [velocities]
    nruns = as_int(runs, "runs", minimum=1)
    per = chunk_runs if chunk_runs is not None else min(1 << 16, max(1, -(-nruns // 8)))
    common = dict(runs=nruns, t_end=t_end, dt=dt, disturbance=disturbance, seed=seed, chunk_runs=per,
                  reduced=reduced, progress=False)
    big = f"dask x{nw}"
    res = ScaleoutResult(nruns * len(vs) * len(designs), nw, {"local": [], "dask x1": [], big: []},
                         {"local": [], "dask x1": [], big: []})
    res.info = {"cells": len(vs) * len(designs), "steps": int(round(t_end / dt)), "dt": dt, "chunk_runs": per,
                "cores": os.cpu_count(), "load_before": _load(), "python": platform.python_version()}
    opts = dict(threads_per_worker=1, processes=True, dashboard_address=":0", worker_dashboard_address=None)
    with LocalCluster(n_workers=1, **opts) as c1, Client(c1) as k1, LocalCluster(n_workers=nw, **opts) as cn, \
            Client(cn) as kn:
        kn.wait_for_workers(nw)
        clients = {"local": None, "dask x1": k1, big: kn}
        names = list(clients)
        first = None
        for r in range(reps):
            for name in names[r % 3:] + names[:r % 3]:
                client = clients[name]
                backend = "local" if client is None else "dask"
                cpu0 = _cpu(client)
                t0 = time.perf_counter()
                table = sweep(designs, vs, backend=backend, client=client, **common)
                res.seconds[name].append(time.perf_counter() - t0)
                res.cpu_seconds[name].append(_cpu(client) - cpu0)
                log.info("scaleout: repeat %d/%d, %s: %.3f s (load average %s)", r + 1, reps, name,
                         res.seconds[name][-1], _load())
                if first is None:
                    first = table
                else:
                    pd.testing.assert_frame_equal(table, first, check_exact=True)
    res.info["load_after"] = _load()
    return res
