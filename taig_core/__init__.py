"""taig_core — the Memory–Library–Graph paradigm of Transferable Augmented Instruction Graphs.

Pure Python (stdlib + PyYAML): no ROS, no simulator, no learning code. The thesis's names
(``Manager``, ``BaseMemory``, ``BasePrimitiveLibrary``, ``ActionPrimitive``,
``ConditionalPrimitive``, ``InteractiveManager``, ``BuilderPhrases`` ...) are all importable
from here, beside typed modern ones (``Graph``, ``Executor``, ``GraphStore``, ``validate``).
See ``docs/semantics.md`` for the execution rules.
"""
from .blocks import Block, NodeForm, Role, UnknownNodeType, register_block, unregister_block
from .cancel import CancelToken, PrimitiveCancelled, current_token
from .errors import (
    GraphFormatError,
    GraphNameError,
    GraphNotFoundError,
    GraphStructureError,
    LibraryError,
    PrimitiveError,
    TaigError,
    ValidationError,
)
from .events import EventKind, ExecutionEvent, Observer, TraceRecorder
from .example_library import ExamplePrimitiveLibrary
from .executor import Executor, RunResult
from .formats import (
    SCHEMA_VERSION,
    atomic_write_text,
    graph_from_dict,
    graph_from_json,
    graph_from_listing,
    graph_from_yaml,
    graph_to_dict,
    graph_to_json,
    graph_to_listing,
    graph_to_yaml,
    load_graph,
    save_graph,
)
from .interactive import GraphRunner, IMState, InteractiveManager, LocalGraphRunner
from .library import (
    RUN_IG_PID,
    BasePrimitiveLibrary,
    PrimitiveLibrary,
    PrimitiveLibraryLike,
    PrimitiveLike,
    RunIgPrimitive,
)
from .lifecycle import Lifecycle, LifecycleError, SetupContext
from .loading import import_object, instantiate, load_library
from .manager import Manager
from .memory import BaseMemory, DefaultMemory, memory_name, queued_graph
from .model import CompiledGraph, Graph, Node, NodeType, compile_graph
from .outcome import Outcome
from .phrases import BuilderPhrases, normalize_utterance
from .primitives import ActionPrimitive, ConditionalPrimitive, Primitive, PrimitiveKind
from .render import dot_available, graph_to_dot, render_graph
from .store import GraphStore, normalize_graph_name
from .validation import Problem, validate

InstructionGraph = Graph

__all__ = [name for name in dir() if not name.startswith("_")]
