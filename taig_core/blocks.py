"""The block registry: every kind of block is one class, registered in one table.

The :class:`Node` lives here too: a node is valid when the block owning its type says so.

A *block kind* (ACTION; IF / ELSE / END_IF; WHILE / END_WHILE; or one you add) is a subclass of
:class:`Block`. The class declares the node types it owns (:class:`NodeForm`: opener, middle,
closer or leaf; what the node refers to; how files spell it) and owns every rule about them:

==================  ===========================================================================
rule                where
==================  ===========================================================================
node shape          :class:`NodeForm` fields, :meth:`Block.check_node` (extra argument rules)
compile rule        :meth:`Block.open` / :meth:`Block.middle` / :meth:`Block.close` /
                    :meth:`Block.expected` (used by :func:`taig_core.compiler.compile_nodes`)
execution           :meth:`Block.execute` (given the executor's run API)
description         :meth:`Block.describe` ("show me", the step list of the dialogue)
dialogue words      :attr:`Block.words` / :meth:`Block.words_for`, :meth:`Block.args_from_words`
file form           :meth:`Block.to_listing`, :meth:`Block.node_to_dict` (YAML and JSON);
                    reading is driven by the :class:`NodeForm` data
DOT rendering       :meth:`Block.render`
==================  ===========================================================================

:func:`register_block` adds a class to the table (:func:`unregister_block` takes it out again,
for tests and plug-ins); :func:`node_spec` and :func:`spec_for_spelling` are the lookups every
dispatch site uses, and they raise :class:`UnknownNodeType` — never a default — for a type no
block owns. The thesis's node types stay members of :class:`NodeType`; a registered block's
node types become members too (``NodeType("REPEAT")``), so ``node.type.value`` and
``node.type is NodeType.IF`` keep working everywhere.

Design notes. Chosen: one class per block kind holding *classmethods* for node-level rules and
*instance* methods for the compiled block, so a kind is one place to read; the executor, the
writer and the renderer hand a block their small public APIs (duck-typed, no imports back),
which keeps this module at the bottom of the core. The ACTION step has a fast path inside the executor's
sequence loop (a plain primitive, nobody observing) — the same call :meth:`ActionBlock.execute`
makes, inlined because it is most of every graph. Dropped: a visitor per concern (compile,
run, render, describe each with a branch per type) — that is the seven-module spread this
replaces; and a closed-enum ``NodeType`` with a separate string type for plug-in kinds — every
reader of ``node.type`` would then need two code paths. Extending the enum uses the documented
``_missing_`` hook with members created here, not a private API of ``enum``'s.
"""
from __future__ import annotations

import enum
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, ClassVar

from .errors import GraphStructureError, TaigError
from .primitives import PrimitiveKind


class UnknownNodeType(TaigError, ValueError):
    """A node type that no registered block owns."""


class Role(str, enum.Enum):
    """Where a node type stands in its block."""

    LEAF = "leaf"  # a block of one node (ACTION)
    OPEN = "open"  # opens a block (IF, WHILE)
    MIDDLE = "middle"  # splits an open block (ELSE)
    CLOSE = "close"  # closes it (END_IF, END_WHILE)


@dataclass(frozen=True)
class NodeForm:
    """One node type a block owns.

    ``primitive`` is the kind of primitive the node's pid names (None: the node has no pid);
    ``takes_args`` says whether it carries arguments (default: when it has a pid). ``listing``
    is how the thesis listing writes the type word(s) ("" for ACTION, whose lines are just the
    call); ``spellings`` are other names accepted when reading files, e.g. ``LOOP``.
    """

    name: str
    role: Role
    primitive: PrimitiveKind | None = None
    negatable: bool = False
    takes_args: bool | None = None
    listing: str | None = None
    spellings: tuple[str, ...] = ()

    @property
    def takes_primitive(self) -> bool:
        return self.primitive is not None

    @property
    def takes_condition(self) -> bool:
        return self.primitive is PrimitiveKind.CONDITION

    @property
    def carries_args(self) -> bool:
        return self.takes_primitive if self.takes_args is None else self.takes_args

    @property
    def listing_word(self) -> str:
        return self.name.replace("_", " ") if self.listing is None else self.listing


@dataclass(frozen=True)
class NodeSpec:
    """A registered node type: its form and the block class that owns it."""

    form: NodeForm
    block: type[Block]


class NodeType(str, enum.Enum):
    """The kinds of node in an instruction graph: the thesis's six, plus registered ones."""

    ACTION = "ACTION"
    IF = "IF"
    ELSE = "ELSE"
    END_IF = "END_IF"
    WHILE = "WHILE"
    END_WHILE = "END_WHILE"

    @classmethod
    def _missing_(cls, value: object) -> NodeType | None:
        return _EXTRA_TYPES.get(value) if isinstance(value, str) else None

    @property
    def spec(self) -> NodeSpec:
        """The registered form and block of this node type."""
        return node_spec(self)

    @property
    def takes_condition(self) -> bool:
        """True for the node types that evaluate a condition primitive (IF, WHILE)."""
        return node_spec(self).form.takes_condition

    @property
    def takes_primitive(self) -> bool:
        """True for the node types that refer to a primitive (ACTION, IF, WHILE)."""
        return node_spec(self).form.takes_primitive


_EXTRA_TYPES: dict[str, NodeType] = {}


def _spelling(text: str) -> str:
    return text.strip().upper().replace(" ", "_")


# --- the node ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Node:
    """One node: ``<id, type, pid, args, negate>`` (thesis Eq. 3.3).

    ``negate`` only has meaning on IF and WHILE nodes (and on a halt condition); it is kept
    False on every other node.
    """

    id: int
    type: NodeType
    pid: str | None = None
    args: tuple[Any, ...] = ()
    negate: bool = False

    def __post_init__(self) -> None:
        try:
            kind = NodeType(self.type)
        except ValueError:
            node_spec(str(self.type))  # raises UnknownNodeType, naming the known types
            raise
        object.__setattr__(self, "type", kind)
        object.__setattr__(self, "args", tuple(self.args))
        spec = node_spec(kind)
        form = spec.form
        if form.takes_primitive and not self.pid:
            raise ValueError(f"a {kind.value} node needs a primitive id")
        if not form.takes_primitive and self.pid is not None:
            raise ValueError(f"a {kind.value} node takes no primitive")
        if not form.carries_args and self.args:
            raise ValueError(f"a {kind.value} node takes no arguments")
        if self.negate and not form.negatable:
            object.__setattr__(self, "negate", False)
        spec.block.check_node(self)

    def describe(self) -> str:
        """A one-line human-readable form, e.g. ``WHILE NOT less ['count', 1]``."""
        head = "" if self.type is NodeType.ACTION else self.type.value.replace("_", " ")
        neg = "NOT " if self.negate else ""
        args = f" {list(self.args)}" if self.args else ""
        text = f"{head} {neg}{self.pid or ''}".strip() if self.pid else head
        return f"{text}{args}".strip()


# --- dialogue words ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Words:
    """How the dialogue says one node type: Builder Phrase keys, with the block's defaults.

    ``said`` names the pattern a speaker uses to add the node (matched whole, case-insensitively;
    a node that takes a primitive has groups ``cmd`` — the primitive's words — and, if negatable,
    ``neg``; other groups are the node's arguments). ``confirm`` names the words the Interactive
    Manager asks with (the ``<cond>`` of ``confirm_new_primitive``; ``<not>`` stands for the
    negation word and ``<args>`` for the arguments). A default of None: the Builder Phrases
    define the key (the thesis's blocks, Table B.1); for ``confirm``, the block's
    :meth:`Block.describe` is used.
    """

    said: str
    confirm: str
    pattern: str | None = None
    confirm_words: str | None = None


def _number_word(text: str) -> Any:
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    return text


# --- sequences ---------------------------------------------------------------------------------
@dataclass
class Sequence:
    """Steps (compiled blocks) run one after the other."""

    steps: list[Block] = field(default_factory=list)


# --- the base class ----------------------------------------------------------------------------
class Block:
    """One compiled block of a graph, and the rules of its kind (see the module docstring).

    Subclass it, declare ``kind`` and ``forms``, implement :meth:`execute` and :meth:`render`,
    and register the class with :func:`register_block`.
    """

    kind: ClassVar[str]
    """The block kind's name, e.g. ``"WHILE"``."""
    forms: ClassVar[tuple[NodeForm, ...]]
    """The node types this block owns: one LEAF, or one OPEN, any MIDDLEs and one CLOSE."""
    plain = False
    """True only for an ACTION bound to a plain primitive: the executor's fast path."""
    words: ClassVar[dict[str, Words] | None] = {}
    """The dialogue's words for each node type (by form name); a type not listed gets words
    made from its listing word (:meth:`words_for`). None: the block is said through its
    primitives' own words (ACTION)."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self.fn: Callable[..., Any] | None = None
        self.token_kw = False
        self.plain = False  # an instance attribute: the executor reads it for every step

    # --- node rules -------------------------------------------------------------------------
    @classmethod
    def check_node(cls, node: Node) -> None:
        """Raise ValueError when ``node`` breaks a rule beyond its form (the default: none)."""

    @classmethod
    def form(cls, name: str) -> NodeForm:
        """This block's form called ``name``."""
        for form in cls.forms:
            if form.name == name:
                return form
        raise UnknownNodeType(f"block {cls.kind} has no node type {name!r}")

    @classmethod
    def opener(cls) -> NodeForm:
        """The form that opens the block (or is it, for a leaf)."""
        return next(f for f in cls.forms if f.role in (Role.OPEN, Role.LEAF))

    # --- dialogue words ---------------------------------------------------------------------
    @classmethod
    def words_for(cls, name: str) -> Words:
        """The words for node type ``name``: the class's own, else "<listing word>" followed by
        the condition (``[not] <cmd>``) or the arguments, as the form takes them."""
        own = (cls.words or {}).get(name)
        if own is not None:
            return own
        form = cls.form(name)
        word = r"\s+".join(re.escape(w) for w in form.listing_word.lower().split())
        if form.takes_primitive:
            neg = r"(?P<neg>(?:not|don'?t) )?" if form.negatable else ""
            pattern = rf"{word} {neg}(?P<cmd>.+)"
        elif form.carries_args:
            pattern = rf"{word} (?P<args>.+)"
        else:
            pattern = word
        key = form.name.lower()
        return Words(f"h_{key}", f"cond_{key}", pattern)

    @classmethod
    def args_from_words(cls, name: str, match: re.Match) -> tuple[Any, ...]:
        """The arguments of a node of type ``name`` said as ``match`` (the default: the words of
        group ``args``, or else every group but ``cmd`` and ``neg``; numbers become numbers)."""
        groups = match.groupdict()
        if groups.get("args") is not None:
            return tuple(_number_word(w) for w in groups["args"].split())
        skip = {match.re.groupindex[g] for g in ("cmd", "neg") if g in match.re.groupindex}
        return tuple(_number_word(match.group(i).strip()) for i in range(1, len(match.groups()) + 1)
                     if i not in skip and match.group(i) is not None)

    # --- compile rule -----------------------------------------------------------------------
    def open(self) -> Sequence | None:
        """The sequence that the nodes after the opener go into (None for a leaf)."""
        return None

    def middle(self, node: Node, index: int) -> Sequence:
        """A MIDDLE node of this block at ``index``: the sequence the next nodes go into."""
        raise GraphStructureError(index, self.expected(), f"{node.type.value} is not allowed here")

    def close(self, node: Node, index: int) -> None:
        """The CLOSE node at ``index`` (the default accepts it)."""

    def expected(self) -> str:
        """What may come next to continue or close this block, for error messages."""
        names = [f.name for f in self.forms if f.role is Role.MIDDLE] + \
            [f.name for f in self.forms if f.role is Role.CLOSE]
        return " or ".join(names)

    def sequences(self) -> tuple[Sequence, ...]:
        """The block's child sequences, in order (for binding and validation)."""
        return ()

    # --- execution --------------------------------------------------------------------------
    def execute(self, run: Any, frame: Any) -> None:
        """Run the block. ``run`` is the :class:`~taig_core.executor.Executor`, whose block API
        is ``run.run_sequence(seq, frame)``, ``run.act(block, frame)`` (an action primitive),
        ``run.evaluate(block, frame) -> bool`` (a condition, negation applied),
        ``run.count(frame, node, result)`` (a step without a primitive), ``run.idle(frame,
        node)`` (wait one ``poll_period``) and ``run.check(frame, node)``; ``frame`` is the
        running graph, passed through unchanged. ``act``, ``evaluate`` and ``count`` check
        cancel and the halt condition first, so a block that goes through them is halted
        before each of its nodes, as the built-in blocks are."""
        raise NotImplementedError(f"block {self.kind} does not say how it runs")

    # --- description ------------------------------------------------------------------------
    @classmethod
    def describe(cls, node: Node, what: str) -> str:
        """``node`` in words; ``what`` is its primitive with arguments in words ("" if none)."""
        form = cls.form(node.type.value)
        if not form.takes_primitive:
            text = form.listing_word.lower()
            return f"{text} {' '.join(str(a) for a in node.args)}" if node.args else text
        neg = "not " if node.negate else ""
        return f"{form.listing_word.lower()} {neg}'{what}'"

    # --- file form --------------------------------------------------------------------------
    @classmethod
    def node_to_dict(cls, node: Node) -> dict[str, Any]:
        """The node as YAML/JSON data (``type`` plus the fields its form carries)."""
        form = cls.form(node.type.value)
        data: dict[str, Any] = {"type": form.name}
        if form.takes_primitive:
            data["pid"] = node.pid
        if form.carries_args:
            data["args"] = list(node.args)
        if form.negatable:
            data["negate"] = node.negate
        return data

    @classmethod
    def to_listing(cls, node: Node, format_args: Callable[[tuple[Any, ...]], str]) -> str:
        """The node's line in the thesis listing format (without indentation)."""
        form = cls.form(node.type.value)
        head = form.listing_word
        neg = "NOT " if node.negate else ""
        pid = node.pid or ""
        body = f"{neg}{pid}{format_args(node.args)}" if form.takes_primitive else \
            format_args(node.args).lstrip()
        return f"{head} {body}".strip() if head else body

    # --- DOT --------------------------------------------------------------------------------
    def render(self, dot: Any, entry: list[tuple[str, str]]) -> list[tuple[str, str]]:
        """Draw the block. ``dot`` is the renderer (``dot.enter(node, entry, shape=...)``,
        ``dot.edge(a, b, label, extra)``, ``dot.sequence(seq, entry)``, ``dot.cluster(label,
        colour)`` as a context manager); ``entry`` are the (node, edge label) pairs leading in.
        Returns the dangling exits."""
        raise NotImplementedError(f"block {self.kind} does not say how it is drawn")


# --- the built-in blocks -----------------------------------------------------------------------
class ActionBlock(Block):
    """ACTION: run one action primitive (or, for ``run_ig``, a nested graph)."""

    kind = "ACTION"
    forms = (NodeForm("ACTION", Role.LEAF, PrimitiveKind.ACTION, listing=""),)
    words = None  # said through the primitives' matchFn (thesis §5.1.1)

    def __init__(self, node: Node) -> None:
        super().__init__(node)
        self.nested = False
        self.args = node.args  # plain is set by the executor when binding: no token, not nested

    def execute(self, run: Any, frame: Any) -> None:
        run.act(self, frame)

    @classmethod
    def describe(cls, node: Node, what: str) -> str:
        return what

    @classmethod
    def to_listing(cls, node: Node, format_args: Callable[[tuple[Any, ...]], str]) -> str:
        return f"{node.pid}{format_args(node.args)}"

    def render(self, dot: Any, entry: list[tuple[str, str]]) -> list[tuple[str, str]]:
        return [(dot.enter(self.node, entry, shape="action"), "")]


class IfBlock(Block):
    """``IF cond`` then-branch ``[ELSE`` else-branch``] END_IF``."""

    kind = "IF"
    forms = (
        NodeForm("IF", Role.OPEN, PrimitiveKind.CONDITION, negatable=True),
        NodeForm("ELSE", Role.MIDDLE),
        NodeForm("END_IF", Role.CLOSE, spellings=("ENDIF",)),
    )
    words = {"IF": Words("h_if_cond", "cond_if"), "ELSE": Words("h_else", "cond_else"),
             "END_IF": Words("h_end_if", "cond_end_if")}  # Table B.1's keys

    def __init__(self, node: Node) -> None:
        super().__init__(node)
        self.then = Sequence()
        self.orelse: Sequence | None = None

    def open(self) -> Sequence:
        return self.then

    def middle(self, node: Node, index: int) -> Sequence:
        if self.orelse is not None:
            raise GraphStructureError(index, "END_IF", "second ELSE in the same IF")
        self.orelse = Sequence()
        return self.orelse

    def expected(self) -> str:
        return "ELSE or END_IF" if self.orelse is None else "END_IF"

    def sequences(self) -> tuple[Sequence, ...]:
        return (self.then,) if self.orelse is None else (self.then, self.orelse)

    def execute(self, run: Any, frame: Any) -> None:
        if run.evaluate(self, frame):
            run.run_sequence(self.then, frame)
        elif self.orelse is not None:
            run.run_sequence(self.orelse, frame)

    def render(self, dot: Any, entry: list[tuple[str, str]]) -> list[tuple[str, str]]:
        with dot.cluster("IF", "#b0b0b0"):
            name = dot.enter(self.node, entry, shape="condition", colour="#fde9c9")
            exits = dot.sequence(self.then, [(name, "true")])
            exits += (dot.sequence(self.orelse, [(name, "false")])
                      if self.orelse is not None else [(name, "false")])
        return exits


class WhileBlock(Block):
    """``WHILE cond`` body ``END_WHILE``; an empty body is a polling wait."""

    kind = "WHILE"
    forms = (
        NodeForm("WHILE", Role.OPEN, PrimitiveKind.CONDITION, negatable=True,
                 spellings=("LOOP",)),
        NodeForm("END_WHILE", Role.CLOSE, listing="END LOOP",
                 spellings=("END_LOOP", "ENDWHILE")),
    )
    words = {"WHILE": Words("h_while_cond", "cond_while"),
             "END_WHILE": Words("h_end_loop", "cond_end_loop")}  # Table B.1's keys

    def __init__(self, node: Node) -> None:
        super().__init__(node)
        self.body = Sequence()

    def open(self) -> Sequence:
        return self.body

    def sequences(self) -> tuple[Sequence, ...]:
        return (self.body,)

    def execute(self, run: Any, frame: Any) -> None:
        node, body = self.node, self.body
        if body.steps:
            while run.evaluate(self, frame):  # checks halt and cancel before each evaluation
                run.run_sequence(body, frame)
        else:
            while run.evaluate(self, frame):
                run.idle(frame, node)

    def render(self, dot: Any, entry: list[tuple[str, str]]) -> list[tuple[str, str]]:
        with dot.cluster("WHILE", "#7aa7d9"):
            name = dot.enter(self.node, entry, shape="condition", colour="#d9e8fb")
            for src, label in dot.sequence(self.body, [(name, "true")]):
                dot.edge(src, name, label or "repeat", "style=dashed, constraint=false")
        return [(name, "false")]


# --- the registration table ---------------------------------------------------------------------
_BLOCKS: dict[str, type[Block]] = {}
_SPECS: dict[str, NodeSpec] = {}
_SPELLINGS: dict[str, NodeSpec] = {}
_BUILT_IN = ("ACTION", "IF", "WHILE")


def register_block(cls: type[Block]) -> type[Block]:
    """Add a block kind to the table (usable as a class decorator); its node types become
    :class:`NodeType` members. Raises TaigError for a malformed class or a name already taken."""
    if not (isinstance(cls, type) and issubclass(cls, Block)):
        raise TaigError(f"{cls!r} is not a Block subclass")
    kind = getattr(cls, "kind", None)
    forms = getattr(cls, "forms", ())
    if not isinstance(kind, str) or not kind or not forms:
        raise TaigError(f"block class {cls.__name__} must declare 'kind' and 'forms'")
    if kind in _BLOCKS:
        raise TaigError(f"a block kind {kind!r} is registered already")
    roles = [f.role for f in forms]
    leaf = roles == [Role.LEAF]
    nested = roles.count(Role.OPEN) == 1 and roles.count(Role.CLOSE) == 1 and \
        roles[0] is Role.OPEN and Role.LEAF not in roles
    if not (leaf or nested):
        raise TaigError(f"block {kind}: 'forms' must be one LEAF, or one OPEN (first), any "
                        "MIDDLEs and one CLOSE")
    names = [_spelling(f.name) for f in forms]
    spellings = names + [_spelling(s) for f in forms for s in f.spellings]
    taken = [s for s in spellings if s in _SPELLINGS]
    if taken or len(set(spellings)) != len(spellings):
        raise TaigError(f"block {kind}: node type name(s) {taken or spellings} already used")
    missing = [m for m in ("execute", "render") if getattr(cls, m) is getattr(Block, m)]
    if missing:
        raise TaigError(f"block class {cls.__name__} must define {', '.join(missing)}")
    _BLOCKS[kind] = cls
    for form in forms:
        spec = NodeSpec(form, cls)
        _SPECS[form.name] = spec
        _SPELLINGS[_spelling(form.name)] = spec
        for other in form.spellings:
            _SPELLINGS[_spelling(other)] = spec
        if form.name not in NodeType.__members__:
            member = str.__new__(NodeType, form.name)
            member._name_ = form.name
            member._value_ = form.name
            _EXTRA_TYPES[form.name] = member
    return cls


def unregister_block(cls: type[Block]) -> None:
    """Remove a registered block kind (not a built-in one) and its node types."""
    if cls.kind in _BUILT_IN:
        raise TaigError(f"the built-in block {cls.kind} cannot be unregistered")
    if _BLOCKS.get(cls.kind) is not cls:
        raise TaigError(f"block {cls.kind} is not registered")
    del _BLOCKS[cls.kind]
    for form in cls.forms:
        _SPECS.pop(form.name, None)
        _EXTRA_TYPES.pop(form.name, None)
        for spelling in (form.name, *form.spellings):
            _SPELLINGS.pop(_spelling(spelling), None)


def blocks() -> list[type[Block]]:
    """Every registered block class, in registration order."""
    return list(_BLOCKS.values())


def node_spec(node_type: NodeType | str) -> NodeSpec:
    """The form and block of a node type; :class:`UnknownNodeType` when none owns it."""
    spec = _SPECS.get(node_type)  # a NodeType member hashes and compares as its name
    if spec is None:
        name = str.__str__(node_type) if isinstance(node_type, str) else node_type
        raise UnknownNodeType(f"unknown node type {name!r} (known: {', '.join(type_names())})")
    return spec


def spec_for_spelling(text: str) -> NodeSpec | None:
    """The node type a file spells ``text`` (any case, spaces or underscores), or None."""
    return _SPELLINGS.get(_spelling(text))


def type_names() -> list[str]:
    """The canonical name of every registered node type."""
    return list(_SPECS)


def starters() -> Iterator[NodeForm]:
    """The forms that may start a step (leaves and openers), in registration order."""
    for cls in _BLOCKS.values():
        yield cls.opener()


def expected_step() -> str:
    """'an ACTION, IF or WHILE node' — what may stand where no block is open."""
    names = [f.name for f in starters()]
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
    article = "an" if listed[:1] in "AEIOU" else "a"
    return f"{article} {listed} node"


for _cls in (ActionBlock, IfBlock, WhileBlock):
    register_block(_cls)
