"""How wingrs tells its progress: a tqdm bar on a terminal (or when asked), otherwise one log line per stage.

Holds: :func:`is_terminal`, :func:`wants_bar` (the one rule: ``progress=True`` always shows a bar,
``False`` never, ``None`` only when the stream is a terminal), :func:`bar` (a tqdm bar, imported
lazily) and :class:`Stages`, the progress of a job made of named stages (a report): one ``logging``
line per stage on the logger it is given (INFO; DEBUG while a bar shows the stage), and a bar
counting the stages when :func:`wants_bar`. The library never prints; the command line decides
where the log goes (``--quiet``, ``--verbose``).
"""

from __future__ import annotations

import logging
import sys
import time
from typing import Any

__all__ = ["is_terminal", "wants_bar", "bar", "Stages"]


def is_terminal(stream: Any) -> bool:
    """Whether ``stream`` is an open terminal (False for files, pipes, closed streams, objects without isatty).

    Parameters
    ----------
    stream : file-like
        The stream a bar would be drawn on.
    """
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def wants_bar(progress: bool | None, stream: Any = None) -> bool:
    """The rule: ``True`` a bar, ``False`` none, ``None`` a bar only if ``stream`` (default stderr) is a terminal.

    Parameters
    ----------
    progress : bool or None
        The user's choice.
    stream : file-like, optional
        Where the bar would go (default ``sys.stderr``).
    """
    if progress is None:
        return is_terminal(sys.stderr if stream is None else stream)
    return bool(progress)


def bar(total: float, desc: str, unit: str, **kwargs: Any) -> Any:
    """A tqdm bar on stderr that disappears when closed.

    Parameters
    ----------
    total : float
        Its end.
    desc : str
        Label.
    unit : str
        What it counts.
    **kwargs
        Passed to ``tqdm``.

    Returns
    -------
    tqdm.tqdm
    """
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit=unit, leave=False, **kwargs)


class Stages:
    """Progress of a job made of named stages.

    Calling the object with a stage's name starts that stage (and ends the previous one); calling it with
    ``""`` (or :meth:`close`) ends the job. Each stage is one log line, ``"<job>: <stage>"``, with the time
    the previous stage took.

    Parameters
    ----------
    job : str
        Name of the job (``"reproduce"``).
    total : int
        Number of stages (the bar's length).
    progress : bool or None
        Bar or not, by :func:`wants_bar`.
    logger : logging.Logger, optional
        Where the lines go (default ``wingrs``).
    """

    def __init__(self, job: str, total: int, progress: bool | None, logger: logging.Logger | None = None) -> None:
        self.job = job
        self.log = logger if logger is not None else logging.getLogger("wingrs")
        self.bar: Any = bar(total, job, "stage") if wants_bar(progress) else None
        self.current = ""
        self.t0 = self.t_stage = time.perf_counter()

    def __call__(self, stage: str) -> None:
        """Start ``stage`` (``""``: the job is done)."""
        now = time.perf_counter()
        level = logging.DEBUG if self.bar is not None else logging.INFO
        if self.current:
            self.log.debug("%s: %s took %.2f s", self.job, self.current, now - self.t_stage)
        if not stage:
            self.log.log(level, "%s: done in %.1f s", self.job, now - self.t0)
            self.close()
            return
        self.log.log(level, "%s: %s", self.job, stage)
        if self.bar is not None:
            if self.current:
                self.bar.update(1)
            self.bar.set_postfix_str(stage, refresh=True)
        self.current, self.t_stage = stage, now

    def close(self) -> None:
        """Close the bar (if any)."""
        self.current = ""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
