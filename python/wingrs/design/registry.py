"""The registry of design methods: one entry per method, read by the command line, the sweeps and the reports.

Holds: :class:`MethodOption` (one command-line argument of a method, as data), :class:`DesignMethod`
(a method's name, label, builder, options and the report's default design), :data:`METHODS` (the
registry, in order), :func:`register_method`, :func:`unregister_method` and :func:`design_method`. The
entries of least effort, the Nyquist array, LQG and static gains are at the end of this module.

``wingrs design --method NAME`` and ``wingrs sweep --designs NAME ...`` offer every registered method
with the flags its options declare and build it with its builder; ``wingrs report`` makes the default
design of every method that has one (:func:`wingrs.report.study.defaults.default_designs`). A new method is a
module defining its :class:`~wingrs.design.Design` and a builder, plus one :class:`DesignMethod`
registered here (or with :func:`register_method`): nothing else names it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from .._registry import Registry
from ..errors import DesignError, InputError
from ..model import WingModel
from ._plant import design_speed
from .contract import Design
from .least_effort import LeastEffortDesign, design_wing
from .lqg import lqg_design, lqg_for_suppression
from .notch import notch_compensator
from .nyquist import nyquist_design
from .static import static_gains

__all__ = ["MethodOption", "DesignMethod", "METHODS", "OPTION_KINDS", "register_method", "unregister_method",
           "design_method"]

#: What an option's value may be (the command line checks it): kind -> the rule, in words.
OPTION_KINDS: Mapping[str, str] = MappingProxyType({
    "number": "a finite number",
    "positive": "a finite number > 0",
    "nonnegative": "a finite number >= 0",
    "fraction": "a number in [0, 1)",
    "open-fraction": "a number in (0, 1)",
    "count": "an integer >= 1",
    "index": "an integer >= 0",
    "pole": "a complex number with a negative real part (-12.5, -3+4j)",
})

#: How many values an option takes: None one; an int that many; "m" one (for every channel) or m; "m-1"
#: exactly m - 1; "m*m" an m x m matrix row by row (m: the model's degrees of freedom).
VALUE_COUNTS = (None, "m", "m-1", "m*m")


@dataclass(frozen=True)
class MethodOption:
    """One command-line argument of a design method, as data (the command line makes the flag).

    Attributes
    ----------
    flag : str
        The flag (``"--x"``).
    keyword : str
        The builder's keyword it sets (``"x"``); library messages that name it are restated with the flag.
    kind : str
        What a value may be: a key of :data:`OPTION_KINDS`.
    help : str
        What it sets, in a few words.
    values : int, str or None
        How many values: None one, an int that many, ``"m"`` one or m, ``"m-1"``, ``"m*m"`` (a matrix).
    default : object
        The value when the flag is not given (None: the builder's own default).
    required : bool
        The builder needs it (no default).
    group : str
        Options of one group exclude each other (the default of one is dropped when another is given).
    metavar : str or None
        The value's name in the help.
    also : tuple of str
        Other argument names library messages use for this value (restated with the flag too).
    """

    flag: str
    keyword: str
    kind: str
    help: str
    values: int | str | None = None
    default: Any = None
    required: bool = False
    group: str = ""
    metavar: str | None = None
    also: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.flag.startswith("--") or not self.keyword.isidentifier():
            raise InputError(f"a method option needs a flag '--name' and a keyword identifier; got {self.flag!r}, "
                             f"{self.keyword!r}")
        if self.kind not in OPTION_KINDS:
            raise InputError(f"option {self.flag}: `kind` must be one of {list(OPTION_KINDS)}; got {self.kind!r}")
        if not (self.values in VALUE_COUNTS or (isinstance(self.values, int) and self.values >= 1)):
            raise InputError(f"option {self.flag}: `values` must be None, an int >= 1, 'm', 'm-1' or 'm*m'; got "
                             f"{self.values!r}")


#: ``build(model, v, choices, built)``: the design on ``model`` at ``v`` (None: the model's design speed) from
#: ``choices`` (every option's keyword, None where neither given nor defaulted, and ``reduced``) and the
#: designs of other methods already built by the same command (name -> design).
Builder = Callable[[WingModel, "float | None", Mapping[str, Any], Mapping[str, Design]], Design]


@dataclass(frozen=True)
class DesignMethod:
    """A design method: what the command line, the sweeps and the reports need to know of it.

    Attributes
    ----------
    name : str
        Its name on the command line (``--method NAME``, ``--designs NAME``).
    label : str
        Its name in reports and tables.
    summary : str
        One line for the command line's help.
    build : callable
        ``build(model, v, choices, built) -> Design`` (see :data:`Builder`).
    options : tuple of MethodOption
        Its command-line arguments.
    report : callable or None
        ``report(model, v) -> Design``: the design ``wingrs report`` makes for any model (raising
        :class:`~wingrs.errors.DesignError` or :class:`~wingrs.errors.InputError` where it does not apply,
        with the reason); None: the report makes none.
    report_choice : str
        The report's choices for it, in one sentence (printed in the report).
    default : bool
        Among the designs ``wingrs sweep`` makes when ``--designs`` is not given.
    """

    name: str
    label: str
    summary: str
    build: Builder
    options: tuple[MethodOption, ...] = ()
    report: Callable[[WingModel, float], Design] | None = None
    report_choice: str = ""
    default: bool = True

    def option(self, keyword: str) -> MethodOption:
        """The option that sets ``keyword``.

        Parameters
        ----------
        keyword : str
            A builder keyword.
        """
        for opt in self.options:
            if opt.keyword == keyword:
                return opt
        raise KeyError(f"{self.name} has no option setting {keyword!r}")


def _fits(method: DesignMethod, methods: Mapping[str, DesignMethod]) -> None:
    """A flag another method declares too must mean the same; a keyword is always set by the same flag."""
    flags = {o.flag: o for m in methods.values() for o in m.options}
    keywords = {o.keyword: o.flag for m in methods.values() for o in m.options}
    for opt in method.options:
        same = flags.get(opt.flag)
        if same is not None and (same.keyword, same.kind, same.values) != (opt.keyword, opt.kind, opt.values):
            raise InputError(f"{method.name}: {opt.flag} is declared by another method with another meaning")
        if keywords.get(opt.keyword, opt.flag) != opt.flag:
            raise InputError(f"{method.name}: keyword {opt.keyword!r} is set by {keywords[opt.keyword]} elsewhere")


_REGISTRY = Registry("design method", DesignMethod, _fits)
#: The registered design methods, by name, in registration order (read-only: see :func:`register_method`).
METHODS: Mapping[str, DesignMethod] = _REGISTRY.entries


def register_method(method: DesignMethod) -> DesignMethod:
    """Add a design method to the registry (the command line, sweeps and reports then offer it).

    Parameters
    ----------
    method : DesignMethod
        The entry. Its name must be new; a flag another method declares too must set the same keyword
        with the same kind and count, and a keyword must always be set by the same flag.

    Returns
    -------
    DesignMethod
        ``method``.
    """
    return _REGISTRY.add(method)


def unregister_method(name: str) -> DesignMethod:
    """Remove a design method from the registry.

    Parameters
    ----------
    name : str
        Its name.

    Returns
    -------
    DesignMethod
        The entry removed.
    """
    return _REGISTRY.remove(name)


def design_method(name: str) -> DesignMethod:
    """The registered method of that name.

    Parameters
    ----------
    name : str
        A name of :data:`METHODS`.

    Returns
    -------
    DesignMethod
    """
    return _REGISTRY.get(name)


# ---- the methods of wingrs -------------------------------------------------------------------------------------

def _least_effort(model: WingModel, v: float | None, c: Mapping[str, Any], built: Mapping[str, Design]) -> Design:
    poles = c.get("notch_poles")
    notch = None if poles is None else notch_compensator(model, v, poles=tuple(poles))
    F = 0.0 if c.get("F") is None else c["F"]
    return design_wing(model, v, x=c["x"], b0=c.get("b0"), zeta=c.get("zeta"), branch=c.get("branch"), n=c.get("n"),
                       Ss=c.get("Ss"), F=F, notch=notch, starts=c.get("starts", 25), seed=c.get("seed", 0))


def _least_effort_report(model: WingModel, v: float) -> Design:
    m = model.size
    if m != 2:
        raise DesignError(f"the exact least-effort search is for m = 2 (this model has m = {m})")
    return design_wing(model, v, x=1.0, zeta=0.5, Ss=np.eye(m), F=0.0)


def _nyquist(model: WingModel, v: float | None, c: Mapping[str, Any], built: Mapping[str, Design]) -> Design:
    return nyquist_design(model=model, v=v, gains=c.get("gains"), reduced=bool(c.get("reduced", False)))


def _nyquist_report(model: WingModel, v: float) -> Design:
    return nyquist_design(model=model, v=v, gains=(0.1,) * model.size)


def _lqg(model: WingModel, v: float | None, c: Mapping[str, Any], built: Mapping[str, Design]) -> Design:
    """LQG by its weight ``q``, by a target suppression, or matched to the least-effort design built beside it."""
    reduced = bool(c.get("reduced", False))
    q, target, Ss = c.get("q"), c.get("suppression"), c.get("Ss")
    if q is not None and target is not None:
        raise InputError("give `q` or `suppression` for the LQG design, not both")
    le = built.get("least-effort")
    if Ss is None and isinstance(le, LeastEffortDesign):
        Ss = le.Ss
    vv = design_speed(model, v)
    if q is not None:
        return lqg_design(model.state_space(vv, reduced=reduced), q, model=model, v=vv, reduced=reduced, Ss=Ss)
    if target is None:
        if le is None:
            raise InputError("`q` or `suppression` is required for the LQG design unless least-effort is among the "
                             "designs (its mean steady-state suppression is then the target)")
        loop = le.closed_loop(reduced=reduced)
        if loop.verdict() != "stable":
            raise InputError(f"`q` is required: the least-effort loop is {loop.verdict()}, so its steady-state "
                             "suppression (the LQG target) does not exist")
        target, vv = float(loop.suppression().mean()), design_speed(model, le.v)
    return lqg_for_suppression(target, model, vv, reduced=reduced, Ss=Ss)


def _lqg_report(model: WingModel, v: float) -> Design:
    return lqg_design(model.state_space(v, reduced=True), 1e4, model=model, v=v)


def _static(model: WingModel, v: float | None, c: Mapping[str, Any], built: Mapping[str, Design]) -> Design:
    return static_gains(model, c["Ky"], c.get("Kr"), v=v)


_SS = MethodOption("--ss", "Ss", "number", "steady state r -> y, m*m values row by row (default: the identity)",
                   values="m*m", metavar="S")

register_method(DesignMethod(
    "least-effort", "least effort", "the least-effort dual loop (thesis chapters 4 and 5)", _least_effort,
    (MethodOption("--x", "x", "number", "controller zero at s = -x", required=True),
     MethodOption("--b0", "b0", "positive", "root-locus gain of b(s) = b0 (s + x)", group="b0"),
     MethodOption("--zeta", "zeta", "open-fraction", "choose b0 so that a root-locus branch reaches this damping",
                  group="b0"),
     MethodOption("--branch", "branch", "index", "root-locus branch for --zeta (0, the default: the least damped "
                  "open-loop pair)"),
     MethodOption("--n", "n", "number", "gain ratios (m - 1 values; default: least effort)", values="m-1"),
     _SS,
     MethodOption("--f", "F", "fraction", "outer feedback gain(s), one or m values in [0, 1) (default 0)",
                  values="m", metavar="F"),
     MethodOption("--notch-poles", "notch_poles", "pole", "add a notch on the least damped pair with these two "
                  "poles (e.g. -12.5 -13)", values=2, metavar="P", also=("poles",)),
     MethodOption("--starts", "starts", "count", "descents of the m >= 3 search (default 25)", default=25),
     MethodOption("--search-seed", "seed", "index", "seed of the sampled directions of the m >= 4 search "
                  "(default 0)", default=0)),
    _least_effort_report,
    "m = 2 only: zero at s = -1, b0 for a closed-loop damping of 0.5 on the least damped branch, the optimal gain "
    "ratio, Ss = I, f = 0"))

register_method(DesignMethod(
    "nyquist-array", "Nyquist array", "Rosenbrock's Nyquist array: G(0)^-1 and proportional loops (chapter 6)",
    _nyquist,
    (MethodOption("--gains", "gains", "positive", "loop gains, one or m values (default 1)", values="m"),),
    _nyquist_report,
    "precompensator G(0)^-1, loop gains 0.1 on every channel, reference gain for unit DC gain"))

register_method(DesignMethod(
    "lqg", "LQG", "an LQG baseline: LQR on the outputs with a Kalman estimator of an output-disturbance model",
    _lqg,
    (MethodOption("--lqg-q", "q", "positive", "LQG output weight (default: the weight that matches the "
                  "least-effort design's mean steady-state suppression, which needs least-effort among the "
                  "designs)", group="lqg"),
     MethodOption("--lqg-suppression", "suppression", "positive", "choose the LQG weight for this mean "
                  "steady-state suppression, in percent", group="lqg"),
     _SS),
    _lqg_report,
    "LQR weight q = 1e4 on the deflections, control weight rho = 1e-4, Kalman estimator with a 0.1 rad/s "
    "output-disturbance model"))

register_method(DesignMethod(
    "static", "static gains", "constant gains you bring: u = Kr r - Ky y", _static,
    (MethodOption("--ky", "Ky", "number", "feedback gain on the deflections, m*m values row by row",
                  values="m*m", required=True, metavar="K"),
     MethodOption("--kr", "Kr", "number", "reference gain, m*m values row by row (default: the identity)",
                  values="m*m", metavar="K")),
    default=False))
