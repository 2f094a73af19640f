"""Cancel tokens: how a running primitive learns that it should stop.

The executor gives every running graph a :class:`CancelToken`. The token fires when
:meth:`Executor.cancel` is called (reason :attr:`Outcome.CANCELLED`) or when the graph's halt
condition is found true while one of its primitives runs (reason :attr:`Outcome.HALTED`). A
primitive receives it in one of two ways, both optional — a thesis-style ``fn(memory, *args)``
never sees a token:

* it declares a keyword-only parameter named ``token``: ``def drive(memory, speed, *, token)``
  (or its primitive is built with ``takes_token=True``); the executor then calls
  ``fn(memory, *args, token=token)``;
* it calls :func:`current_token` (the token of the innermost graph running on this thread), e.g.
  a proxy whose signature it cannot change.

A cooperative primitive waits with ``token.wait(period)`` instead of ``time.sleep``, checks
``token.cancelled`` between steps, or registers ``token.add_callback(fn)`` to abort a remote call;
it then returns (or raises — an exception raised after the token fired is reported as the halt or
cancel, not as a failure). A primitive that ignores its token runs to its end; the run then stops
before the next node with the token's outcome.

Design: a token tree (run → top graph → nested graph) built on :class:`threading.Event`, so
``wait`` wakes at once and costs nothing while idle. Cancelling a token cancels its descendants
with the same reason; halting a nested graph fires only that graph's token, so its parent goes
on. A token, not a ``halt()`` method on each primitive (BT.CPP's way): a token reaches plain
functions as they are (docs/decisions/design-notes.md).
"""
from __future__ import annotations

import contextvars
import inspect
import logging
import threading
from collections.abc import Callable
from typing import Any

from .errors import TaigError
from .outcome import Outcome

_log = logging.getLogger(__name__)

CANCELLED = Outcome.CANCELLED
HALTED = Outcome.HALTED
FAILED = Outcome.FAILED
"""The reasons a token fires for: the outcomes a run reports when it stops for that reason."""

_REASONS = (CANCELLED, HALTED, FAILED)

TOKEN_PARAMETER = "token"


class PrimitiveCancelled(TaigError):
    """Raised by :meth:`CancelToken.raise_if_cancelled`; the executor reports the token's reason."""


class CancelToken:
    """A one-shot stop signal, thread-safe. Fired once; later :meth:`cancel` calls are ignored.

    ``reason`` is :attr:`Outcome.CANCELLED`, :attr:`Outcome.HALTED` or :attr:`Outcome.FAILED`
    (a halt condition that could not be evaluated) once fired, None before; ``message`` says why
    in words.
    """

    __slots__ = ("_event", "_lock", "_callbacks", "_children", "_parent", "reason", "message",
                 "fired")

    def __init__(self, parent: CancelToken | None = None) -> None:
        self._event = threading.Event()
        self.fired = False
        """True once fired: a plain attribute, as the executor reads it before every node."""
        self._lock = threading.Lock()
        self._callbacks: list[Callable[[CancelToken], Any]] = []
        self._children: list[CancelToken] = []
        self._parent = parent
        self.reason: Outcome | None = None
        self.message = ""
        if parent is not None:
            with parent._lock:
                if parent.reason is None:
                    parent._children.append(self)
                    return
            self.cancel(parent.reason, parent.message)

    @property
    def cancelled(self) -> bool:
        """True once the token has fired."""
        return self.fired

    def wait(self, timeout: float | None) -> bool:
        """Block until the token fires or ``timeout`` seconds pass; True when it fired.

        Use it instead of ``time.sleep`` in a primitive: it returns at once on halt or cancel.
        """
        return self._event.wait(timeout)

    def raise_if_cancelled(self) -> None:
        """Raise :class:`PrimitiveCancelled` when the token has fired."""
        if self.fired:
            raise PrimitiveCancelled(self.message or self.reason or CANCELLED)

    def add_callback(self, callback: Callable[[CancelToken], Any]) -> Callable[[], None]:
        """Call ``callback(token)`` when the token fires (at once if it already has).

        The callback runs on the thread that fires the token; what it raises is logged and
        dropped. Returns a function that removes the callback again.
        """
        with self._lock:
            if self.reason is None:
                self._callbacks.append(callback)
                return lambda: self._remove(callback)
        self._call(callback)
        return lambda: None

    def cancel(self, reason: Outcome | str = CANCELLED, message: str = "") -> bool:
        """Fire the token and its descendants; False when it had fired already.

        ``reason`` is one of :data:`CANCELLED`, :data:`HALTED` or :data:`FAILED` (or its value);
        anything else raises ValueError.
        """
        reason = Outcome(reason)
        if reason not in _REASONS:
            raise ValueError(f"a cancel token fires for one of {[r.value for r in _REASONS]}, "
                             f"not {reason.value!r}")
        with self._lock:
            if self.reason is not None:
                return False
            self.reason, self.message = reason, message
            self.fired = True
            callbacks, self._callbacks = self._callbacks, []
            children, self._children = self._children, []
        self._event.set()
        for child in children:
            child.cancel(reason, message)
        for callback in callbacks:
            self._call(callback)
        return True

    def detach(self) -> None:
        """Stop listening to the parent token (the executor calls it when a graph ends)."""
        parent = self._parent
        if parent is not None:
            with parent._lock:
                if self in parent._children:
                    parent._children.remove(self)
            self._parent = None

    def _remove(self, callback: Callable[[CancelToken], Any]) -> None:
        with self._lock:
            if callback in self._callbacks:
                self._callbacks.remove(callback)

    def _call(self, callback: Callable[[CancelToken], Any]) -> None:
        try:
            callback(self)
        except Exception:  # noqa: BLE001 - one bad callback must not stop the others
            _log.exception("cancel-token callback %r raised", callback)

    def __repr__(self) -> str:
        state = self.reason or "active"
        return f"CancelToken({state})"


_current: contextvars.ContextVar[CancelToken | None] = contextvars.ContextVar(
    "taig_current_token", default=None)


def current_token() -> CancelToken | None:
    """The token of the innermost graph running on this thread, or None outside a run."""
    return _current.get()


def set_current(token: CancelToken | None) -> contextvars.Token:
    """Make ``token`` current (the executor does this per graph); undo with :func:`reset_current`."""
    return _current.set(token)


def reset_current(previous: contextvars.Token) -> None:
    """Undo :func:`set_current`."""
    _current.reset(previous)


def takes_token(fn: Callable[..., Any]) -> bool:
    """True when ``fn`` declares a keyword-only parameter named ``token``."""
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False
    param = params.get(TOKEN_PARAMETER)
    return param is not None and param.kind is inspect.Parameter.KEYWORD_ONLY
