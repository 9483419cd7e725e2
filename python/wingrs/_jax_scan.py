"""The JAX peers of ``wingrs bench``: ``jax.lax.scan`` over the steps, the one-step matrix on all runs at once.

Each step is one float64 product ``[X_{k+1}, Z_k] = [X_k, W_k] M`` over every run (``M`` the
RK4 one-step matrix of the system, ``(n + p, n + q)``), the energy ``sum |Z_k|^2`` added
to the carry in the same step; XLA fuses the slicing, squaring and sum around the product.
The runs are sharded over the host's cores as JAX devices (the flag
``--xla_force_host_platform_device_count``, NumPyro's ``set_host_device_count``, set here
before JAX starts its CPU backend unless ``XLA_FLAGS`` already sets it): each core scans its
share of the runs with no communication. Two variants:

- :class:`Fed`: the noise precomputed outside the timing (the engine's, so that every run can
  be compared with ``scipy.signal.lsim``), a scan per block of steps, the state carried
  from block to block;
- :func:`random`: ``jax.random.normal`` (threefry) inside the compiled program, each device
  drawing its runs' normals for a block of steps inside an outer scan over the blocks.

Both are compiled ahead of timing (``jax.jit(...).lower(...).compile()``).

Tried (W1, 2,048 runs x 1 s, 2 threads, wall time, ms per run; wingrs took 0.017-0.018 in the
same runs): fed, one device 0.028-0.040 (XLA used about 1.5 cores), two host devices 0.019;
``X @ Mx + W @ Mw`` instead of one product on the concatenation, the same within the noise;
normals drawn step by step inside the scan 0.100, by blocks of 250 steps 0.070 (one device);
the ``rbg`` and ``unsafe_rbg`` generators 0.085-0.088 against threefry's 0.067 step by step.

Importing this module enables float64 in JAX for the whole process
(``jax.config.update("jax_enable_x64", True)``). Imported only by :mod:`wingrs.bench_peers`
(JAX is the optional extra ``wingrs[bench]``).

Imports: jax, numpy.
"""

from __future__ import annotations

import os

_FLAG = "--xla_force_host_platform_device_count"
if _FLAG not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = f"{os.environ.get('XLA_FLAGS', '')} {_FLAG}={os.cpu_count() or 1}".strip()

from typing import Any  # noqa: E402

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax.sharding import Mesh, NamedSharding, PartitionSpec  # noqa: E402

jax.config.update("jax_enable_x64", True)

__all__ = ["devices", "Fed", "random"]

#: Steps per block of drawn normals in :func:`random`.
RANDOM_BLOCK = 250


def devices() -> int:
    """The CPU devices the runs are sharded over."""
    return len(jax.devices("cpu"))


def _mesh() -> Mesh:
    return Mesh(np.array(jax.devices("cpu")), ("runs",))


def _scan(M: Any, n: int, carry: Any, W: Any) -> Any:
    """Scan ``[X, W_k] M`` over the steps of ``W`` (steps, runs, p), adding ``|Z_k|^2`` to ``E``."""

    def step(c: Any, w: Any) -> Any:
        X, E = c
        R = jnp.concatenate([X, w], axis=1) @ M
        z = R[:, n:]
        return (R[:, :n], E + jnp.sum(z * z, axis=1)), None

    return jax.lax.scan(step, carry, W)[0]


class Fed:
    """The fed variant: the one-step matrix ``M`` on blocks of noise, the runs sharded over the devices.

    Parameters
    ----------
    M : ndarray
        The one-step matrix ``(n + p, n + q)``.
    n : int
        States.
    """

    def __init__(self, M: np.ndarray, n: int) -> None:
        mesh = _mesh()
        self._by_ndim = {1: NamedSharding(mesh, PartitionSpec("runs")),
                         2: NamedSharding(mesh, PartitionSpec("runs", None)),
                         3: NamedSharding(mesh, PartitionSpec(None, "runs", None))}
        self._M = jax.device_put(jnp.asarray(M), NamedSharding(mesh, PartitionSpec()))
        self._n = n

    def put(self, a: np.ndarray) -> Any:
        """Place the state ``(runs, n)``, the energies ``(runs,)`` or a noise block ``(steps, runs, p)``
        on the devices, sharded by run (``runs`` a multiple of :func:`devices`)."""
        return jax.device_put(a, self._by_ndim[a.ndim])

    def _key(self, W: Any) -> tuple[Any, ...]:
        return ("fed", self._n, self._M.shape, W.shape, devices())

    def compile(self, X: Any, E: Any, W: Any) -> None:
        """Compile the scan for the shapes of these arguments (once per block length and process)."""
        key = self._key(W)
        if key not in _COMPILED:
            n = self._n
            _COMPILED[key] = jax.jit(lambda M, X, E, W: _scan(M, n, (X, E), W)).lower(self._M, X, E, W).compile()

    def __call__(self, X: Any, E: Any, W: Any) -> Any:
        """``(X, E)`` after the block ``W`` (``E`` summing ``|z_k|^2``, without ``dt``), compiled beforehand."""
        return _COMPILED[self._key(W)](self._M, X, E, W)


def _random_program(n: int, p: int, runs: int, steps: int) -> Any:
    """``(M, key) -> energies``: from rest, ``steps`` steps on threefry normals, the runs sharded over the devices."""
    local = runs // devices()
    blocks, rest = divmod(steps, RANDOM_BLOCK)

    def per_device(M: Any, key: Any) -> Any:
        key = jax.random.fold_in(key, jax.lax.axis_index("runs"))
        carry = (jnp.zeros((local, n)), jnp.zeros(local))

        def block(c: Any, b: Any) -> Any:
            W = jax.random.normal(jax.random.fold_in(key, b), (RANDOM_BLOCK, local, p), dtype=jnp.float64)
            return _scan(M, n, c, W), None

        carry = jax.lax.scan(block, carry, jnp.arange(blocks))[0]
        if rest:
            W = jax.random.normal(jax.random.fold_in(key, blocks), (rest, local, p), dtype=jnp.float64)
            carry = _scan(M, n, carry, W)
        return carry[1]

    return jax.shard_map(per_device, mesh=_mesh(), in_specs=(PartitionSpec(), PartitionSpec()),
                         out_specs=PartitionSpec("runs"), check_vma=False)


def random(M: np.ndarray, n: int, p: int, runs: int, steps: int, seed: int) -> Any:
    """The compiled random variant: a callable returning the energies ``sum_k |z_k|^2`` of every run.

    Parameters
    ----------
    M : ndarray
        The one-step matrix ``(n + p, n + q)``.
    n, p : int
        States and noise inputs.
    runs : int
        Runs, a multiple of :func:`devices`.
    steps : int
        Steps from rest.
    seed : int
        Seed of the threefry key; device ``d`` draws its block ``b`` with
        ``fold_in(fold_in(key(seed), d), b)``.

    Returns
    -------
    callable
        ``run()``, compiled (once per sizes and process), returning a device array ``(runs,)``.
    """
    Md, key = jnp.asarray(M), jax.random.key(seed)
    sizes = ("random", n, p, Md.shape, runs, steps, devices())
    if sizes not in _COMPILED:
        _COMPILED[sizes] = jax.jit(_random_program(n, p, runs, steps)).lower(Md, key).compile()
    compiled = _COMPILED[sizes]
    return lambda: compiled(Md, key)


#: Compiled programs by their sizes (``Fed.compile``, ``random``).
_COMPILED: dict[tuple[Any, ...], Any] = {}
