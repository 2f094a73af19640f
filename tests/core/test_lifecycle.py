"""Lifecycle hooks of memories and libraries, one outcome enum, and the declared primitive shape."""
from __future__ import annotations

import typing

import pytest

from taig_core import (
    ActionPrimitive,
    BasePrimitiveLibrary,
    ConditionalPrimitive,
    DefaultMemory,
    ExamplePrimitiveLibrary,
    LibraryError,
    Lifecycle,
    LifecycleError,
    Manager,
    Outcome,
    PrimitiveLibraryLike,
    PrimitiveLike,
    RunIgPrimitive,
    SetupContext,
    ValidationError,
    queued_graph,
)
from taig_core import executor as executor_module
from taig_core.lifecycle import Lifecycles
from taig_interfaces_py import ExecutorStatus
from taig_interfaces_py.messages import RunOutcomeName
from taig_interfaces_py.schema import SchemaError, from_json


class Journal(list):
    """Where the hooks of one test write what happened, in order."""


class HookedMemory(DefaultMemory):
    def __init__(self, journal: Journal, fail_setup: bool = False, fail_shutdown: bool = False):
        super().__init__()
        self.journal = journal
        self.fail_setup = fail_setup
        self.fail_shutdown = fail_shutdown
        self.context: SetupContext | None = None

    def setup(self, context: SetupContext) -> None:
        self.journal.append("memory.setup")
        self.context = context
        if self.fail_setup:
            raise OSError("no camera")

    def shutdown(self) -> None:
        self.journal.append("memory.shutdown")
        if self.fail_shutdown:
            raise OSError("memory stuck")


class HookedLibrary(BasePrimitiveLibrary):
    def __init__(self, journal: Journal, fail_setup: bool = False, fail_shutdown: bool = False):
        self.journal = journal
        self.fail_setup = fail_setup
        self.fail_shutdown = fail_shutdown
        super().__init__()

    def list_action_primitives(self):
        return [ActionPrimitive("note", self.note), ActionPrimitive("boom", self.boom)]

    def list_conditional_primitives(self):
        return [ConditionalPrimitive("ready", lambda memory: memory.context is not None)]

    def note(self, memory, text):
        self.journal.append(f"run:{text}")

    @staticmethod
    def boom(memory):
        raise RuntimeError("primitive failed")

    def setup(self, context: SetupContext) -> None:
        self.journal.append("library.setup")
        if self.fail_setup:
            raise ConnectionError("robot unreachable")

    def shutdown(self) -> None:
        self.journal.append("library.shutdown")
        if self.fail_shutdown:
            raise OSError("library stuck")


def manager(journal: Journal, tmp_path, memory_kw=None, library_kw=None) -> Manager:
    m = Manager(library=HookedLibrary(journal, **(library_kw or {})),
                memory=HookedMemory(journal, **(memory_kw or {})), ig_dir=tmp_path)
    m.create_new_ig("g")
    m.ig.add_if("ready")
    m.ig.add_action("note", args=["a"])
    m.ig.add_end_if()
    return m


def test_run_sets_up_memory_then_library_once_and_shutdown_reverses(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path)
    assert journal == []  # construction runs no hook
    assert m.run().outcome is Outcome.COMPLETED
    assert m.run().outcome is Outcome.COMPLETED
    assert journal == ["memory.setup", "library.setup", "run:a", "run:a"]
    m.shutdown()
    m.shutdown()  # a second shutdown has nothing left to do
    assert journal[4:] == ["library.shutdown", "memory.shutdown"]


def test_default_context_has_a_logger_and_a_clock_and_no_node(tmp_path):
    m = manager(Journal(), tmp_path)
    m.setup()
    context = m.memory.context
    assert context.node is None
    assert isinstance(context.clock(), float)
    context.logger.info("a finished message")  # a logging.Logger fits the Logger protocol
    assert context.host == "Manager"


def test_an_explicit_context_reaches_the_hooks(tmp_path):
    m = manager(Journal(), tmp_path)
    node = object()
    with m:
        m.setup(SetupContext(node=node, clock=lambda: 42.0, host="test"))
        assert m.memory.context.node is node and m.memory.context.clock() == 42.0
        m.run()  # already set up: not again
    assert m.memory.journal.count("memory.setup") == 1


@pytest.mark.parametrize("body, raised", [
    ("validation", ValidationError),
    ("primitive", None),
    ("exception", KeyError),
])
def test_with_block_shuts_down_whatever_happened_inside(tmp_path, body, raised):
    journal = Journal()
    m = manager(journal, tmp_path)

    def inside():
        with m:
            if body == "validation":
                m.run()  # set up by a valid run first
                m.ig.add_action("no_such_primitive")
                m.run()
            elif body == "primitive":
                m.ig.add_action("boom")
                assert m.run().outcome is Outcome.FAILED
            else:
                m.run()
                raise KeyError("user code failed")

    if raised is None:
        inside()
    else:
        with pytest.raises(raised):
            inside()
    assert journal[-2:] == ["library.shutdown", "memory.shutdown"]


def test_library_setup_failure_shuts_both_down_and_runs_nothing(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path, library_kw={"fail_setup": True})
    with pytest.raises(LifecycleError, match="setup failed: HookedLibrary: ConnectionError: "
                                             "robot unreachable") as caught:
        m.run()
    assert isinstance(caught.value.__cause__, ConnectionError)
    assert journal == ["memory.setup", "library.setup", "library.shutdown", "memory.shutdown"]
    m.shutdown()  # nothing is left set up
    assert len(journal) == 4


def test_memory_setup_failure_never_sets_up_the_library(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path, memory_kw={"fail_setup": True})
    with pytest.raises(LifecycleError, match="HookedMemory: OSError: no camera"):
        m.run()
    assert journal == ["memory.setup", "memory.shutdown"]


def test_every_shutdown_runs_when_one_fails_and_the_failures_are_named(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path, memory_kw={"fail_shutdown": True},
                library_kw={"fail_shutdown": True})
    m.run()
    with pytest.raises(LifecycleError) as caught:
        m.shutdown()
    assert journal[-2:] == ["library.shutdown", "memory.shutdown"]
    assert [type(obj).__name__ for obj, _ in caught.value.failures] == ["HookedLibrary",
                                                                         "HookedMemory"]
    assert "library stuck" in str(caught.value) and "memory stuck" in str(caught.value)


def test_a_failing_shutdown_does_not_hide_the_error_that_ended_the_block(tmp_path):
    m = manager(Journal(), tmp_path, library_kw={"fail_shutdown": True})
    with pytest.raises(KeyError, match="the real problem"), m:
        m.run()
        raise KeyError("the real problem")


def test_swapped_in_library_is_set_up_at_the_next_run_and_shut_down_with_the_rest(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path)
    m.run()
    second = HookedLibrary(Journal())
    m.set_library(second)
    m.run()
    assert second.journal == ["library.setup", "run:a"]
    m.shutdown()
    assert second.journal[-1] == "library.shutdown"
    assert journal[-2:] == ["library.shutdown", "memory.shutdown"]


def test_thesis_style_objects_without_hooks_run_unchanged(tmp_path):
    class PlainMemory:  # any object is a memory
        def __init__(self):
            self.info = {}

        def set(self, key, value):
            self.info[key] = value

    lib = ExamplePrimitiveLibrary()
    memory = PlainMemory()
    with Manager(library=lib, memory=memory, ig_dir=tmp_path) as m:
        m.create_new_ig()
        m.ig.add_action("fun_set", args=["count", 5])
        assert m.run().ok
    assert memory.info == {"count": 5}
    assert not isinstance(memory, Lifecycle) and isinstance(lib, Lifecycle)
    assert queued_graph(memory) is None


def test_lifecycles_skip_objects_without_hooks_and_set_up_each_once():
    journal = Journal()
    memory = HookedMemory(journal)
    lifecycles = Lifecycles()
    lifecycles.setup([None, object(), memory, memory], SetupContext())
    lifecycles.setup([memory], SetupContext())
    assert journal == ["memory.setup"] and lifecycles.started == [memory]
    lifecycles.shutdown()
    assert journal == ["memory.setup", "memory.shutdown"] and lifecycles.started == []


# --- one outcome --------------------------------------------------------------------------
def test_one_outcome_enum_for_core_wire_and_nodes():
    assert executor_module.Outcome is Outcome  # the executor re-exports it
    assert [o.value for o in Outcome] == ["completed", "halted", "cancelled", "failed", "rejected"]
    assert typing.get_args(RunOutcomeName) == tuple(o.value for o in Outcome)
    assert [o for o in Outcome if o.ok] == [Outcome.COMPLETED, Outcome.HALTED]


@pytest.mark.parametrize("outcome", list(Outcome))
def test_every_outcome_travels_in_an_executor_status(outcome):
    body = {"state": "idle", "seq": 1, "last_outcome": outcome.value, "last_error": "why"}
    status = from_json(ExecutorStatus, body)
    assert Outcome(status.last_outcome) is outcome
    assert ExecutorStatus(state="idle", seq=1, last_outcome=outcome, last_error="e").last_outcome \
        == outcome.value


def test_the_wire_refuses_an_outcome_outside_the_enum():
    with pytest.raises(SchemaError, match="last_outcome"):
        from_json(ExecutorStatus, {"state": "idle", "seq": 1, "last_outcome": "exploded"})
    with pytest.raises(ValueError, match="last_error"):
        ExecutorStatus(state="idle", seq=1, last_outcome=Outcome.FAILED)


# --- one primitive shape ------------------------------------------------------------------
def test_primitives_declare_their_shape():
    lib = ExamplePrimitiveLibrary()
    assert isinstance(lib, PrimitiveLibraryLike)
    for prim in lib.primitives():
        assert isinstance(prim, PrimitiveLike)
        assert prim.runs_graph is isinstance(prim, RunIgPrimitive)
    run_ig = lib.get(lib.run_ig_name)
    assert run_ig.runs_graph and run_ig.arity_text() == "0 to 1" and run_ig.accepts(1)
    assert not ActionPrimitive("x", lambda memory: None).runs_graph


def test_a_failing_swapped_in_library_leaves_the_memory_set_up(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path)
    m.run()
    broken = HookedLibrary(Journal(), fail_setup=True)
    m.set_library(broken)
    with pytest.raises(LifecycleError, match="robot unreachable"):
        m.run()
    assert broken.journal == ["library.setup", "library.shutdown"]
    assert "memory.shutdown" not in journal  # still set up: the Manager shuts it down later
    m.shutdown()
    assert journal[-2:] == ["library.shutdown", "memory.shutdown"]


def test_primitives_declare_whether_they_take_the_cancel_token():
    def cooperative(memory, seconds, *, token):
        token.wait(seconds)

    def plain(memory, token=None):  # positional: not the cancel token
        pass

    assert ActionPrimitive("drive", cooperative).takes_token
    assert ActionPrimitive("drive", cooperative).arity_text() == "1"
    assert not ActionPrimitive("plain", plain).takes_token
    assert not RunIgPrimitive().takes_token


def test_the_executor_reads_the_declared_token_flag_not_the_signature():
    """``Primitive.takes_token`` is the one source: a ``**kwargs`` wrapper declared to take the
    token gets it, and a function with a ``token`` keyword declared not to take it does not."""
    from taig_core import Executor, Graph, PrimitiveLibrary

    seen: list[object] = []

    def wrapper(memory, **kwargs):
        seen.append(type(kwargs.get("token")).__name__)

    def opted_out(memory, *, token="not given"):
        seen.append(token)

    wrapped = ActionPrimitive("wrapped", wrapper, takes_token=True)
    plain = ActionPrimitive("opted_out", opted_out, takes_token=False)
    assert wrapped.takes_token and not plain.takes_token
    assert ActionPrimitive("default", opted_out).takes_token  # read from the signature
    with pytest.raises(LibraryError, match="'deaf': takes_token=True, but its function has no"):
        ActionPrimitive("deaf", lambda memory: None, takes_token=True)
    g = Graph("g")
    g.add_action("wrapped")
    g.add_action("opted_out")
    result = Executor(PrimitiveLibrary([wrapped, plain]), DefaultMemory()).run(g)
    assert result.outcome is Outcome.COMPLETED
    assert seen == ["CancelToken", "not given"]


CLI_JOURNAL = Journal()


class CliMemory(HookedMemory):
    def __init__(self):
        super().__init__(CLI_JOURNAL)


class CliLibrary(HookedLibrary):
    def __init__(self):
        super().__init__(CLI_JOURNAL)


def test_taig_run_hosts_the_lifecycle_and_sets_up_nothing_for_an_invalid_graph(tmp_path, capsys):
    from taig_core.cli import main

    good = tmp_path / "good.listing"
    good.write_text("START GRAPH\nIF ready\n    note ``x''\nEND IF\nEND GRAPH\n")
    bad = tmp_path / "bad.listing"
    bad.write_text("START GRAPH\nno_such_primitive\nEND GRAPH\n")
    spec = ["--library", f"{__name__}:CliLibrary", "--memory", f"{__name__}:CliMemory"]
    CLI_JOURNAL.clear()
    assert main(["run", str(good), *spec]) == 0
    assert CLI_JOURNAL == ["memory.setup", "library.setup", "run:x", "library.shutdown",
                           "memory.shutdown"]
    CLI_JOURNAL.clear()
    assert main(["run", str(bad), *spec]) == 1
    assert CLI_JOURNAL == []


def test_an_invalid_graph_sets_nothing_up(tmp_path):
    journal = Journal()
    m = manager(journal, tmp_path)
    m.ig.add_action("no_such_primitive")
    with pytest.raises(ValidationError):
        m.run()
    assert journal == []
