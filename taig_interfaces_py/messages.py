"""The messages that cross process boundaries, as typed, frozen dataclasses.

Each message class has a ``TYPE`` (its name on the wire) and checks its own invariants in
``__post_init__``, so an instance is valid however it was made — by code or by
:func:`taig_interfaces_py.wire.decode`. Times are UNIX epoch seconds (``time.time()``): every
participant runs on one machine, so absolute deadlines need no clock negotiation.

Request/response pairs (:class:`PrimitiveCall`/:class:`PrimitiveResult`,
:class:`TextMatchRequest`/:class:`TextMatchResult`, :class:`RunRequest`/:class:`ExecutorStatus`)
carry a ``request_id`` chosen by the requester and echoed by the responder; a requester matches
answers by that id alone, so answers for other requesters (or for requests it gave up on) are
ignored. Each request carries an absolute ``deadline``; a responder that receives a request past
its deadline answers with an error instead of acting on it.
"""
from __future__ import annotations

import math
import re
import time
import uuid
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

from taig_core.outcome import Outcome

from .schema import JsonValue, check_json_value

PrimitiveKindName = Literal["action", "condition"]
ExecutorState = Literal["idle", "running", "halting"]
RunOutcomeName = Literal[tuple(outcome.value for outcome in Outcome)]  # type: ignore[valid-type]
"""The values of :class:`taig_core.Outcome` (the one outcome set), as the wire spells them."""
TextOp = Literal["match", "parse_args", "describe"]
CallOp = Literal["call", "get_queued_ig", "cancel"]

_IDENT = re.compile(r"^[A-Za-z0-9_.:/\-]{1,200}$")
_REPLY_TO = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*){0,7}$")


def new_request_id(prefix: str = "") -> str:
    """A fresh, unique correlation id (``prefix`` helps when reading logs)."""
    return f"{prefix}{uuid.uuid4().hex}"


def deadline_in(seconds: float) -> float:
    """The absolute deadline ``seconds`` from now."""
    return time.time() + seconds


def _require(condition: bool, problem: str) -> None:
    if not condition:
        raise ValueError(problem)


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


def _check_id(value: str, what: str) -> None:
    _require(isinstance(value, str) and _IDENT.match(value) is not None,
             f"{what} must be 1-200 characters of letters, digits and _.:/- (got {value!r})")


def _check_reply_to(value: str) -> None:
    _require(isinstance(value, str) and (value == "" or (
        len(value) <= 200 and _REPLY_TO.match(value) is not None)),
        "reply_to must be '' or a relative ROS name of at most 8 tokens (letters, digits, _; "
        f"each token starting with a letter), got {value!r}")


def _check_text(value: str | None, what: str, allow_none: bool = True) -> None:
    if value is None:
        _require(allow_none, f"{what} is required")
        return
    _require(isinstance(value, str), f"{what} must be a string")


def _freeze_args(obj: Any, name: str) -> None:
    value = getattr(obj, name)
    _require(isinstance(value, (list, tuple)), f"{name} must be a list")
    _set(obj, name, tuple(check_json_value(list(value), name)))


class Message:
    """Base of every wire message; ``TYPE`` is the message's name in the envelope."""

    TYPE: ClassVar[str] = ""


# ----------------------------------------------------------------------------- library description


@dataclass(frozen=True)
class ParameterSpec(Message):
    """How many arguments a primitive takes (``max_args`` None = unbounded) and their names."""

    TYPE: ClassVar[str] = "parameter_spec"
    min_args: int = 0
    max_args: int | None = 0
    names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        _require(self.min_args >= 0, "min_args must be >= 0")
        _require(self.max_args is None or self.max_args >= self.min_args,
                 "max_args must be >= min_args (or null for unbounded)")
        _set(self, "names", tuple(self.names))
        _require(all(isinstance(n, str) for n in self.names), "names must be strings")

    def accepts(self, n_args: int) -> bool:
        """True when a call with ``n_args`` arguments fits."""
        return n_args >= self.min_args and (self.max_args is None or n_args <= self.max_args)


@dataclass(frozen=True)
class PrimitiveDescription(Message):
    """One primitive of a served library.

    ``match_pattern``/``argparse_pattern`` hold the regex source (with ``*_flags``, the ``re``
    flags) when the primitive was given a regex; when it was given a function instead, the
    pattern is null and ``has_match``/``has_argparse`` say the function exists (a client asks the
    server to run it: see :class:`TextMatchRequest`). ``parsed_description`` is the
    paramDescFn template when it is a ``%`` string; ``has_parsed_description`` is true when a
    function (or template) exists. ``runs_graph`` marks the built-in ``run_ig``.
    """

    TYPE: ClassVar[str] = "primitive_description"
    pid: str
    kind: PrimitiveKindName
    name: str
    description: str = ""
    parameters: ParameterSpec = field(default_factory=ParameterSpec)
    match_pattern: str | None = None
    match_flags: int = 0
    argparse_pattern: str | None = None
    argparse_flags: int = 0
    parsed_description: str | None = None
    has_match: bool = False
    has_argparse: bool = False
    has_parsed_description: bool = False
    runs_graph: bool = False

    def __post_init__(self) -> None:
        _require(isinstance(self.pid, str) and self.pid.strip() != "", "pid must be a non-empty string")
        _require(self.match_pattern is None or self.has_match,
                 "has_match must be true when match_pattern is given")
        _require(self.argparse_pattern is None or self.has_argparse,
                 "has_argparse must be true when argparse_pattern is given")
        _require(self.parsed_description is None or self.has_parsed_description,
                 "has_parsed_description must be true when parsed_description is given")
        for what in ("match", "argparse"):
            pattern = getattr(self, f"{what}_pattern")
            if pattern is not None:
                try:
                    re.compile(pattern, getattr(self, f"{what}_flags"))
                except (re.error, ValueError, TypeError) as exc:
                    raise ValueError(f"{what}_pattern {pattern!r} is not a valid regex: {exc}") from exc


@dataclass(frozen=True)
class LibraryDescription(Message):
    """What a primitive server serves: its library's primitives, in library order.

    ``instance_id`` changes every time a server starts, so a client notices a restart.
    """

    TYPE: ClassVar[str] = "library_description"
    library: str
    server: str
    instance_id: str
    run_ig_name: str = "run_ig"
    memory: str = ""
    primitives: tuple[PrimitiveDescription, ...] = ()
    stamp: float = field(default_factory=time.time)

    def __post_init__(self) -> None:
        _set(self, "primitives", tuple(self.primitives))
        _check_id(self.instance_id, "instance_id")
        seen: set[str] = set()
        for prim in self.primitives:
            _require(isinstance(prim, PrimitiveDescription), "primitives must be descriptions")
            _require(prim.pid not in seen, f"duplicate primitive id {prim.pid!r}")
            seen.add(prim.pid)

    def get(self, pid: str) -> PrimitiveDescription | None:
        """The description of ``pid``, or None."""
        for prim in self.primitives:
            if prim.pid == pid:
                return prim
        return None


# ----------------------------------------------------------------------------- primitive calls


@dataclass(frozen=True)
class PrimitiveCall(Message):
    """Ask a primitive server to call primitive ``pid`` with ``args`` on its memory.

    ``op`` is ``call`` for a primitive call, ``get_queued_ig`` to read the graph name queued
    in the server's memory (what an argument-less ``run_ig`` runs; ``pid`` is ignored then), or
    ``cancel``: fire the cancel token of the running call whose id is ``request_id`` (the caller
    halted, was cancelled or gave up); the call's own result then answers it.

    ``server_instance``, when given, addresses one server instance (the ``instance_id`` of the
    description the caller follows): another server in the same namespace does not act on it.

    ``reply_to`` names the caller (a relative ROS name, e.g. ``fleet/executor``): the result goes
    to the caller's own topic, ``library/result/<reply_to>`` under the server's namespace
    (:func:`taig_interfaces_py.names.reply_topic`), so no other client wakes for it; ``''``
    answers on the shared ``library/result``.
    """

    TYPE: ClassVar[str] = "primitive_call"
    request_id: str
    pid: str
    args: tuple[JsonValue, ...] = ()
    deadline: float = 0.0
    op: CallOp = "call"
    server_instance: str = ""
    reply_to: str = ""

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _check_reply_to(self.reply_to)
        _require(isinstance(self.pid, str), "pid must be a string")
        _require(self.op != "call" or self.pid.strip() != "", "pid must be non-empty for a call")
        _freeze_args(self, "args")
        _require(self.deadline > 0, "deadline must be a positive UNIX time")


@dataclass(frozen=True)
class PrimitiveResult(Message):
    """The answer to a :class:`PrimitiveCall`: ``ok`` with ``value``, or not ``ok`` with ``error``.

    ``value`` is the primitive's return value when it is JSON; otherwise its ``repr``.
    """

    TYPE: ClassVar[str] = "primitive_result"
    request_id: str
    ok: bool
    value: JsonValue = None
    error: str | None = None
    pid: str = ""
    server_instance: str = ""
    duration: float = 0.0

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _require(self.ok or bool(self.error), "a failed result must carry an error")
        _require(not self.ok or self.error is None, "a successful result carries no error")
        _set(self, "value", check_json_value(self.value, "value"))


@dataclass(frozen=True)
class TextMatchRequest(Message):
    """Ask a server to run a primitive's match, argparse or parameterised-description function.

    ``match`` and ``parse_args`` read ``text``; ``describe`` reads ``args``. ``reply_to`` names
    the caller as in :class:`PrimitiveCall` (answers on ``library/match_result/<reply_to>``).
    """

    TYPE: ClassVar[str] = "text_match_request"
    request_id: str
    op: TextOp
    pid: str
    text: str = ""
    args: tuple[JsonValue, ...] = ()
    deadline: float = 0.0
    reply_to: str = ""

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _check_reply_to(self.reply_to)
        _require(isinstance(self.pid, str) and self.pid.strip() != "", "pid must be non-empty")
        _freeze_args(self, "args")
        _require(self.deadline > 0, "deadline must be a positive UNIX time")


@dataclass(frozen=True)
class TextMatchResult(Message):
    """The answer to a :class:`TextMatchRequest`: ``matched`` (match), ``args`` (parse_args) or
    ``text`` (describe) when ``ok``; ``error`` otherwise."""

    TYPE: ClassVar[str] = "text_match_result"
    request_id: str
    ok: bool
    matched: bool = False
    args: tuple[str, ...] = ()
    text: str = ""
    error: str | None = None

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _require(self.ok or bool(self.error), "a failed result must carry an error")
        _set(self, "args", tuple(self.args))


# ----------------------------------------------------------------------------- executor


@dataclass(frozen=True)
class RunRequest(Message):
    """Ask the executor to run a graph: by ``graph`` name (looked up in its graph_dir) or inline
    (``graph_text``, YAML or JSON of the graph file format). Exactly one of the two is given.

    The executor's :class:`ExecutorStatus` echoes ``request_id`` while the run goes and when it
    ends (``last_run_id``), which is how a requester learns the outcome.
    """

    TYPE: ClassVar[str] = "run_request"
    request_id: str
    graph: str | None = None
    graph_text: str | None = None
    source: str = ""

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _require((self.graph is None) != (self.graph_text is None),
                 "give exactly one of graph (a name) and graph_text (an inline graph)")
        _require(self.graph is None or self.graph.strip() != "", "graph name must be non-empty")
        _require(self.graph_text is None or self.graph_text.strip() != "",
                 "graph_text must be non-empty")


@dataclass(frozen=True)
class RunAnswer(Message):
    """The executor's one answer to each :class:`RunRequest`: ``accepted`` (it will run; its end
    is reported in :class:`ExecutorStatus` under the same ``request_id``) or refused with
    ``reason``. ``graph`` is the requested graph name (``"inline"`` for graph text)."""

    TYPE: ClassVar[str] = "run_answer"
    request_id: str
    accepted: bool
    graph: str = ""
    reason: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        _check_id(self.request_id, "request_id")
        _require(self.accepted or bool(self.reason), "a refusal must carry its reason")


@dataclass(frozen=True)
class ExecutionEvent(Message):
    """One step of a run, as the executor's observers saw it (see ``taig_core.ExecutionEvent``).

    ``kind`` is the core's event kind value (``graph_started``, ``node_finished``, ...);
    ``result`` is a condition's value after negation, or the outcome on ``graph_finished``.
    """

    TYPE: ClassVar[str] = "execution_event"
    run_id: str
    seq: int
    kind: str
    graph: str
    depth: int = 0
    node_index: int | None = None
    node_type: str | None = None
    pid: str | None = None
    args: tuple[JsonValue, ...] = ()
    result: JsonValue = None
    message: str = ""
    robot: str = ""
    stamp: float = field(default_factory=time.time)

    def __post_init__(self) -> None:
        _check_id(self.run_id, "run_id")
        _require(self.seq >= 0, "seq must be >= 0")
        _require(re.match(r"^[a-z_]{1,40}$", self.kind or "") is not None,
                 f"kind must be a lower-case event name, got {self.kind!r}")
        _require(self.depth >= 0, "depth must be >= 0")
        _freeze_args(self, "args")
        _set(self, "result", check_json_value(self.result, "result"))


MAX_BATCH_EVENTS = 500
"""Most events one :class:`EventBatch` carries."""


@dataclass(frozen=True)
class EventBatch(Message):
    """Consecutive :class:`ExecutionEvent` s in one envelope, in the order they happened.

    The executor's outbox packs the events that queued up since its last publish, so a flood of
    steps is a few hundred messages a second instead of thousands (a Python subscriber takes
    each ROS message at a cost of tens of microseconds). Read either form with
    :func:`taig_interfaces_py.wire.unbatch`.
    """

    TYPE: ClassVar[str] = "execution_event_batch"
    events: tuple[ExecutionEvent, ...]

    def __post_init__(self) -> None:
        _set(self, "events", tuple(self.events))
        _require(0 < len(self.events) <= MAX_BATCH_EVENTS,
                 f"a batch holds 1 to {MAX_BATCH_EVENTS} events (got {len(self.events)})")
        _require(all(isinstance(e, ExecutionEvent) for e in self.events),
                 "a batch holds execution events only")


@dataclass(frozen=True)
class ExecutorStatus(Message):
    """The executor's state, republished (latched) on every change.

    While ``running``: ``graph``, ``run_id``, and the current ``node_index``/``pid``. After a run
    or a refusal: ``last_run_id``, ``last_graph``, ``last_outcome`` and ``last_error``.
    ``robot`` is the selected library target (``/pepper`` or ``python:module:Class``) and
    ``library`` that library's name. ``seq`` grows with every status.
    """

    TYPE: ClassVar[str] = "executor_status"
    state: ExecutorState
    seq: int
    robot: str = ""
    library: str = ""
    graph: str | None = None
    run_id: str | None = None
    node_index: int | None = None
    pid: str | None = None
    last_run_id: str | None = None
    last_graph: str | None = None
    last_outcome: RunOutcomeName | None = None
    last_error: str | None = None
    last_steps: int = 0
    stamp: float = field(default_factory=time.time)

    def __post_init__(self) -> None:
        _require(self.seq >= 0, "seq must be >= 0")
        _require(self.state == "idle" or self.run_id is not None, "a running status needs a run_id")
        _require(self.last_outcome != Outcome.FAILED or bool(self.last_error),
                 "a failed outcome must carry last_error")


# ----------------------------------------------------------------------------- memory snapshot


@dataclass(frozen=True)
class MemorySnapshot(Message):
    """A summary of a primitive server's memory: its public attributes, each as JSON.

    ``values`` maps attribute names to JSON values the publisher has already summarised (long
    lists, arrays and strings shortened, with a note saying what was left out); ``truncated``
    is true when attributes were left out to keep the message small. ``seq`` grows with every
    snapshot of one server instance.
    """

    TYPE: ClassVar[str] = "memory_snapshot"
    server: str
    memory: str
    seq: int
    values: dict[str, JsonValue] = field(default_factory=dict)
    truncated: bool = False
    stamp: float = field(default_factory=time.time)

    def __post_init__(self) -> None:
        _require(self.seq >= 0, "seq must be >= 0")
        _require(isinstance(self.values, dict) and all(isinstance(k, str) for k in self.values),
                 "values must map attribute names to JSON values")
        _set(self, "values", check_json_value(dict(self.values), "values"))


# ----------------------------------------------------------------------------- GPSR frame


FRAME_PARAMETER_KEYS = frozenset({
    "object", "category", "room", "placement", "beacon", "destination", "name", "gesture",
    "pose", "gender", "obj_property", "person_attr", "talk", "question", "clothes"})
"""The parameter names a frame may use (in ``parameters``, ``missing`` and ``unexpected``)."""
FRAME_ANSWER_KEY = "answer"
"""The extra parameter of the ``question`` frame only: the answer to the matched question."""


@dataclass(frozen=True)
class Frame(Message):
    """A parsed spoken command (thesis §4.2.2), as the speech module publishes it.

    ``frame`` identifies the command (e.g. ``findobjcatextreme``), or is null when the text
    matched nothing; ``raw`` is the heard text, ``parameters`` maps parameter names to values.
    ``incomplete`` is true when parsing hit errors; then, and only then, ``missing`` (parameter
    names absent from the sentence) and/or ``unexpected`` (parameters whose values have the
    wrong type) are populated. Keys come from :data:`FRAME_PARAMETER_KEYS`; the ``question``
    frame may add :data:`FRAME_ANSWER_KEY` to its parameters. A null frame has no parameters.
    """

    TYPE: ClassVar[str] = "frame"
    frame: str | None
    raw: str = ""
    parameters: dict[str, str] = field(default_factory=dict)
    incomplete: bool = False
    missing: tuple[str, ...] = ()
    unexpected: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        _require(self.frame is None or (isinstance(self.frame, str) and self.frame.strip() != ""),
                 "frame must be non-empty (or null: matched nothing)")
        _require(isinstance(self.raw, str), "raw must be a string")
        _set(self, "missing", tuple(self.missing))
        _set(self, "parameters", dict(self.parameters))
        _set(self, "unexpected", dict(self.unexpected))
        for name, mapping in (("parameters", self.parameters), ("unexpected", self.unexpected)):
            _require(all(isinstance(k, str) and isinstance(v, str) for k, v in mapping.items()),
                     f"{name} must map strings to strings")
        _require(all(isinstance(k, str) for k in self.missing), "missing must list strings")
        if self.frame is None:
            _require(not (self.parameters or self.missing or self.unexpected or self.incomplete),
                     "a null frame has no parameters and is not incomplete")
            return
        allowed = FRAME_PARAMETER_KEYS | ({FRAME_ANSWER_KEY} if self.frame == "question" else set())
        for name, keys in (("parameters", self.parameters), ("missing", self.missing),
                           ("unexpected", self.unexpected)):
            unknown = sorted(set(keys) - allowed)
            _require(not unknown, f"{name} has unknown parameter names {unknown} (allowed: "
                                  f"{', '.join(sorted(allowed))})")
        _require(len(set(self.missing)) == len(self.missing), "missing lists a name twice")
        reported = set(self.parameters)
        for name, keys in (("missing", set(self.missing)), ("unexpected", set(self.unexpected))):
            both = sorted(reported & keys)
            _require(not both, f"{both} cannot be both in {name} and elsewhere")
            reported |= keys
        populated = bool(self.missing) or bool(self.unexpected)
        if self.incomplete:
            _require(populated, "an incomplete frame must list missing and/or unexpected parameters")
        else:
            _require(not populated, "a complete frame has no missing or unexpected parameters")


AUDIO_SAMPLE_RATE = 16000
"""Microphone audio on ``audio/in``: 16 kHz, mono, signed 16-bit little-endian samples (S16LE)."""
AUDIO_SAMPLE_FORMAT = "S16LE"
"""The sample format of ``audio/in``, as audio_common's ``AudioInfo.sample_format`` names it."""


@dataclass(frozen=True)
class Heard(Message):
    """One utterance the speech recogniser decoded from the microphone (thesis §4.2.2, §5.2).

    ``text`` is what it heard (lower case, words separated by single spaces); ``confidence`` in
    [0, 1]; ``grammar`` names the grammar that constrained the search (a frameset such as
    ``gpsr`` or ``yesno``, ``dialogue``, or ``open`` for the open-vocabulary fallback);
    ``open_vocabulary`` is true when no grammar covered the utterance. ``start``/``duration``
    place the utterance in the audio stream (seconds since the recogniser started);
    ``utterance_id`` is unique per recogniser. ``confirmed`` is true when a person confirmed a
    doubtful result ("Did you say …?" — "yes"), false for results published as heard.
    """

    TYPE: ClassVar[str] = "heard"
    text: str
    confidence: float
    grammar: str = "open"
    open_vocabulary: bool = False
    utterance_id: str = ""
    start: float = 0.0
    duration: float = 0.0
    confirmed: bool = False

    def __post_init__(self) -> None:
        _require(isinstance(self.text, str), "text must be a string")
        _require(isinstance(self.confidence, (int, float)) and 0.0 <= self.confidence <= 1.0,
                 "confidence must be a number in [0, 1]")
        _require(isinstance(self.grammar, str) and self.grammar.strip() != "",
                 "grammar must name the grammar used (or 'open')")
        _require(self.start >= 0 and self.duration >= 0, "start and duration must be >= 0")


# ----------------------------------------------------------------------------- GPSR house (sim)


def _check_vector(obj: Any, name: str, size: int = 3) -> None:
    value = getattr(obj, name)
    _require(isinstance(value, (list, tuple)) and len(value) == size
             and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                     and math.isfinite(v) for v in value),
             f"{name} must be {size} finite numbers (got {value!r})")
    _set(obj, name, tuple(float(v) for v in value))


def _check_name(value: Any, what: str) -> None:
    _require(isinstance(value, str) and value.strip() != "", f"{what} must be a non-empty string")


def _check_object(obj: Any) -> None:
    """An object's ``name`` and ``category`` are non-empty, ``position`` three finite numbers,
    ``size`` three positive ones and ``mass`` positive."""
    _check_name(obj.name, "name")
    _check_name(obj.category, "category")
    _check_vector(obj, "position")
    _check_vector(obj, "size")
    _require(all(v > 0 for v in obj.size), "size must be positive")
    _require(isinstance(obj.mass, (int, float)) and math.isfinite(obj.mass) and obj.mass > 0,
             "mass must be positive")


def _check_person(obj: Any, names: tuple[str, ...]) -> None:
    """A person's ``names`` fields are non-empty strings, ``gesture`` one or null, and
    ``position`` three finite numbers."""
    for what in names:
        _check_name(getattr(obj, what), what)
    _require(obj.gesture is None or (isinstance(obj.gesture, str) and obj.gesture != ""),
             "gesture must be a non-empty string or null")
    _check_vector(obj, "position")


def _check_clothes(obj: Any) -> None:
    """A person's ``shirt_colour`` (the colour of their clothes) and ``clothes`` (their type)
    are non-empty strings or null, and a type comes with a colour."""
    for what in ("shirt_colour", "clothes"):
        value = getattr(obj, what)
        _require(value is None or (isinstance(value, str) and value.strip() != ""),
                 f"{what} must be a non-empty string or null")
    _require(obj.clothes is None or obj.shirt_colour is not None,
             "clothes (a type) needs a shirt_colour (their colour)")


@dataclass(frozen=True)
class DetectedObject(Message):
    """An object the camera detector saw: its class (``name``, ``category``), the position
    estimated from the depth of its pixels, and the map's ``size`` (x, y, z extents, m) and
    ``mass`` (kg) for its class."""

    TYPE: ClassVar[str] = "detected_object"
    name: str
    category: str
    position: tuple[float, ...]
    size: tuple[float, ...]
    mass: float

    def __post_init__(self) -> None:
        _check_object(self)


@dataclass(frozen=True)
class DetectedPerson(Message):
    """A person the camera detector saw, with what attribute classifiers read of them — never
    their name (that is learned by asking). ``key`` is the simulator's handle for the body (a
    stable id to tell two sightings apart), not something a real detector gives."""

    TYPE: ClassVar[str] = "detected_person"
    key: str
    gender: str
    pose: str
    gesture: str | None
    shirt_colour: str | None
    """The colour of the clothes they wear (the field keeps its first name); null: none read."""
    position: tuple[float, ...]
    clothes: str | None = None
    """The type of the clothes they wear (``shirt``, ``t shirt``, ``jacket``); null: none read,
    and always null when no colour is read."""

    def __post_init__(self) -> None:
        _check_person(self, ("key", "gender", "pose"))
        _check_clothes(self)


@dataclass(frozen=True)
class Detections(Message):
    """One frame of the house's camera detector (``camera/detections``): what the camera of a
    robot at ``pose`` (x, y, yaw in the house frame) saw at sim time ``stamp`` (seconds)."""

    TYPE: ClassVar[str] = "detections"
    stamp: float
    pose: tuple[float, ...]
    objects: tuple[DetectedObject, ...] = ()
    people: tuple[DetectedPerson, ...] = ()

    def __post_init__(self) -> None:
        _require(math.isfinite(self.stamp) and self.stamp >= 0, "stamp must be a sim time >= 0")
        _check_vector(self, "pose")
        _set(self, "objects", tuple(self.objects))
        _set(self, "people", tuple(self.people))
        _require(all(isinstance(o, DetectedObject) for o in self.objects),
                 "objects must be detected objects")
        _require(all(isinstance(q, DetectedPerson) for q in self.people),
                 "people must be detected people")


@dataclass(frozen=True)
class HouseObject(Message):
    """The truth of one object of the house: its class, the placement it lies on and that
    placement's room (both null when it lies on no placement), where it is, and the map's
    size and mass."""

    TYPE: ClassVar[str] = "house_object"
    name: str
    category: str
    placement: str | None
    room: str | None
    position: tuple[float, ...]
    size: tuple[float, ...]
    mass: float

    def __post_init__(self) -> None:
        _check_object(self)
        _require((self.placement is None) == (self.room is None),
                 "placement and room are given together (or both null)")


@dataclass(frozen=True)
class HousePerson(Message):
    """The truth of one person of the house: name, the map location they are at (their beacon,
    or a room when they are at no location), its room, where they are, what they look like, and
    whether they are following the robot."""

    TYPE: ClassVar[str] = "house_person"
    name: str
    location: str
    room: str
    position: tuple[float, ...]
    gender: str
    pose: str
    gesture: str | None
    shirt_colour: str | None
    """The colour of the clothes they wear (null: none listed)."""
    following: bool = False
    clothes: str | None = None
    """The type of the clothes they wear (null: none listed; always null without a colour)."""

    def __post_init__(self) -> None:
        _check_person(self, ("name", "location", "room", "gender", "pose"))
        _check_clothes(self)


@dataclass(frozen=True)
class HouseTruth(Message):
    """The house's ground truth (``sim/house_truth``, latched, republished on every change),
    FOR SCORING ONLY: the robot's pose and room, every object, every person, the map's
    location -> room table (``rooms``) and the room of the designated start (``start_room``).
    ``held`` maps what people carry for the robot (an object, or the operator's own object)
    to who carries it (a person's name, or ``operator``); a carried object lies on no placement.
    ``operator_room`` is where the operator is (null: at the start), ``operator_object`` the
    placement the operator's own object was put on (null: not put down); ``spoken_to`` who
    heard each line the robot said to a person.
    ``seq`` grows with every change; ``stamp`` is sim time (seconds)."""

    TYPE: ClassVar[str] = "house_truth"
    seq: int
    stamp: float
    robot_pose: tuple[float, ...]
    robot_room: str | None
    start_room: str
    rooms: dict[str, str] = field(default_factory=dict)
    objects: tuple[HouseObject, ...] = ()
    people: tuple[HousePerson, ...] = ()
    held: dict[str, str] = field(default_factory=dict)
    operator_room: str | None = None
    operator_object: str | None = None
    spoken_to: tuple[str, ...] = ()
    """Who heard each line the robot said to a person (the one it faced within hearing
    range), in order since the house started: a referee checks the robot spoke to the person
    a command described."""

    def __post_init__(self) -> None:
        _require(isinstance(self.seq, int) and self.seq >= 0, "seq must be >= 0")
        _set(self, "spoken_to", tuple(self.spoken_to))
        for name in self.spoken_to:
            _check_name(name, "spoken_to entry")
        _require(math.isfinite(self.stamp) and self.stamp >= 0, "stamp must be a sim time >= 0")
        _check_vector(self, "robot_pose")
        _check_name(self.start_room, "start_room")
        _require(isinstance(self.rooms, dict) and all(
            isinstance(k, str) and isinstance(v, str) for k, v in self.rooms.items()),
            "rooms must map location names to room names")
        _set(self, "rooms", dict(self.rooms))
        _set(self, "objects", tuple(self.objects))
        _set(self, "people", tuple(self.people))
        _require(all(isinstance(o, HouseObject) for o in self.objects),
                 "objects must be house objects")
        _require(all(isinstance(q, HousePerson) for q in self.people),
                 "people must be house people")
        for what, items in (("object", self.objects), ("person", self.people)):
            names = [i.name for i in items]
            twice = sorted({n for n in names if names.count(n) > 1})
            _require(not twice, f"{what} names must be unique (twice: {twice})")
        _require(isinstance(self.held, dict) and all(
            isinstance(k, str) and k and isinstance(v, str) and v for k, v in self.held.items()),
            "held must map objects to their holders (non-empty strings)")
        _set(self, "held", dict(self.held))
        lying = sorted(o.name for o in self.objects if o.name in self.held and o.placement)
        _require(not lying, f"a held object lies on no placement (held and placed: {lying})")
        for what in ("operator_room", "operator_object"):
            value = getattr(self, what)
            _require(value is None or (isinstance(value, str) and value.strip() != ""),
                     f"{what} must be a non-empty string or null")


MESSAGE_TYPES: tuple[type[Message], ...] = (
    LibraryDescription,
    PrimitiveCall,
    PrimitiveResult,
    TextMatchRequest,
    TextMatchResult,
    RunRequest,
    RunAnswer,
    ExecutionEvent,
    EventBatch,
    ExecutorStatus,
    Frame,
    Heard,
    MemorySnapshot,
    Detections,
    HouseTruth,
)
"""Every top-level message type (the ones that travel in an envelope)."""
