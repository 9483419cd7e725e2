"""The claims of chapters 7-11, checked one by one against the computed data."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...metrics import step_info
from ...simulate import TimeResponse
from ...thesis.cases import SPEEDS
from .data import ReproductionData

__all__ = ["Claim", "check_claims", "SUPPORTED", "CONTRADICTED", "PARTLY"]

SUPPORTED = "supported"
CONTRADICTED = "contradicted"
PARTLY = "partly supported"


@dataclass(frozen=True)
class Claim:
    """One statement of the thesis and what the computation says about it.

    Attributes
    ----------
    key : str
    source : str
        Where the thesis says it.
    statement : str
        The claim, quoted or closely paraphrased.
    measure : str
        Exactly what was computed to test it.
    computed : str
        The numbers.
    verdict : str
        ``"supported"``, ``"partly supported"`` or ``"contradicted"``.
    explanation : str
    """

    key: str
    source: str
    statement: str
    measure: str
    computed: str
    verdict: str
    explanation: str = ""


def _info(resp: TimeResponse, out: str, inp: str, y_final: float | None = None) -> dict[str, float]:
    """python-control's step metrics of one response (:func:`wingrs.metrics.step_info`); a rise never
    completed within the record has a NaN rise time."""
    return step_info(resp.channel(out, inp), resp.time, yfinal=y_final)


def _time(t: float) -> float:
    """A rise or settling time, with 'not within the record' (NaN from _info) as +inf."""
    return float(t) if np.isfinite(t) else float("inf")


def _fmt_t(t: float) -> str:
    return f"{t:.2f} s" if np.isfinite(t) else "not within the record"


def _dc(data: ReproductionData, loop: str, outputs: list[str], inputs: list[str]) -> np.ndarray:
    cl = data.loops[loop]
    G = cl.system.dcgain()
    return G[np.ix_([cl.system.output_index(o) for o in outputs], [cl.system.input_index(i) for i in inputs])]


def _claim_57(sup: dict[float, np.ndarray]) -> tuple[str, str]:
    """Verdict and explanation of '57 % at v = 20' from the per-channel suppressions."""
    s20 = sup[20.0]
    ok = [round(float(x)) >= 57 for x in s20]
    rising = all(sup[20.0][i] >= sup[0.0][i] for i in range(2))
    if all(ok) and rising:
        return SUPPORTED, "Both channels reach 57 % at 20 m/s."
    if any(ok):
        i = ok.index(True)
        j = 1 - i
        return PARTLY, (f"True for delta[{i}] ({s20[i]:.1f} %); delta[{j}] is suppressed "
                        f"{'less' if s20[j] < sup[0.0][j] else 'more'} as v rises ({s20[j]:.1f} % at 20 m/s).")
    return CONTRADICTED, f"Neither channel reaches 57 % at 20 m/s ({s20[0]:.1f} / {s20[1]:.1f} %)."


Y, R, D = ["y[0]", "y[1]"], ["r[0]", "r[1]"], ["delta[0]", "delta[1]"]


def _reduction(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    # Chapter 3 / 7: the reduction changes the open-loop behaviour only slightly.
    full, red = data.open_loop["full"], data.open_loop["reduced"]
    diff = np.max(np.abs(full.y - red.y)) / np.max(np.abs(full.y))
    dcf = np.abs(full.y[:, :, -1])
    claims.append(Claim(
        "reduction", "Sections 3.1 and 7.1", "Dropping the s^2 terms of the numerator changes the open-loop "
        "responses only slightly ('the correspondence is excellent').",
        "largest difference between full and reduced open-loop unit-step responses (both forces, 5 s), relative "
        "to the largest response; DC gains are identical by construction",
        f"max difference {diff:.1%}; final values {np.array2string(dcf.ravel(), precision=6)}",
        PARTLY if diff > 0.1 else SUPPORTED,
        "The steady states agree exactly (the s^0 and s^1 terms are kept) but the transients differ by "
        f"{diff:.0%} of the peak: the dropped s^2 terms shape the lightly damped oscillation."))
    return claims


def _dominance(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    # Chapter 6: dominance of G0.
    dr, df = data.arrays["reduced"].dominance("row"), data.arrays["full"].dominance("row")
    claims.append(Claim(
        "dominance", "Chapter 6, figures 6.1 and 6.2", "G0 is row diagonally dominant: no Gershgorin band "
        "contains the origin.", "largest row-band radius / |g_ii| over a resonance-refined grid",
        f"reduced G0: {dr.max_ratio:.4f} (at {dr.worst_frequency:.4g} rad/s); full G0: {df.max_ratio:.3f} "
        f"(at {df.worst_frequency:.4g} rad/s)",
        CONTRADICTED if not dr.dominant else (PARTLY if not df.dominant else SUPPORTED),
        ("True for the reduced model the thesis analyses (the ratio approaches 1 only as w -> inf, where both "
         "g11 and g12 tend to 9 s / Delta)" if dr.dominant else "The reduced model is not dominant")
        + ("; the full model of equation 3.9 is not dominant: its g11 nearly vanishes near "
           f"{df.worst_frequency:.1f} rad/s (4.743 s^2 + 1487.7 = 0)." if not df.dominant
           else "; the full model is dominant too.")))
    return claims


def _inner_loop(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    full = data.open_loop["full"]
    # Section 7.1: inner loop rise time and overshoot reduction.
    ri = [_info(data.ch4_inner, o, "rbar") for o in Y]
    claims.append(Claim(
        "ch7 inner rise", "Section 7.1, figure 7.3", "The inner loop reduces the rise time to 0.1 s.",
        "10-90 % rise time of y[0], y[1] after a unit step on rbar (uncompensated inner loop, v = 0)",
        ", ".join(f"{r['RiseTime']:.3f} s" if np.isfinite(r['RiseTime']) else "never reaches 90 %" for r in ri),
        SUPPORTED if max(_time(r['RiseTime']) for r in ri) <= 0.1 else CONTRADICTED))
    # Oscillation amplitude = largest excursion beyond the final value. Open loop: unit steps on both forces
    # (the reading of figures 7.1/7.2 that matches the printed 1.3e-3 and 1.8e-3 best); inner loop: rbar step.
    both = full.y.sum(axis=1)  # (outputs, T): superposition of the two single-force steps
    def beyond(y: np.ndarray) -> np.ndarray:  # overshoot amplitude past the final value
        yf = y[:, -1:]
        return np.max(np.sign(yf) * (y - yf), axis=1)

    ol_amp = beyond(both)
    inn = np.array([data.ch4_inner.channel(o, "rbar") for o in Y])
    in_amp = beyond(inn)
    ratio = ol_amp / in_amp
    claims.append(Claim(
        "ch7 inner factor 10", "Section 7.1", "The controlled flutter oscillation amplitude is reduced by almost a "
        "factor of 10.", "largest overshoot past the final value: open loop (unit steps on both forces, full "
        "model) over the inner loop (unit step on rbar)",
        f"open loop {ol_amp[0]:.3g} / {ol_amp[1]:.3g}, inner loop {in_amp[0]:.3g} / {in_amp[1]:.3g}: ratios "
        f"{ratio[0]:.1f} (q1), {ratio[1]:.1f} (q2)",
        SUPPORTED if np.all(ratio >= 8) else (PARTLY if np.any(ratio >= 8) else CONTRADICTED),
        "The two responses answer different inputs (forces against rbar), as in the thesis; the inner loop also "
        "damps the slow oscillation (damping 0.456 against 0.035)."))
    return claims


def _uncompensated(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    # Section 7.1: uncompensated outer loop.
    def dominant_damping(loop: str) -> float:
        p = data.loops[loop].poles()
        p = p[p.imag > 1e-6]
        z = -p.real / np.abs(p)
        return float(z.min())

    z05, z0 = dominant_damping("ch4 dual f=0.5"), dominant_damping("ch4 dual f=0")
    claims.append(Claim(
        "ch7 f=0.5 unstable", "Section 7.1, figure 7.4", "With f = 0.5 the responses are not satisfactory; the "
        "time responses were unstable.", "closed-loop poles of the uncompensated dual loop, f = 0.5, v = 0",
        f"stable: {data.loops['ch4 dual f=0.5'].is_stable()}; smallest damping ratio {z05:.4f}",
        CONTRADICTED if data.loops["ch4 dual f=0.5"].is_stable() else SUPPORTED,
        ("The loop is stable but very lightly damped: the responses ring for seconds, which is 'not "
         "satisfactory' but not unstable." if data.loops["ch4 dual f=0.5"].is_stable()
         else "The loop has a closed-loop pole in the right half plane.")))
    claims.append(Claim(
        "ch7 f=0 oscillatory", "Section 7.1, figure 7.5", "With f = 0 the responses are very oscillatory.",
        "smallest closed-loop damping ratio, uncompensated dual loop, f = 0, v = 0", f"{z0:.4f}",
        SUPPORTED if z0 < 0.1 else CONTRADICTED,
        "The slow open-loop pole pair (damping 0.035) stays in the closed loop: the rank-one inner loop moves one "
        "copy of each pole of the reduced model and the outer loop at f = 0 adds no feedback."))
    return claims


def _compensated(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    c = data.cases
    # Section 7.1: compensated closed loop, steady states, rise time, oscillation vs speed.
    ss_err, rise, os_ = [], [], []
    T20 = _dc(data, f"ch5 dual v={SPEEDS[-1]:g}", Y, R)
    for v in SPEEDS:
        T = _dc(data, f"ch5 dual v={v:g}", Y, R)
        ss_err.append(np.max(np.abs(T - c.ch5.Ss)))
        for j, inp in enumerate(R):
            inf = _info(data.ch5_steps[v], Y[j], inp, y_final=T[j, j])
            rise.append(_time(inf['RiseTime']))
            os_.append(inf['Overshoot'])
    claims.append(Claim(
        "ch7 steady states", "Section 7.1, figures 7.7a-j", "The steady-state values are almost 1 and 0.1, as "
        "designed (Ss = [[1, 0.1], [0.1, 1]]), at 0 to 20 m/s.",
        "closed-loop DC gain r -> y of the compensated dual loop (design fixed at v = 0)",
        "largest |DC gain - Ss| at v = " + ", ".join(f"{v:g}: {e:.4f}" for v, e in zip(SPEEDS, ss_err, strict=True)),
        SUPPORTED if max(ss_err) < 0.06 else PARTLY,
        f"Exact at the design speed (error {ss_err[0]:.1e}); the plant's DC gain changes with v, so the steady "
        f"state drifts: at 20 m/s the DC gain is {np.array2string(T20, precision=3)} instead of Ss."))
    claims.append(Claim(
        "ch7 rise time", "Section 7.1, figure 7.7", "The responses have a rise time less than 0.1 s.",
        "10-90 % rise time of the diagonal responses, steps on r[0] and r[1], v = 0..20",
        f"{min(rise):.3f} to {max(rise):.3f} s" if np.isfinite(max(rise)) else "some response never reaches 90 %",
        SUPPORTED if max(rise) < 0.1 else CONTRADICTED))
    os_v = np.array(os_).reshape(len(SPEEDS), 2).mean(axis=1)
    settle_v = [max(_time(_info(data.ch5_steps[v], Y[j], R[j], y_final=_dc(data, f"ch5 dual v={v:g}", Y, R)[j, j])
                          ['SettlingTime']) for j in range(2)) for v in SPEEDS]
    more_osc = all(b >= a - 1e-9 for a, b in zip(settle_v, settle_v[1:], strict=False))
    less_os = all(o < os_v[0] for o in os_v[1:])
    claims.append(Claim(
        "ch7 oscillation", "Section 7.1, figure 7.7", "As the velocity increases the responses become more "
        "oscillatory with less overshoot.", "mean diagonal overshoot and largest 2 % settling time at v = 0..20",
        "overshoot " + ", ".join(f"{v:g}: {o:.1f} %" for v, o in zip(SPEEDS, os_v, strict=True)) + "; settling "
        + ", ".join(f"{v:g}: {_fmt_t(t)}" for v, t in zip(SPEEDS, settle_v, strict=True)),
        SUPPORTED if (more_osc and less_os) else PARTLY,
        "The ringing lasts longer as v rises (the v = 0 notch no longer cancels the slow pole pair, which moves "
        "with v) and every overshoot above 0 m/s is below the 0 m/s one, though not monotonically (lowest near "
        "10 m/s)."))
    return claims


def _suppression(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    # Chapter 8: disturbance suppression.
    sup = {v: data.loops[f"ch5 dual v={v:g}"].suppression() for v in SPEEDS}
    claims.append(Claim(
        "ch8 55%", "Chapter 8, figures 8.1a, b", "At least 55 % disturbance suppression is achieved at v = 0.",
        "steady-state suppression 100 (1 - S_ii(0)) for unit steps on delta[0], delta[1]",
        f"{sup[0.0][0]:.2f} %, {sup[0.0][1]:.2f} %",
        SUPPORTED if sup[0.0].min() >= 54.95 else CONTRADICTED,
        f"{sup[0.0].min():.2f} % rounds to the printed 55 %." if sup[0.0].min() >= 54.95
        else f"The smaller suppression is {sup[0.0].min():.2f} %."))
    claims.append(Claim(
        "ch8 57%", "Chapter 8, figures 8.1i, j", "The suppression increases slightly with speed: 57 % at v = 20.",
        "steady-state suppression at v = 0..20 (design fixed at v = 0)",
        "; ".join(f"v = {v:g}: {s[0]:.2f} / {s[1]:.2f} %" for v, s in sup.items()),
        *_claim_57(sup)))
    dist_settle = {v: max(_time(_info(data.ch5_dist[v], Y[i], D[i], y_final=1 - sup[v][i] / 100)['SettlingTime'])
                          for i in range(2)) for v in SPEEDS}
    claims.append(Claim(
        "ch8 quiescence", "Chapter 8", "Quiescence is achieved in less than 1 s.",
        "2 % settling time of y[i] after a unit step on delta[i]",
        "; ".join(f"v = {v:g}: {_fmt_t(t)}" for v, t in dist_settle.items()),
        SUPPORTED if max(dist_settle.values()) < 1 else (PARTLY if dist_settle[0.0] < 1 else CONTRADICTED),
        "Within 1 s at every speed." if max(dist_settle.values()) < 1 else (
            ("Within 1 s at v = 0 only; " if dist_settle[0.0] < 1 else "")
            + f"the slowest case takes {_fmt_t(max(dist_settle.values()))}: away from v = 0 the notch no longer "
            "cancels the slow pole pair.")))
    return claims


def _energy_n(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    c = data.cases
    # Chapter 8: energy for different n.
    E = data.energy
    labels = list(E.results)
    le = [k for k in labels if k.startswith("least effort")]
    opt = le[0]
    rows = []
    for k in le:
        mu, hw = E.mean(k)
        mj, hj = E.mean(k, "inner")
        rows.append(f"{k}: E_u = {mu:.6g} +- {hw:.2g}, E_4.10 = {mj:.6g} +- {hj:.2g}")
    by_u = {k: E.mean(k)[0] for k in le}
    by_j_opt_smallest = min(le, key=lambda k: E.mean(k, "inner")[0]) == opt
    printed = [k for k in le if "0.3521" in k][0]
    others = [k for k in le if k not in (opt, printed)]
    diffs_u = [E.paired_difference(o, printed) for o in others]
    diffs_j = [E.paired_difference(o, printed, "inner") for o in others]
    u_ok = all(d - h > 0 for d, h in diffs_u)
    j_ok = all(d - h > 0 for d, h in diffs_j)
    claims.append(Claim(
        "ch8 energy n", "Chapter 8, figure 8.2", "n = 0.3521 gives the least control energy, compared with "
        "n = 0.3 and n = 0.4.",
        "mean energy over the Monte Carlo runs, same noise for every design (paired differences against "
        "n = 0.3521 with 95 % intervals), two measures: E_u = integral of u1^2 + u2^2 (the controller output), and "
        "E_4.10 = integral of sum k_i^2 sum h_j^2 y_j^2 (the inner-loop index of equation 4.10)",
        "; ".join(rows) + "; paired E_u(other) - E_u(0.3521): " + ", ".join(
            f"{o}: {d:.4g} +- {h:.2g}" for o, (d, h) in zip(others, diffs_u, strict=True)) +
        "; paired E_4.10: " + ", ".join(f"{o}: {d:.4g} +- {h:.2g}" for o, (d, h) in zip(others, diffs_j,
                                                                                          strict=True)),
        SUPPORTED if (u_ok and j_ok) else (PARTLY if (u_ok or j_ok) else CONTRADICTED),
        f"E_4.10 {'supports' if j_ok else 'does not support'} the claim"
        + (f" and ranks the designs like J(n), smallest at the optimum n = {c.ch5.n:.4f}"
           if by_j_opt_smallest else "") + f". E_u {'also ranks' if u_ok else 'does not rank'} 0.3521 below 0.3 "
        "and 0.4: it is "
        f"dominated by the outer loop (|P F| ~ 3000 against |k h| ~ 2), so the inner-loop gain ratio changes it by "
        f"{100 * (max(by_u.values()) / min(by_u.values()) - 1):.2f} % at most. The true optimum is n = {c.ch5.n:.4f}, "
        "not 0.3521 (see the errata)."))
    return claims


def _nyquist(data: ReproductionData) -> list[Claim]:
    claims: list[Claim] = []
    E = data.energy
    opt = next(k for k in E.results if k.startswith("least effort"))
    c = data.cases
    # Chapter 9: Nyquist array.
    na_ss = _dc(data, "na v=0", Y, R)
    na_settle = _info(data.na_steps[0.0], "y[0]", "r[0]", y_final=1.0)
    le_settle = _info(data.ch5_steps[0.0], "y[0]", "r[0]", y_final=1.0)
    claims.append(Claim(
        "ch9 settling", "Chapter 9, figures 9.1, 9.2 against 7.7a, 7.7i", "The Nyquist-array loop needs much "
        "more time to settle than the least-effort loop.", "2 % settling time of y[0] after a step on r[0], v = 0",
        f"Nyquist array {_fmt_t(_time(na_settle['SettlingTime']))} (overshoot {na_settle['Overshoot']:.0f} %), least "
        f"effort {_fmt_t(_time(le_settle['SettlingTime']))}",
        SUPPORTED if _time(na_settle['SettlingTime']) > 3 * _time(le_settle['SettlingTime']) else CONTRADICTED))
    claims.append(Claim(
        "ch9 decoupled", "Chapter 9", "The Nyquist-array loop is completely decoupled at steady state.",
        "closed-loop DC gain r -> y at v = 0", np.array2string(na_ss, precision=6),
        SUPPORTED if np.allclose(na_ss, np.eye(2), atol=1e-9) else CONTRADICTED))
    assert c.na is not None
    k_na = float(c.na.gains[0])
    na_sup = {v: data.loops[f"na v={v:g}"].suppression() for v in (0.0, 20.0)}
    claims.append(Claim(
        "ch9 10%", "Chapter 9, figures 9.3, 9.4; chapter 10", "At least 10 % disturbance suppression at v = 0 and "
        "20 m/s (which is poor).", "steady-state suppression of the Nyquist-array loop",
        "; ".join(f"v = {v:g}: {s[0]:.2f} / {s[1]:.2f} %" for v, s in na_sup.items()),
        CONTRADICTED if min(s.min() for s in na_sup.values()) < 10 else SUPPORTED,
        (f"1 - 1/(1 + k) = {100 * (1 - 1 / (1 + k_na)):.2f} % at v = 0 for k = {k_na:g}; 'about "
         "10 %' and 'poor' hold, 'at least 10 %' does not." if min(s.min() for s in na_sup.values()) < 10
         else "Every channel is suppressed by 10 % or more.")))
    mu_na, hw_na = E.mean("Nyquist array")
    mu_le, hw_le = E.mean(opt)
    mj_le, _ = E.mean(opt, "inner")
    claims.append(Claim(
        "ch9 energy", "Chapter 9, figure 9.5; chapter 10", "The Nyquist-array controller consumes substantial "
        "energy (of order 1e5) whereas the least-effort controller is very frugal, almost zero.",
        "mean total energy over the Monte Carlo runs (same noise): E_u for both designs, and E_4.10 of the "
        "least-effort design (the Nyquist-array loop has no inner loop, so E_4.10 does not apply to it)",
        f"Nyquist array E_u = {mu_na:.4g} +- {hw_na:.2g}; least effort E_u = {mu_le:.4g} +- {hw_le:.2g}; least "
        f"effort E_4.10 = {mj_le:.4g}",
        CONTRADICTED if mu_le > mu_na else SUPPORTED,
        f"On the controller output energy the least-effort loop uses {mu_le / mu_na:.0f} times more energy: "
        "its outer loop gain P (~5e3) is twenty times the Nyquist-array gain G0(0)^-1 diag(0.1) (~250), and "
        "output disturbances reach u through it directly. Only the inner-loop index E_4.10 is 'almost zero'; "
        "comparing it with the Nyquist array's total energy compares different quantities."))
    return claims


def check_claims(data: ReproductionData) -> list[Claim]:
    """Evaluate every claim (chapters 6-11) on the computed data.

    Parameters
    ----------
    data : ReproductionData
        The computed reproduction.

    Returns
    -------
    list of Claim
    """
    groups = (_reduction, _dominance, _inner_loop, _uncompensated, _compensated, _suppression, _energy_n, _nyquist)
    return [cl for g in groups for cl in g(data)]
