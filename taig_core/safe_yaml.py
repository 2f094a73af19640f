"""The one safe way this project reads YAML: graph files, configs, arenas, launch files.

PyYAML's safe loader with aliases refused (an alias bomb expands a few bytes into gigabytes)
and nesting bounded while the text is scanned, before PyYAML's recursive composer could
exceed Python's recursion limit; files are read only when regular, bounded in size and UTF-8.
Every problem is a :class:`~taig_core.errors.GraphFormatError` naming the file and the line.
"""
from __future__ import annotations

import os
import stat
from typing import Any

import yaml

from .errors import GraphFormatError


class SafeYamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing aliases and nesting beyond ``levels``.

    The checks run while the text is scanned (flow nesting) and the node tree is composed,
    before PyYAML's recursive composer could exceed Python's recursion limit and before any
    value is built. ``what`` names the kind of file in the alias refusal.
    """

    def __init__(self, stream: str, source: str | None, levels: int, what: str,
                 too_deep: str) -> None:
        super().__init__(stream)
        self.source = source
        self.depth = 0
        self.levels = levels
        self.what = what
        self.too_deep = too_deep

    def fetch_flow_collection_start(self, TokenClass: Any) -> None:
        # The scanner's cost grows with the flow level ([[[[...), so refuse before tokenising on.
        if self.flow_level >= self.levels:
            raise GraphFormatError(self.too_deep, self.source, self.get_mark().line + 1)
        super().fetch_flow_collection_start(TokenClass)

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise GraphFormatError(
                f"YAML alias *{event.anchor} is not allowed in {self.what} (write the value "
                "out where it is used)", self.source, event.start_mark.line + 1)
        if self.depth >= self.levels:
            mark = self.peek_event().start_mark
            raise GraphFormatError(self.too_deep, self.source, mark.line + 1)
        self.depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


MAX_YAML_DEPTH = 32
"""How deeply lists and mappings may nest in a YAML data file (a config, an arena list)."""
MAX_YAML_FILE_BYTES = 4 * 1024 * 1024
"""How many bytes one YAML data file may hold."""


def compose(text: str, source: str | None, levels: int, what: str, too_deep: str,
            invalid: str = "not valid YAML") -> tuple[Any, Any]:
    """``(root node, value)`` of one YAML document read by :class:`SafeYamlLoader` (the root
    node gives callers line numbers). Every problem is a :class:`GraphFormatError` that starts
    with ``invalid`` and names ``source`` and the line; a character YAML does not allow (a NUL)
    says which and where."""
    try:
        loader = SafeYamlLoader(text, source, levels, what, too_deep)
    except yaml.reader.ReaderError as exc:  # the reader refuses unprintable characters at once
        raise reader_error(exc, text, source, invalid) from None
    try:
        root = loader.get_single_node()
        return root, None if root is None else loader.construct_document(root)
    except yaml.reader.ReaderError as exc:
        raise reader_error(exc, text, source, invalid) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        raise GraphFormatError(f"{invalid}: {exc.problem or exc}", source,
                               mark.line + 1 if mark is not None else None) from exc
    except (yaml.YAMLError, ValueError) as exc:  # ValueError: e.g. an integer of 5000 digits
        raise GraphFormatError(f"{invalid}: {exc}", source) from exc
    finally:
        loader.dispose()


def yaml_data(text: str, source: str | None = None, max_depth: int = MAX_YAML_DEPTH) -> Any:
    """The value of a YAML data document (a config file, an arena list), read by the graph
    files' safe loader: no aliases, no nesting deeper than ``max_depth``, nothing evaluated.
    Every problem is a :class:`GraphFormatError` naming ``source`` and the line."""
    too_deep = f"lists and mappings nested deeper than {max_depth} levels"
    return compose(text, source, max_depth, "a YAML data file", too_deep)[1]


def read_yaml_file(path: str | os.PathLike, max_bytes: int = MAX_YAML_FILE_BYTES,
                   max_depth: int = MAX_YAML_DEPTH) -> Any:
    """The value of the YAML data file at ``path`` (:func:`yaml_data`): only a regular file of
    at most ``max_bytes``, UTF-8. Every problem (missing, unreadable, too big, not UTF-8, not
    safe YAML) is a :class:`GraphFormatError` naming the file."""
    source = str(path)
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # before opening: a FIFO would block
            raise GraphFormatError("not a regular file", source)
        with open(path, "rb") as handle:
            data = handle.read(max_bytes + 1)
    except OSError as exc:
        raise GraphFormatError(f"cannot read: {exc.strerror or exc}", source) from exc
    if len(data) > max_bytes:
        raise GraphFormatError(f"larger than {max_bytes} bytes", source)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise GraphFormatError(f"not UTF-8 text (byte {exc.start}: {exc.reason})", source) from exc
    return yaml_data(text, source, max_depth)


def reader_error(exc: yaml.reader.ReaderError, text: str, source: str | None,
                 invalid: str = "invalid YAML") -> GraphFormatError:
    """A character YAML does not allow (a NUL byte, say) as a clear error naming where it is."""
    at = exc.position
    if not isinstance(at, int) or not isinstance(exc.character, int):
        return GraphFormatError(f"{invalid}: {exc}", source)
    line_start = text.rfind("\n", 0, at) + 1
    return GraphFormatError(f"{invalid}: character U+{exc.character:04X} is not allowed in "
                            f"YAML (column {at - line_start + 1})", source,
                            text.count("\n", 0, at) + 1)
