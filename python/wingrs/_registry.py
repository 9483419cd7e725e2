"""A registry: the entries of one extension point by name, in registration order.

Holds: :class:`Registry`, the one shape of :data:`wingrs.design.registry.METHODS` (design methods) and
:data:`wingrs.lags.LAG_FORMS` (lag forms): entries are added, checked (their type, a new name, and what
the extension point asks of them), looked up with a message listing the names, and read through a
read-only mapping.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, Generic, Protocol, TypeVar

from .errors import InputError

__all__ = ["Registry"]


class _Named(Protocol):
    @property
    def name(self) -> str: ...


T = TypeVar("T", bound=_Named)


class Registry(Generic[T]):
    """The entries of one extension point (each has a ``name``).

    Parameters
    ----------
    what : str
        What an entry is, for messages (``"design method"``).
    kind : type
        The entries' type.
    check : callable, optional
        ``check(entry, entries)`` raises :class:`~wingrs.errors.InputError` where the entry does not fit
        beside those registered.
    """

    def __init__(self, what: str, kind: type[T], check: Callable[[T, Mapping[str, T]], None] | None = None) -> None:
        self._what, self._kind, self._check = what, kind, check
        self._entries: dict[str, T] = {}
        self.entries: Mapping[str, T] = MappingProxyType(self._entries)

    def add(self, entry: T) -> T:
        """Register an entry (its name must be new).

        Parameters
        ----------
        entry : object
            Of the registry's type.

        Returns
        -------
        object
            ``entry``.
        """
        if not isinstance(entry, self._kind):
            raise InputError(f"a {self._what} must be a {self._kind.__name__}; got {type(entry).__name__}")
        name = entry.name
        if name in self._entries:
            raise InputError(f"a {self._what} named {name!r} is registered already")
        if self._check is not None:
            self._check(entry, self.entries)
        self._entries[name] = entry
        return entry

    def remove(self, name: str) -> T:
        """Unregister an entry.

        Parameters
        ----------
        name : str
            Its name.

        Returns
        -------
        object
            The entry removed.
        """
        entry = self.get(name)
        del self._entries[name]
        return entry

    def get(self, name: Any, where: str | None = None) -> T:
        """The entry of that name.

        Parameters
        ----------
        name : str
            A registered name.
        where : str, optional
            The argument or field that named it, for the message.

        Returns
        -------
        object
        """
        if not isinstance(name, str) or name not in self._entries:
            text = repr(name) if len(repr(name)) <= 60 else repr(name)[:57] + "..."
            head = f"`{where}` must be a registered {self._what}" if where else f"unknown {self._what} {text}"
            got = f"; got {text}" if where else ""
            raise InputError(f"{head} (one of {', '.join(self._entries)}){got}")
        return self._entries[name]
