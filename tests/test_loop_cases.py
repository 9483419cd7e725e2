"""The judged loops of issue 24, built twice: by ``assemble`` (+ its program) and by hand, run by run.

Each case writes its fused system out by hand from the model's matrices (plant realisations,
controller, compensator, actuator, sensors, the correction or direct inputs) and its per-step
logic by hand (clip, rate limit, delay line, the discrete controller on its own clock), and
runs it on the same noise (``wingrs.generate_noise``) with the same discretisation (RK4 one-step
matrix). ``assemble``'s loop is run by the reference interpreter (``loop_reference``), which only
reads F and the program's plain data. The two agree to 1e-9 relative per run. Any realisation of
the same transfer function gives the same RK4 output sequence (the one-step map is a polynomial
in ``A``), so the hand-built realisations need not be the library's.

The cases are a registry, :data:`CASES`: ``CASES[name]()`` gives the assembled loop, its hand-built
twin (one run's ``w`` -> observed outputs and record counts), the outputs compared and the noise,
so the engine's per-step program can be checked against the same hand-built loops.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import loop_reference as ref
import numpy as np
import pytest
from conftest import random_wing
from scipy.signal import cont2discrete

import wingrs
from wingrs.design.lqg import lqg_design
from wingrs.loop import Actuator, SampledController, Saturation, Sensor, TransportDelay, assemble
from wingrs.thesis import cases

DT = 1e-3
T_END = 2.0
TOL = 1e-9
NOISE = {"delta[0]": 1.0, "delta[1]": 1.0}  # the report's disturbance: std 1 (1 %), held 10 ms


@functools.lru_cache(maxsize=1)
def thesis():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        return cases.thesis_cases()


@dataclass
class Case:
    """An assembled loop and its hand-built twin."""

    loop: wingrs.loop.LoopSystem
    hand: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]  # one run's w -> (z of ``outputs``, record counts)
    outputs: list[str]
    noise: dict[str, float]
    seed: int
    hold: float = 0.01
    acts: bool = True  # every record is active in run 0

    def w(self, runs: int = 3, t_end: float = T_END) -> np.ndarray:
        """The engine's noise for every w input, (n_w, runs, T)."""
        return ref.noise(self.loop, self.noise, t_end=t_end, runs=runs, seed=self.seed, hold=self.hold)


# --- hand-built pieces ------------------------------------------------------------------------

def reduced_plant(wing: wingrs.WingModel, v: float):
    """Thesis eq. 3.10 by hand for m = 2: G_r = (N0 + N1 s) / det M(s), N the adjugate's powers 0 and 1.

    Realised per input column j as 1 / Delta in controllable form (states xi, xi', xi'', xi''').
    """
    K = wing.A2 + v * v * wing.C
    Dm = wing.A1 + v * wing.B
    M = [[[wing.A0[i, j], Dm[i, j], K[i, j]] for j in range(2)] for i in range(2)]  # highest power first
    delta = np.polysub(np.polymul(M[0][0], M[1][1]), np.polymul(M[0][1], M[1][0]))
    N0 = np.array([[K[1, 1], -K[0, 1]], [-K[1, 0], K[0, 0]]])
    N1 = np.array([[Dm[1, 1], -Dm[0, 1]], [-Dm[1, 0], Dm[0, 0]]])
    a = delta / delta[0]
    comp = np.zeros((4, 4))
    comp[:3, 1:] = np.eye(3)
    comp[3] = -a[:0:-1]
    A = np.kron(np.eye(2), comp)
    B = np.kron(np.eye(2), np.array([[0.0], [0.0], [0.0], [1.0 / delta[0]]]))
    C = np.zeros((2, 8))
    for j in range(2):
        C[:, 4 * j] = N0[:, j]
        C[:, 4 * j + 1] = N1[:, j]
    return A, B, C


def companion(num, den):
    """Controllable canonical form of a proper SISO num / den (highest power first)."""
    den = np.asarray(den, float)
    num = np.concatenate([np.zeros(den.size - len(num)), num]) / den[0]
    a = den / den[0]
    n = den.size - 1
    A = np.zeros((n, n))
    A[0] = -a[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    return A, B, (num[1:] - num[0] * a[1:]).reshape(1, n), num[0]


def hand_run(A, Bw, Bh, Cz, Dzw, Dzh, w, logic, n_h):
    """Step x+ = Phi x + Gw w + Gh h with h from ``logic(k, x, w_k)``; z = Cz x + Dzw w + Dzh h."""
    Phi, Gam = ref.rk4_map(A, np.hstack([Bw, Bh]), DT)
    Gw, Gh = Gam[:, :Bw.shape[1]], Gam[:, Bw.shape[1]:]
    x = np.zeros(A.shape[0])
    T = w.shape[1]
    z = np.zeros((Cz.shape[0], T))
    for k in range(T):
        h = logic(k, x, w[:, k]) if n_h else np.zeros(0)
        z[:, k] = Cz @ x + Dzw @ w[:, k] + Dzh @ h
        x = Phi @ x + Gw @ w[:, k] + Gh @ h
    return z


def compare(loop, w, hand, outputs, runs):
    """Run both on every run of ``w`` (n_w, runs, T); the worst relative difference over runs."""
    worst = 0.0
    rows = [loop.outputs.index(o) for o in outputs]
    for r in range(runs):
        got = ref.run(loop, w[:, r])
        want = hand(w[:, r])
        err = ref.rel_err(got.z[rows], want[0])
        assert err <= TOL, (r, err)
        assert np.array_equal(got.count, want[1]), (got.count, want[1])
        worst = max(worst, err)
    return worst


# --- the thesis loops with the force limit ------------------------------------------------------

def thesis_case(design: str, v: float) -> Case:
    th = thesis()
    d = th.ch5 if design == "least effort" else th.na
    loop = assemble(th.model, v, controller=d, reduced=True, dt=DT, elements={"forces": Saturation(100.0)})
    Ap, Bp, Cp = reduced_plant(th.model, v)
    ctrl = d.controller()
    Kr, Ky = ctrl.Kr, ctrl.Ky
    if design == "least effort":
        ac, bc, cc, dc = companion(d.notch.compensator.num, d.notch.compensator.den)
    else:
        ac, bc, cc, dc = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 1.0
    nc = ac.shape[0]
    Ac, Bc, Cc = np.kron(np.eye(2), ac), np.kron(np.eye(2), bc), np.kron(np.eye(2), cc)
    # w = [r0, r1, delta0, delta1]; y = Cp xp (+ delta at the measurement); u = Kr r - Ky (y + delta)
    Ux = np.hstack([-Ky @ Cp, np.zeros((2, 2 * nc))])
    Uw = np.hstack([Kr, -Ky])
    Ex = np.hstack([dc * Ux[:, :8], Cc])  # e = f before the limit = Cc xc + dc u
    Ex[:, 8:] += dc * Ux[:, 8:]
    Ew = dc * Uw
    A = np.block([[Ap, np.zeros((8, 2 * nc))], [np.zeros((2 * nc, 8)), Ac]])
    A[:8] += Bp @ Ex
    A[8:] += Bc @ Ux
    Bw = np.vstack([Bp @ Ew, Bc @ Uw])
    Bh = np.vstack([Bp, np.zeros((2 * nc, 2))])
    Y = np.hstack([Cp, np.zeros((2, 2 * nc))])
    Cz = np.vstack([Y, Ux, Ex])
    Dzw = np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), Uw, Ew])
    Dzh = np.vstack([np.zeros((4, 2)), np.eye(2)])

    def hand(w):
        count = np.zeros(2, dtype=np.int64)

        def logic(k, x, wk):
            e = Ex @ x + Ew @ wk
            count[:] += np.abs(e) > 100.0
            return np.clip(e, -100.0, 100.0) - e

        return hand_run(A, Bw, Bh, Cz, Dzw, Dzh, w, logic, 2), count

    return Case(loop, hand, ["y[0]", "y[1]", "u[0]", "u[1]", "f[0]", "f[1]"], NOISE, seed=24)


# --- a 3-DOF user wing: flap, second-order actuator with limits, accelerometers with noise --------

FLAP = {"E0": [[0.05], [0.02], [-0.01]], "E1": [[0.1], [0.0], [0.05]], "E2": [[0.4], [-0.1], [0.0]],
        "EB": [[0.3], [0.1], [-0.2]], "EC": [[1.5], [-0.5], [0.8]], "names": ["flap"]}


def user_wing_case() -> Case:
    wing = random_wing(3, 21)
    v, W, Z, P, R = 12.0, 60.0, 0.6, 0.05, 0.8
    act = Actuator(2, bandwidth=W, damping=Z, position_limit=P, rate_limit=R)
    sens = [Sensor.accelerometer(np.eye(3)[i], name=f"a{i}", noise=0.05) for i in range(3)]
    # a strictly proper controller: u = 3 / (s + 30) (0.4 a0 - 0.2 a1 + 0.1 a2)
    Ak, Bk, Ck = np.array([[-30.0]]), np.array([[0.4, -0.2, 0.1]]), np.array([[3.0]])
    K = wingrs.StateSpace(Ak, Bk, Ck, np.zeros((1, 3)), inputs=["a0", "a1", "a2"], outputs=["u"])
    loop = assemble(wing, v, controller=K, surfaces=FLAP, actuators=act, sensors=sens, disturbance="force", dt=DT)
    E = {k: np.array(FLAP[k]) for k in ("E0", "E1", "E2", "EB", "EC")}
    E0, E1, E2 = E["E0"], E["E1"] + v * E["EB"], E["E2"] + v * v * E["EC"]
    A0i = np.linalg.inv(wing.A0)
    Kq, Dq = wing.A2 + v * v * wing.C, wing.A1 + v * wing.B
    # x = [q (3), q' (3), d, d', xk]; w = [delta (3), n_a0, n_a1, n_a2]; h = c_lim - u
    n = 9
    dd_x = np.zeros(n)
    dd_x[6], dd_x[7], dd_x[8] = -W * W, -2 * Z * W, W * W * Ck[0, 0]  # d'' = W^2 (u + h - d) - 2 Z W d'
    qdd_x = np.zeros((3, n))
    qdd_x[:, :3], qdd_x[:, 3:6] = -A0i @ Kq, -A0i @ Dq
    qdd_x[:, 6], qdd_x[:, 7] = (-A0i @ E2)[:, 0], (-A0i @ E1)[:, 0]
    qdd_x -= (A0i @ E0) @ dd_x[None, :]
    qdd_h = -(A0i @ E0)[:, 0] * W * W
    meas_x, meas_w, meas_h = qdd_x, np.hstack([A0i, np.eye(3)]), qdd_h
    A = np.zeros((n, n))
    A[:3, 3:6] = np.eye(3)
    A[3:6] = qdd_x
    A[6, 7] = 1.0
    A[7] = dd_x
    A[8] = Bk @ meas_x
    A[8, 8] += Ak[0, 0]
    Bw = np.zeros((n, 6))
    Bw[3:6, :3] = A0i
    Bw[8] = Bk @ meas_w
    Bh = np.zeros((n, 1))
    Bh[3:6, 0], Bh[7, 0], Bh[8, 0] = qdd_h, W * W, (Bk @ meas_h)[0]
    u_x = np.zeros(n)
    u_x[8] = Ck[0, 0]
    defl = np.eye(n)[6]
    Cz = np.vstack([meas_x, u_x, defl])
    Dzw = np.vstack([meas_w, np.zeros((2, 6))])
    Dzh = np.concatenate([meas_h, [0.0, 0.0]]).reshape(-1, 1)

    def hand(w):
        count = np.zeros(2, dtype=np.int64)
        prev = [0.0]

        def logic(k, x, wk):
            u = float(u_x @ x)
            lo, hi = prev[0] - R * DT, prev[0] + R * DT
            c = min(max(u, lo), hi)
            count[0] += c != u
            prev[0] = c
            c2 = min(max(c, -P), P)
            count[1] += c2 != c
            return np.array([c2 - u])

        return hand_run(A, Bw, Bh, Cz, Dzw, Dzh, w, logic, 1), count

    return Case(loop, hand, ["a0", "a1", "a2", "u[0]", "flap"],
                {"delta[0]": 20.0, "delta[1]": 20.0, "delta[2]": 20.0, **loop.noise_std}, seed=5)


# --- a transport delay of 3 samples ------------------------------------------------------------

def delay_case() -> Case:
    v = 20.0
    th = thesis()
    d = th.na
    loop = assemble(th.model, v, controller=d, reduced=True, dt=DT,
                    elements={"measurements": TransportDelay(3 * DT), "forces": Saturation(100.0)})
    Ap, Bp, Cp = reduced_plant(th.model, v)
    Kr, Ky = d.controller().Kr, d.controller().Ky
    # F is open at the delays: u = Kr r - Ky hd (hd: the delayed measurements); f = u + hs (saturation correction);
    # h = [hs0, hs1, hd0, hd1] (the command links come first)
    Bw = np.zeros((8, 4))
    Bw[:, :2] = Bp @ Kr
    Bh = np.hstack([Bp, -Bp @ Ky])
    Cz = np.vstack([Cp, np.zeros((4, 8))])
    Dzw = np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), np.hstack([Kr, np.zeros((2, 2))]),
                     np.hstack([Kr, np.zeros((2, 2))])])
    Dzh = np.vstack([np.zeros((2, 4)), np.hstack([np.zeros((2, 2)), -Ky]), np.hstack([np.eye(2), -Ky])])

    def hand(w):
        line = np.zeros((3, 2))  # the measurements of the last three steps
        count = np.zeros(2, dtype=np.int64)

        def logic(k, x, wk):
            meas = Cp @ x + wk[2:]
            hd = line[k % 3].copy()
            line[k % 3] = meas
            e = Kr @ wk[:2] - Ky @ hd
            count[:] += np.abs(e) > 100.0
            return np.concatenate([np.clip(e, -100.0, 100.0) - e, hd])

        return hand_run(Ap, Bw, Bh, Cz, Dzw, Dzh, w, logic, 4), count

    return Case(loop, hand, ["y[0]", "y[1]", "u[0]", "u[1]", "f[0]", "f[1]"], NOISE, seed=3)


# --- a controller at 200 Hz inside a 1 kHz engine step -------------------------------------------

def sampled_case(method: str, delay: int) -> Case:
    v = 20.0
    wing = thesis().model
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        lq = lqg_design(wing.state_space(v, reduced=True), 1e4, model=wing, v=v, reduced=True)
    sc = SampledController(lq, rate_hz=200.0, method=method, delay=delay)
    lim = 5.0  # about half the commands' peaks at this noise: the limit acts
    loop = assemble(wing, v, controller=sc, reduced=True, dt=DT, elements={"commands": Saturation(lim)})
    K = lq.controller()
    Ad, Bd, Cd, Dd, _ = cont2discrete((K.A, np.hstack([K.Br, K.By]), K.C, np.hstack([K.Dr, K.Dy])), 1 / 200.0,
                                      method="bilinear" if method == "tustin" else "zoh")
    Ap, Bp, Cp = reduced_plant(wing, v)
    # F: the plant driven by the held commands; w = [r0, r1, delta0, delta1]; h = [h0, raw0, h1, raw1]
    Bw = np.zeros((8, 4))
    Bh = np.hstack([Bp[:, :1], np.zeros((8, 1)), Bp[:, 1:], np.zeros((8, 1))])
    Cz = np.vstack([Cp, np.zeros((4, 8))])
    Dzw = np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), np.zeros((4, 4))])
    Dzh = np.zeros((6, 4))
    Dzh[2, 1], Dzh[3, 3], Dzh[4, 0], Dzh[5, 2] = 1.0, 1.0, 1.0, 1.0  # u[i]: the raw command, f[i] the limited one

    def hand(w):
        xd = np.zeros(Ad.shape[0])
        queue = [np.zeros(2) for _ in range(delay)]
        held = np.zeros(2)
        count = np.zeros(2, dtype=np.int64)

        def logic(k, x, wk):
            nonlocal xd, held
            if k % 5 == 0:
                uin = np.concatenate([wk[:2], Cp @ x + wk[2:]])
                y = Cd @ xd + Dd @ uin
                xd = Ad @ xd + Bd @ uin
                if delay:
                    queue.append(y)
                    y = queue.pop(0)
                held = y
            count[:] += np.abs(held) > lim
            cut = np.clip(held, -lim, lim)
            return np.array([cut[0], held[0], cut[1], held[1]])

        return hand_run(Ap, Bw, Bh, Cz, Dzw, Dzh, w, logic, 4), count

    return Case(loop, hand, ["y[0]", "y[1]", "u[0]", "u[1]", "f[0]", "f[1]"], NOISE, seed=11)


#: The judged loops: name -> a function building the Case.
CASES: dict[str, Callable[[], Case]] = {
    "thesis least effort, force limit, 20 m/s": lambda: thesis_case("least effort", 20.0),
    "thesis least effort, force limit, 60 m/s": lambda: thesis_case("least effort", 60.0),
    "thesis Nyquist array, force limit, 20 m/s": lambda: thesis_case("Nyquist array", 20.0),
    "thesis Nyquist array, force limit, 60 m/s": lambda: thesis_case("Nyquist array", 60.0),
    "3-DOF wing, flap, second-order actuator with limits, accelerometers": user_wing_case,
    "delay of 3 samples": delay_case,
    "controller at 200 Hz in a 1 kHz step, ZOH, 1 sample of delay": lambda: sampled_case("zoh", 1),
    "controller at 200 Hz in a 1 kHz step, Tustin": lambda: sampled_case("tustin", 0),
}


@pytest.mark.parametrize("name", list(CASES))
def test_assemble_and_its_program_equal_the_hand_built_loop(name):
    case = CASES[name]()
    w = case.w()
    compare(case.loop, w, case.hand, case.outputs, w.shape[1])
    if case.acts:
        assert np.all(ref.run(case.loop, w[:, 0]).count > 0)  # every limit acts in these runs
