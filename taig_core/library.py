"""Primitive libraries: a mapping from pid to primitive, with the built-in ``run_ig``.

Subclass :class:`BasePrimitiveLibrary` and implement ``library_name``,
``list_action_primitives`` and ``list_conditional_primitives`` (the thesis's API). The executor
and the Interactive Manager need only the duck-typed :class:`PrimitiveLibraryLike` protocol, so a
library living in another process (taig_ros's proxy) plugs in unchanged; the primitives it hands
out have the shape of :class:`PrimitiveLike`. A library that holds resources overrides the
lifecycle hooks ``setup(context)`` / ``shutdown()`` (:mod:`taig_core.lifecycle`);
:class:`PrimitiveLibrary` defines both as no-ops.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any, Protocol, runtime_checkable

from .errors import LibraryError, TaigError
from .lifecycle import SetupContext
from .primitives import ActionPrimitive, ConditionalPrimitive, Primitive, PrimitiveKind

RUN_IG_PID = "run_ig"


@runtime_checkable
class PrimitiveLike(Protocol):
    """The declared shape of a primitive, as every caller reads it (:class:`Primitive` has it)."""

    pid: str
    kind: PrimitiveKind
    fn: Callable[..., Any]
    runs_graph: bool
    takes_token: bool
    human_name: str
    human_description: str
    min_args: int
    max_args: int | None
    param_names: tuple[str, ...]

    @property
    def match_re_or_fn(self) -> Any: ...

    @property
    def argparse_re_or_fn(self) -> Any: ...

    @property
    def parsed_description(self) -> Any: ...

    def accepts(self, n_args: int) -> bool: ...

    def arity_text(self) -> str: ...

    def matches(self, text: str) -> bool: ...

    def parse_args(self, text: str) -> list[str]: ...

    def describe(self, args: Sequence[Any] = ()) -> str: ...


@runtime_checkable
class PrimitiveLibraryLike(Protocol):
    """What the executor, the validator and the Interactive Manager need of a library."""

    run_ig_name: str

    def library_name(self) -> str: ...

    def primitives(self) -> list[PrimitiveLike]: ...

    def get(self, pid: str) -> PrimitiveLike | None: ...


def _run_ig_outside_executor(memory: Any, name: str | None = None) -> None:
    raise TaigError("run_ig runs a nested graph and only works inside an Executor")


class RunIgPrimitive(ActionPrimitive):
    """The built-in nested-graph primitive; it declares ``runs_graph``, which the executor reads.

    With one argument it runs the graph of that name; with none it runs the graph queued in the
    memory (``memory.get_queued_ig()``).
    """

    runs_graph = True

    def __init__(self, pid: str = RUN_IG_PID) -> None:
        super().__init__(
            pid,
            _run_ig_outside_executor,
            human_name="Run Graph",
            human_description="Run a saved graph by name (or the graph queued in memory).",
            min_args=0,
            max_args=1,
        )


def unique_run_ig_name(taken: Iterable[str]) -> str:
    """``run_ig``, or ``run_ig_1``, ``run_ig_2`` ... when a library already uses that pid."""
    taken = set(taken)
    if RUN_IG_PID not in taken:
        return RUN_IG_PID
    n = 1
    while f"{RUN_IG_PID}_{n}" in taken:
        n += 1
    return f"{RUN_IG_PID}_{n}"


class PrimitiveLibrary:
    """A library built from lists of primitives; use it directly or via BasePrimitiveLibrary."""

    def __init__(
        self,
        actions: Iterable[Primitive] = (),
        conditions: Iterable[Primitive] = (),
        name: str = "Primitive_Library",
    ) -> None:
        self._name = name
        self._build(list(actions), list(conditions))

    def _build(self, actions: list[Primitive], conditions: list[Primitive]) -> None:
        ordered: list[Primitive] = []
        by_pid: dict[str, Primitive] = {}
        for expected, group in ((PrimitiveKind.ACTION, actions), (PrimitiveKind.CONDITION, conditions)):
            for prim in group:
                if not isinstance(prim, Primitive):
                    raise LibraryError(f"{self.library_name()}: {prim!r} is not a primitive")
                if prim.kind is not expected:
                    raise LibraryError(
                        f"{self.library_name()}: {prim.pid!r} is listed as a {expected.value} "
                        f"but is a {prim.kind.value} primitive"
                    )
                if prim.pid in by_pid:
                    raise LibraryError(f"{self.library_name()}: duplicate primitive id {prim.pid!r}")
                by_pid[prim.pid] = prim
                ordered.append(prim)
        self.run_ig_name = unique_run_ig_name(by_pid)
        run_ig = RunIgPrimitive(self.run_ig_name)
        by_pid[run_ig.pid] = run_ig
        ordered.append(run_ig)
        self._ordered = ordered
        self._by_pid = by_pid

    def library_name(self) -> str:
        """The library's name, used in logs and messages."""
        return self._name

    def setup(self, context: SetupContext) -> None:
        """Acquire what the primitives need (publishers on ``context.node``, clients, ...).

        Called once by the host, after the memory's ``setup`` and before the first primitive
        runs. The base does nothing.
        """

    def shutdown(self) -> None:
        """Release what :meth:`setup` acquired. Called once by the host when it is done, before
        the memory's ``shutdown``, also when setup or a run failed. The base does nothing."""

    def primitives(self) -> list[Primitive]:
        """Every primitive in library order: actions, conditions, then ``run_ig``."""
        return list(self._ordered)

    def get(self, pid: str) -> Primitive | None:
        """The primitive with id ``pid``, or None."""
        return self._by_pid.get(pid)

    def __getitem__(self, pid: str) -> Primitive:
        prim = self._by_pid.get(pid)
        if prim is None:
            raise KeyError(f"{self.library_name()} has no primitive {pid!r}")
        return prim

    def __contains__(self, pid: object) -> bool:
        return pid in self._by_pid

    def pids(self) -> list[str]:
        """Every primitive id in library order."""
        return [p.pid for p in self._ordered]

    def actions(self) -> list[Primitive]:
        """The action primitives (run_ig included)."""
        return [p for p in self._ordered if p.kind is PrimitiveKind.ACTION]

    def conditions(self) -> list[Primitive]:
        """The condition primitives."""
        return [p for p in self._ordered if p.kind is PrimitiveKind.CONDITION]


class BasePrimitiveLibrary(PrimitiveLibrary):
    """The thesis's base class: implement the three methods below in a subclass."""

    def __init__(self) -> None:
        self._name = ""
        self._build(list(self.list_action_primitives()), list(self.list_conditional_primitives()))

    def library_name(self) -> str:
        """A string naming this library, used in logging."""
        return type(self).__name__

    def list_action_primitives(self) -> list[ActionPrimitive]:
        """The library's action primitives, in matching order."""
        return []

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        """The library's condition primitives, in matching order."""
        return []
