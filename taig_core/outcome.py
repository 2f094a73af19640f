"""How a run ended: the one outcome set of the core, the wire messages and the nodes.

``rejected`` belongs here although :class:`~taig_core.executor.Executor` never returns it (it
raises :class:`~taig_core.errors.ValidationError` instead): a host that refuses a graph before
running it — an executor node with an invalid graph, a busy executor — reports the refusal with
the same enum, so every reader compares against one set of values. ``taig_interfaces_py``
derives its wire literal from :class:`Outcome`.
"""
from __future__ import annotations

import enum


class Outcome(enum.StrEnum):
    """How a run ended (or why it never started). A ``str``: it compares, formats and encodes
    as its value (``f"{Outcome.HALTED}"`` is ``halted``)."""

    COMPLETED = "completed"
    """Every node ran; the graph reached its end."""
    HALTED = "halted"
    """The graph's halt condition held; a halted nested graph returns to its parent."""
    CANCELLED = "cancelled"
    """Someone cancelled the run (:meth:`Executor.cancel`, a node's halt service)."""
    FAILED = "failed"
    """A primitive raised, a condition returned a non-bool, or a nested graph could not run."""
    REJECTED = "rejected"
    """Refused before any node ran: the graph did not validate, or the host was busy."""

    @property
    def ok(self) -> bool:
        """True for the outcomes of a run that did what it was asked: completed or halted."""
        return self in (Outcome.COMPLETED, Outcome.HALTED)
