"""One function computed in a forked process while the caller goes on, with its warnings.

Holds :class:`ForkedCall`. The report records every warning raised while it is computed
(``warnings.catch_warnings(record=True)`` in the caller); the warnings the forked process
raises are recorded there and raised again, in the order raised, into the caller's record
when :meth:`ForkedCall.get` returns, so the report lists them as if the function had run in
the caller. Where the platform cannot fork, or when asked, the function runs in
:meth:`ForkedCall.get`.
"""

from __future__ import annotations

import multiprocessing as mp
import pickle
import warnings
from collections.abc import Callable
from typing import Any

__all__ = ["ForkedCall", "can_fork"]


def can_fork() -> bool:
    """Whether this platform has the ``fork`` start method."""
    return "fork" in mp.get_all_start_methods()


def _message(w: warnings.WarningMessage) -> Any:
    """The warning's message if it survives pickling, else its text."""
    try:
        pickle.dumps(w.message)
        return w.message
    except Exception:
        return str(w.message)


def _child(conn: Any, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the caller's to handle: it stops this process
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            value: Any = ("ok", fn(*args))
        except BaseException as exc:  # sent to the caller, which raises it
            value = ("error", exc)
    record = [(_message(w), w.category, w.filename, w.lineno) for w in caught]
    try:
        conn.send((*value, record))
    except Exception as exc:  # an unpicklable result or exception
        conn.send(("error", RuntimeError(f"the forked computation's result cannot be sent back: {exc!r}"), record))
    conn.close()


class ForkedCall:
    """``fn(*args)`` computed in a forked process; :meth:`get` waits for it and returns its value.

    Parameters
    ----------
    fn : callable
        The function (it sees the caller's memory as it was when the call was made).
    *args
        Its arguments.
    fork : bool, optional
        False computes ``fn`` in :meth:`get`, in the caller (also the case where the platform cannot fork).
    """

    def __init__(self, fn: Callable[..., Any], *args: Any, fork: bool = True) -> None:
        self._fn, self._args = fn, args
        self._proc: Any = None
        if not (fork and can_fork()):
            return
        ctx = mp.get_context("fork")
        self._conn, child = ctx.Pipe(duplex=False)
        self._proc = ctx.Process(target=_child, args=(child, fn, args), daemon=True)
        self._proc.start()
        child.close()

    def get(self) -> Any:
        """The value (an exception raised by ``fn`` is raised here); ``fn``'s warnings are raised here too.

        Call it once.
        """
        if self._proc is None:
            return self._fn(*self._args)
        proc, self._proc = self._proc, None
        name = getattr(self._fn, "__name__", repr(self._fn))
        try:
            status, value, record = self._conn.recv()
        except EOFError:
            proc.join(5.0)
            raise RuntimeError(f"the forked computation of {name} ended without a result "
                               f"(exit code {proc.exitcode})") from None
        finally:
            self._conn.close()
            proc.join(5.0)
            if proc.is_alive():
                proc.terminate()
                proc.join()
        for message, category, filename, lineno in record:
            warnings.warn_explicit(message, category, filename, lineno)
        if status == "error":
            raise value
        return value

    def close(self) -> None:
        """Stop the forked process if :meth:`get` was not called (its result and warnings are then lost)."""
        if self._proc is None:
            return
        proc, self._proc = self._proc, None
        self._conn.close()
        if proc.is_alive():
            proc.terminate()
        proc.join()
