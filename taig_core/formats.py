"""Reading and writing graphs: YAML (canonical), JSON and the thesis listing format.

YAML/JSON documents look like::

    taig_graph: 1                 # schema version
    name: spin_search
    description: ""
    halt_condition: {pid: estop, args: [], negate: false}   # optional
    nodes:
      - {type: WHILE, pid: person_found, args: [], negate: true}
      - {type: ACTION, pid: rotate, args: [left, "0.78"]}
      - {type: END_WHILE}

The listing format is the thesis's Listing 4.1 (``NODE TYPE (NEGATION) primitive_id [argument
list]``)::

    START GRAPH
    HALT CONDITION: NOT person_found
    WHILE NOT person_found
        rotate [``left'', ``0.78'']
    END LOOP
    END GRAPH

Arguments are one value or a bracketed list of values; a value is ``text'' or "JSON text", a
number, None, True, False, or a JSON list/object. Everything is parsed by hand or by the safe
YAML/JSON loaders: nothing is ever evaluated and nothing is unpickled.

Hostile files are refused with a :class:`GraphFormatError`, never a stall or a crash: YAML
aliases (``*name``) are not allowed in graph files — the writer never emits them, and a few
hundred bytes of nested aliases expand to gigabytes (the "billion laughs") — and arguments may
nest, and grow, only as far as a message can carry (:mod:`taig_core.limits`), checked while the
YAML is composed and after JSON is parsed, so nothing recurses without bound. Refusing aliases
altogether was chosen over an alias budget: a budget still lets a short file multiply, and no
graph needs them.
"""
from __future__ import annotations

import json
import os
import re
import secrets
import stat
from pathlib import Path
from typing import Any

import yaml

from .blocks import Role, blocks, node_spec, spec_for_spelling, type_names
from .errors import GraphFormatError
from .limits import MAX_DEPTH, MAX_GRAPH_FILE_BYTES, args_problem
from .model import Graph, Node, NodeType
from .safe_yaml import compose

SCHEMA_VERSION = 1
YAML_SUFFIXES = (".yaml", ".yml", ".ig")
JSON_SUFFIXES = (".json",)
LISTING_SUFFIXES = (".listing", ".lst", ".txt")
GRAPH_SUFFIXES = YAML_SUFFIXES + JSON_SUFFIXES + LISTING_SUFFIXES

_SCALARS = (str, int, float, bool, type(None))


# --- dictionaries ----------------------------------------------------------------------------
def _node_dict(node: Node) -> dict[str, Any]:
    return node_spec(node.type).block.node_to_dict(node)


def _negatable() -> str:
    names = [f.name for cls in blocks() for f in cls.forms if f.negatable]
    return " and ".join(names) if len(names) < 3 else ", ".join(names[:-1]) + " and " + names[-1]


def graph_to_dict(graph: Graph) -> dict[str, Any]:
    """The graph as plain data (schema version included)."""
    data: dict[str, Any] = {"taig_graph": SCHEMA_VERSION, "name": graph.name}
    if graph.description:
        data["description"] = graph.description
    if graph.halt_condition is not None:
        h = graph.halt_condition
        data["halt_condition"] = {"pid": h.pid, "args": list(h.args), "negate": h.negate}
    data["nodes"] = [_node_dict(n) for n in graph.nodes]
    return data


def _check_args(args: list, where: str, source: str | None, line: int | None) -> list:
    """``args`` checked against the limits first (no recursion), then value by value."""
    problem = args_problem(args)
    if problem is not None:
        raise GraphFormatError(f"{where}: arguments {problem}, beyond what a message can carry",
                               source, line)
    return _check_value(args, where, source, line)


def _check_value(value: Any, where: str, source: str | None, line: int | None) -> Any:
    if isinstance(value, _SCALARS):
        if isinstance(value, float) and value != value:  # NaN cannot round-trip
            raise GraphFormatError(f"{where}: NaN is not allowed as an argument", source, line)
        return value
    if isinstance(value, list):
        return [_check_value(v, where, source, line) for v in value]
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        return {k: _check_value(v, where, source, line) for k, v in value.items()}
    raise GraphFormatError(
        f"{where}: argument {value!r} of type {type(value).__name__} is not allowed "
        "(use strings, numbers, booleans, null, lists or maps)", source, line)


def _parse_node_dict(item: Any, index: int, source: str | None, line: int | None,
                     halt: bool = False) -> Node:
    where = "halt_condition" if halt else f"node {index}"
    if not isinstance(item, dict):
        raise GraphFormatError(f"{where}: expected a mapping, got {type(item).__name__}", source, line)
    allowed = {"pid", "args", "negate"} if halt else {"id", "type", "pid", "args", "negate"}
    unknown = set(item) - allowed
    if unknown:
        raise GraphFormatError(f"{where}: unknown field(s) {sorted(unknown)}", source, line)
    if halt:
        spec = node_spec(NodeType.IF)
    else:
        raw_type = item.get("type")
        spec = spec_for_spelling(raw_type) if isinstance(raw_type, str) else None
        if spec is None:
            raise GraphFormatError(
                f"{where}: 'type' must be one of {type_names()}, got {raw_type!r}", source, line)
    form = spec.form
    pid = item.get("pid")
    args = item.get("args", [])
    negate = item.get("negate", False)
    if form.takes_primitive:
        if not isinstance(pid, str) or not pid.strip():
            raise GraphFormatError(f"{where}: a {form.name} node needs a string 'pid'", source, line)
    elif pid is not None or (args and not form.carries_args):
        what = "pid" if form.carries_args else "pid or args"
        raise GraphFormatError(f"{where}: a {form.name} node takes no {what}", source, line)
    if form.carries_args:
        if not isinstance(args, list):
            raise GraphFormatError(f"{where}: 'args' must be a list, got {type(args).__name__}",
                                   source, line)
        args = _check_args(args, where, source, line)
    if not isinstance(negate, bool):
        raise GraphFormatError(f"{where}: 'negate' must be true or false, got {negate!r}",
                               source, line)
    if negate and not form.negatable:
        raise GraphFormatError(f"{where}: only {_negatable()} nodes can be negated", source, line)
    try:
        return Node(-1 if halt else index, NodeType(form.name), pid if form.takes_primitive else None,
                    tuple(args) if form.carries_args else (), negate)
    except ValueError as exc:  # the block's own rule for its node
        raise GraphFormatError(f"{where}: {exc}", source, line) from exc


def graph_from_dict(data: Any, source: str | None = None,
                    lines: dict[Any, int] | None = None) -> Graph:
    """Build a graph from plain data, checking every field; errors name the line when known."""
    lines = lines or {}
    if not isinstance(data, dict):
        raise GraphFormatError("a graph document must be a mapping with a 'nodes' list", source, 1)
    version = data.get("taig_graph", SCHEMA_VERSION)
    if version != SCHEMA_VERSION:
        raise GraphFormatError(
            f"unsupported schema version {version!r} (this library reads version {SCHEMA_VERSION})",
            source, lines.get("taig_graph"))
    unknown = set(data) - {"taig_graph", "name", "description", "halt_condition", "nodes"}
    if unknown:
        raise GraphFormatError(f"unknown top-level field(s) {sorted(unknown)}", source, 1)
    nodes_data = data.get("nodes")
    if not isinstance(nodes_data, list):
        raise GraphFormatError("'nodes' must be a list of nodes", source, lines.get("nodes"))
    name = data.get("name")
    if name is not None and not isinstance(name, str):
        raise GraphFormatError(f"'name' must be a string, got {name!r}", source, lines.get("name"))
    description = data.get("description") or ""
    if not isinstance(description, str):
        raise GraphFormatError("'description' must be a string", source, lines.get("description"))
    nodes = [_parse_node_dict(item, i, source, lines.get(i)) for i, item in enumerate(nodes_data)]
    halt = data.get("halt_condition")
    halt_node = None
    if halt is not None:
        halt_node = _parse_node_dict(halt, -1, source, lines.get("halt_condition"), halt=True)
    return Graph(name, nodes, halt_node, description)


# --- YAML / JSON -----------------------------------------------------------------------------
class _Dumper(yaml.SafeDumper):
    pass


def _printable(value: Any) -> bool:
    """False when some text inside ``value`` has characters YAML would fold as line breaks."""
    if isinstance(value, str):
        return value.isprintable()
    if isinstance(value, list):
        return all(_printable(v) for v in value)
    if isinstance(value, dict):
        return all(_printable(k) and _printable(v) for k, v in value.items())
    return True


def graph_to_yaml(graph: Graph) -> str:
    """The graph as YAML text, one node per line (non-printable text is escaped)."""
    data = graph_to_dict(graph)
    head = {k: v for k, v in data.items() if k != "nodes"}
    text = yaml.safe_dump(head, sort_keys=False, allow_unicode=_printable(head), width=100)
    if not data["nodes"]:
        return text + "nodes: []\n"
    lines = ["nodes:"]
    for node in data["nodes"]:
        lines.append("  - " + yaml.dump(node, Dumper=_Dumper, default_flow_style=True,
                                        sort_keys=False, allow_unicode=_printable(node),
                                        width=10**6).strip())
    return text + "\n".join(lines) + "\n"


_TOO_DEEP = (f"values nested deeper than a message can carry ({MAX_DEPTH} levels inside a "
             "node's arguments)")
_YAML_DOCUMENT_LEVELS = 4
"""Levels of a graph document above a node's argument values: the document, ``nodes``, the
node, its ``args`` list (the limits count from that list)."""


def _yaml_lines(root: Any) -> dict[Any, int]:
    """Line numbers (1-based) of top-level keys and of each node, from the YAML node tree."""
    found: dict[Any, int] = {}
    if isinstance(root, yaml.MappingNode):
        for key, value in root.value:
            found[key.value] = key.start_mark.line + 1
            if key.value == "nodes" and isinstance(value, yaml.SequenceNode):
                for i, item in enumerate(value.value):
                    found[i] = item.start_mark.line + 1
    return found


def graph_from_yaml(text: str, source: str | None = None) -> Graph:
    """Parse YAML text (safe loader only; no aliases, nesting within the limits)."""
    root, data = compose(text, source, MAX_DEPTH + _YAML_DOCUMENT_LEVELS, "a graph file",
                         _TOO_DEEP, invalid="invalid YAML")
    return graph_from_dict(data, source, _yaml_lines(root))


def graph_to_json(graph: Graph) -> str:
    """The graph as indented JSON text."""
    return json.dumps(graph_to_dict(graph), indent=2, ensure_ascii=False) + "\n"


def graph_from_json(text: str, source: str | None = None) -> Graph:
    """Parse JSON text."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GraphFormatError(f"invalid JSON: {exc.msg}", source, exc.lineno) from exc
    except RecursionError:
        raise GraphFormatError(f"invalid JSON: {_TOO_DEEP}", source) from None
    except ValueError as exc:  # e.g. an integer of 5000 digits
        raise GraphFormatError(f"invalid JSON: {exc}", source) from exc
    return graph_from_dict(data, source)


# --- listing ---------------------------------------------------------------------------------
_NUMBER = re.compile(r"-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?")
_WORDS = {"None": None, "null": None, "True": True, "true": True, "False": False, "false": False}
_WORD = re.compile(r"[A-Za-z_]\w*")
_PID = re.compile(r"[^\s\[\]\"'`,]+")


def _format_value(value: Any) -> str:
    if isinstance(value, str):
        if "''" in value or not value.isprintable() or value.startswith("`") \
                or value.endswith("'") or value != value.strip() or not value:
            return json.dumps(value, ensure_ascii=False)
        return f"``{value}''"
    if isinstance(value, list):
        return "[" + ", ".join(_format_value(v) for v in value) + "]"
    if value is None:
        return "None"
    if isinstance(value, bool):
        return "True" if value else "False"
    return json.dumps(value, ensure_ascii=False)


def _format_args(args: tuple[Any, ...]) -> str:
    if not args:
        return ""
    if len(args) == 1 and not isinstance(args[0], list):
        return " " + _format_value(args[0])
    return " [" + ", ".join(_format_value(a) for a in args) + "]"


def graph_to_listing(graph: Graph) -> str:
    """The graph in the thesis listing format (Listing 4.1), indented by nesting."""
    out: list[str] = []
    if graph.name:
        out.append(f"# name: {graph.name}")
    if graph.description:
        out.append(f"# description: {json.dumps(graph.description, ensure_ascii=False)}")
    out.append("START GRAPH")
    if graph.halt_condition is not None:
        h = graph.halt_condition
        out.append(f"HALT CONDITION: {'NOT ' if h.negate else ''}{h.pid}{_format_args(h.args)}")
    depth = 0
    for node in graph.nodes:
        spec = node_spec(node.type)
        role = spec.form.role
        if role in (Role.MIDDLE, Role.CLOSE):
            depth = max(depth - 1, 0)
        out.append("    " * depth + spec.block.to_listing(node, _format_args))
        if role in (Role.OPEN, Role.MIDDLE):
            depth += 1
    out.append("END GRAPH")
    return "\n".join(out) + "\n"


class _ValueReader:
    """Reads listing argument values from one line of text."""

    def __init__(self, text: str, source: str | None, line: int) -> None:
        self.text, self.pos, self.source, self.line = text, 0, source, line

    def error(self, problem: str) -> GraphFormatError:
        return GraphFormatError(f"{problem} (column {self.pos + 1})", self.source, self.line)

    def skip(self, commas: bool = False) -> None:
        chars = " \t," if commas else " \t"
        while self.pos < len(self.text) and self.text[self.pos] in chars:
            self.pos += 1

    def done(self) -> bool:
        return self.pos >= len(self.text)

    def value(self, depth: int = 1) -> Any:
        """The value at the reading position; ``depth`` counts the lists around it."""
        if depth > MAX_DEPTH:
            raise self.error(_TOO_DEEP)
        text, pos = self.text, self.pos
        if text.startswith("``", pos):
            end = text.find("''", pos + 2)
            if end < 0:
                raise self.error("string opened with `` is never closed with ''")
            self.pos = end + 2
            return text[pos + 2:end]
        if text[pos] == '"' or text[pos] == "{":
            try:
                value, end = json.JSONDecoder().raw_decode(text, pos)
            except json.JSONDecodeError as exc:
                raise self.error(f"bad quoted value: {exc.msg}") from exc
            except RecursionError:
                raise self.error(_TOO_DEEP) from None
            self.pos = end
            return value
        if text[pos] == "[":
            self.pos += 1
            items = []
            while True:
                self.skip()
                if self.done():
                    raise self.error("list opened with [ is never closed with ]")
                if text[self.pos] == "]":
                    self.pos += 1
                    return items
                items.append(self.value(depth + 1))
                self.skip()
                if not self.done() and text[self.pos] == ",":
                    self.pos += 1
                elif not self.done() and text[self.pos] != "]":
                    raise self.error("expected ',' or ']' in a list")
        number = _NUMBER.match(text, pos)
        if number and (number.end() == len(text) or text[number.end()] in " \t,]"):
            self.pos = number.end()
            literal = number.group()
            return float(literal) if any(c in literal for c in ".eE") else int(literal)
        word = _WORD.match(text, pos)
        if word and word.group() in _WORDS and (word.end() == len(text)
                                                 or text[word.end()] in " \t,]"):
            self.pos = word.end()
            return _WORDS[word.group()]
        raise self.error(
            f"cannot read argument starting {text[pos:pos + 20]!r}: quote text as ``text'' "
            "or \"text\"")

    def arguments(self) -> tuple[Any, ...]:
        self.skip()
        if self.done():
            return ()
        if self.text[self.pos] == "[":
            start = self.pos
            first = self.value(0)  # the argument list itself
            self.skip()
            if self.done():
                return tuple(first)
            self.pos = start  # a list followed by more values: the list is one argument
        values = []
        while True:
            self.skip(commas=True)
            if self.done():
                return tuple(values)
            values.append(self.value())


def _split_condition(rest: str, source: str | None, line: int) -> tuple[bool, str, tuple]:
    rest = rest.strip()
    negate = False
    if rest.startswith("NOT ") or rest.startswith("NOT\t"):
        negate, rest = True, rest[4:].lstrip()
    pid_match = _PID.match(rest)
    if not pid_match:
        raise GraphFormatError("expected a primitive id", source, line)
    return negate, pid_match.group(), _listing_args(rest[pid_match.end():], source, line)


def _listing_args(text: str, source: str | None, line: int) -> tuple[Any, ...]:
    args = _ValueReader(text, source, line).arguments()
    problem = args_problem(args)
    if problem is not None:
        raise GraphFormatError(f"arguments {problem}, beyond what a message can carry", source,
                               line)
    return args


def _listing_forms() -> tuple[dict[str, Any], dict[str, Any]]:
    """(head word -> form of a node with content, e.g. IF/LOOP/ACTION/REPEAT; whole-line
    spelling -> form of a bare marker, e.g. ELSE/END IF), from the block registry."""
    heads: dict[str, Any] = {}
    marks: dict[str, Any] = {}
    for cls in blocks():
        for form in cls.forms:
            if form.takes_primitive or form.carries_args:
                for word in (form.listing_word, form.name, *form.spellings):
                    if word:
                        heads[word] = form
            else:
                for word in (form.listing_word, form.name, *form.spellings):
                    marks[word.upper().replace("_", " ")] = form
    return heads, marks


def _listing_node(graph: Graph, line: str, source: str | None, number: int,
                  heads: dict[str, Any], marks: dict[str, Any]) -> None:
    """Append the node ``line`` of a listing stands for."""
    head, _, rest = line.partition(" ")
    form = heads.get(head)
    if form is None:
        mark = marks.get(line.upper().replace("_", " "))
        if mark is not None:
            graph.add_node(mark.name)
            return
        form, rest = node_spec(NodeType.ACTION).form, line  # a bare call is an action
    if form.takes_primitive:
        negate, pid, args = _split_condition(rest, source, number)
    else:
        negate, pid, args = False, None, _listing_args(rest, source, number)
    if negate and not form.negatable:
        raise GraphFormatError(f"NOT can only stand after {_negatable().replace(' and ', ', ')} "
                               "or HALT CONDITION:", source, number)
    graph.add_node(form.name, pid, args, negate)


def graph_from_listing(text: str, source: str | None = None, name: str | None = None) -> Graph:
    """Parse the thesis listing format."""
    graph = Graph(name)
    state = "before"
    heads, marks = _listing_forms()
    for number, raw in enumerate(text.split("\n"), start=1):
        line = raw.strip(" \t\r\f\v")
        if not line:
            continue
        if line.startswith("#"):
            meta = line[1:].strip()
            if meta.startswith("name:") and graph.name is None:
                graph.name = meta[5:].strip() or None
            elif meta.startswith("description:"):
                value = meta[12:].strip()
                try:
                    graph.description = json.loads(value) if value.startswith('"') else value
                except json.JSONDecodeError:
                    graph.description = value
            continue
        if state == "before":
            if line != "START GRAPH":
                raise GraphFormatError(f"expected 'START GRAPH', got {line[:40]!r}", source, number)
            state = "inside"
            continue
        if state == "after":
            raise GraphFormatError(f"text after 'END GRAPH': {line[:40]!r}", source, number)
        if line == "END GRAPH":
            state = "after"
            continue
        if line == "START GRAPH":
            raise GraphFormatError("second 'START GRAPH'", source, number)
        try:
            if line.startswith("HALT CONDITION:"):
                if graph.halt_condition is not None:
                    raise GraphFormatError("second HALT CONDITION", source, number)
                negate, pid, args = _split_condition(line[len("HALT CONDITION:"):], source, number)
                graph.set_halt_condition(pid, args, negate)
            else:
                _listing_node(graph, line, source, number, heads, marks)
        except ValueError as exc:
            raise GraphFormatError(str(exc), source, number) from exc
    if state == "before":
        raise GraphFormatError("no 'START GRAPH' line", source, None)
    if state == "inside":
        raise GraphFormatError("'START GRAPH' is never closed by 'END GRAPH'", source, None)
    return graph


# --- files -----------------------------------------------------------------------------------
def format_for(path: str | os.PathLike) -> str:
    """'yaml', 'json' or 'listing', from the file's suffix."""
    suffix = Path(path).suffix.lower()
    if suffix in YAML_SUFFIXES:
        return "yaml"
    if suffix in JSON_SUFFIXES:
        return "json"
    if suffix in LISTING_SUFFIXES:
        return "listing"
    raise GraphFormatError(
        f"unknown graph file suffix {suffix!r} (use one of {', '.join(GRAPH_SUFFIXES)})", str(path))


def dumps(graph: Graph, fmt: str) -> str:
    """The graph as text in format ``fmt`` ('yaml', 'json' or 'listing').

    A graph built in code whose arguments exceed the limits is refused here, as loading would
    refuse the file (:mod:`taig_core.limits`), so nothing unreadable is ever written.
    """
    writers = {"yaml": graph_to_yaml, "json": graph_to_json, "listing": graph_to_listing}
    if fmt not in writers:
        raise GraphFormatError(f"unknown graph format {fmt!r} (yaml, json or listing)")
    halt = [] if graph.halt_condition is None else [("halt_condition", graph.halt_condition)]
    for where, node in [(f"node {n.id}", n) for n in graph.nodes] + halt:
        problem = args_problem(node.args)
        if problem is not None:
            raise GraphFormatError(f"{where}: arguments {problem}, beyond what a message can "
                                   "carry; not saved", graph.name)
    return writers[fmt](graph)


def loads(text: str, fmt: str, source: str | None = None, name: str | None = None) -> Graph:
    """Parse text in format ``fmt``; ``name`` is used when the text names no graph."""
    readers = {"yaml": graph_from_yaml, "json": graph_from_json, "listing": graph_from_listing}
    if fmt not in readers:
        raise GraphFormatError(f"unknown graph format {fmt!r} (yaml, json or listing)", source)
    graph = readers[fmt](text, source)
    if graph.name is None:
        graph.name = name
    return graph


def load_graph(path: str | os.PathLike) -> Graph:
    """Read a graph file (format from its suffix). A missing file raises; nothing is created.

    Only regular files of at most :data:`~taig_core.limits.MAX_GRAPH_FILE_BYTES` are read (a
    FIFO would block, a device or a huge file would exhaust memory).
    """
    path = Path(path)
    fmt = format_for(path)
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise GraphFormatError("not a regular file", str(path))
        too_big = GraphFormatError(f"graph file larger than {MAX_GRAPH_FILE_BYTES} bytes",
                                   str(path))
        if info.st_size > MAX_GRAPH_FILE_BYTES:
            raise too_big
        chunks, size = [], 0
        with path.open("rb") as handle:  # in chunks: the file may grow while it is read
            while chunk := handle.read(1 << 18):
                size += len(chunk)
                if size > MAX_GRAPH_FILE_BYTES:
                    raise too_big
                chunks.append(chunk)
        text = b"".join(chunks).decode("utf-8").replace("\r\n", "\n").replace("\r", "\n")  # as read_text
    except FileNotFoundError as exc:
        raise GraphFormatError("no such graph file", str(path)) from exc
    except (OSError, UnicodeDecodeError) as exc:
        raise GraphFormatError(f"cannot read graph file: {exc}", str(path)) from exc
    return loads(text, fmt, str(path), name=path.stem)


TEMP_FILE = re.compile(r"^\.(?P<target>.+)\.[A-Za-z0-9_]{8}\.tmp$")
"""The name of :func:`atomic_write_text`'s temp file: ``.<file name>.<8 characters>.tmp``."""


def _create_temp(path: Path) -> tuple[int, str]:
    """A new, empty temp file beside ``path``, created with mode 0666 less the umask."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:
            return os.open(tmp, flags, 0o666), str(tmp)
        except FileExistsError:
            continue
    raise FileExistsError(f"cannot create a temp file beside {path}")


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically: temp file in the same directory, fsync, rename.

    The file gets the permissions of any new file of this user (0666 less the umask), so other
    users' processes can read it when the umask lets them — an executor running as another
    user reads taught graphs. A save killed midway leaves a temp file named as
    :data:`TEMP_FILE` says; :meth:`GraphStore.remove_stale_temp_files` clears those.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _create_temp(path)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:
        dir_fd = os.open(path.parent, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def save_graph(path: str | os.PathLike, graph: Graph, fmt: str | None = None) -> Path:
    """Write ``graph`` to ``path`` atomically, in ``fmt`` or the format its suffix names."""
    path = Path(path)
    text = dumps(graph, fmt or format_for(path))
    atomic_write_text(path, text)
    return path
