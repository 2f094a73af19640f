"""GraphStore: a directory of graph files with safe names and atomic writes.

Names come from people (dialogue) as well as programs, so they are normalised — surrounding
space stripped, inner runs of whitespace turned into ``_`` — and anything that could leave the
directory (absolute paths, ``..``, path separators, control characters, a leading dot) is
rejected with :class:`~taig_core.errors.GraphNameError`. A name may carry a known suffix
(``graph.ig``); without one, graphs are saved as YAML and looked up under every known suffix.
Lookups fall back to a case-insensitive match, as spoken names come in any case.

Graphs are written atomically (:func:`~taig_core.formats.atomic_write_text`) with the user's
umask. A save killed between creating its temp file and renaming it leaves a hidden
``.<name>.<random>.tmp`` behind; every :meth:`GraphStore.save` removes such files once they are
older than :data:`STALE_TEMP_AGE` seconds (a younger one may be another process's save in
progress), and :meth:`GraphStore.remove_stale_temp_files` does it on demand.

A directory's ``MANIFEST.yaml`` (:data:`NOT_GRAPHS`) describes the graphs beside it and is not
one of them: it is not listed, found or loaded as a graph, and no graph is saved over it.
"""
from __future__ import annotations

import os
import re
import time
from pathlib import Path

from .errors import GraphFormatError, GraphNameError, GraphNotFoundError
from .formats import GRAPH_SUFFIXES, TEMP_FILE, atomic_write_text, dumps, format_for, load_graph
from .model import Graph

STALE_TEMP_AGE = 60.0
"""Seconds after which a save's leftover temp file counts as stale (no save takes that long)."""
_MAX_NAME = 200
NOT_GRAPHS = frozenset({"manifest.yaml"})
"""File names (lower case) that a graph directory may hold beside its graphs."""
_BAD_CHARS = re.compile(r"[\x00-\x1f\x7f/\\:*?\"<>|]")


def normalize_graph_name(name: str) -> str:
    """The safe file-name form of a graph name, or :class:`GraphNameError`."""
    if not isinstance(name, str):
        raise GraphNameError(f"a graph name must be text, got {type(name).__name__}")
    cleaned = re.sub(r"\s+", "_", name.strip())
    if not cleaned:
        raise GraphNameError("a graph name cannot be empty")
    if len(cleaned) > _MAX_NAME:
        raise GraphNameError(f"graph name is longer than {_MAX_NAME} characters")
    if os.path.isabs(name.strip()) or cleaned.startswith(("/", "\\")):
        raise GraphNameError(f"graph name {name!r} is an absolute path; give a plain name")
    if ".." in cleaned.split(".") or cleaned.startswith(".") or ".." in cleaned:
        raise GraphNameError(f"graph name {name!r} contains '..' or starts with '.'")
    bad = _BAD_CHARS.search(cleaned)
    if bad:
        raise GraphNameError(
            f"graph name {name!r} contains {bad.group()!r}; use letters, digits, '_', '-' or spaces")
    return cleaned


def _split_suffix(name: str) -> tuple[str, str | None]:
    stem, dot, suffix = name.rpartition(".")
    if dot and "." + suffix.lower() in GRAPH_SUFFIXES and stem:
        return stem, "." + suffix.lower()
    return name, None


def _graph_path(path: Path) -> Path:
    """``path``, unless it is a file that is not a graph (:data:`NOT_GRAPHS`)."""
    if path.name.lower() in NOT_GRAPHS:
        raise GraphNameError(f"{path.name!r} describes the graph directory; it cannot be a "
                             "graph's name")
    return path


class GraphStore:
    """Graph files in one directory. The directory is created on the first save only."""

    def __init__(self, directory: str | os.PathLike, default_format: str = "yaml") -> None:
        self.directory = Path(directory)
        self.default_format = default_format

    def __repr__(self) -> str:
        return f"GraphStore({str(self.directory)!r})"

    def path_for(self, name: str) -> Path:
        """Where graph ``name`` is saved (existing file if there is one)."""
        existing = self._find(name)
        if existing is not None:
            return existing
        safe = normalize_graph_name(name)
        stem, suffix = _split_suffix(safe)
        if suffix is None:
            suffix = {"yaml": ".yaml", "json": ".json", "listing": ".listing"}[self.default_format]
        return _graph_path(self.directory / (stem + suffix))

    def _find(self, name: str) -> Path | None:
        safe = normalize_graph_name(name)
        stem, suffix = _split_suffix(safe)
        candidates = [stem + suffix] if suffix else [stem + s for s in GRAPH_SUFFIXES]
        candidates = [c for c in candidates if c.lower() not in NOT_GRAPHS]
        for candidate in candidates:
            path = self.directory / candidate
            if path.is_file():
                return path
        if not self.directory.is_dir():
            return None
        wanted = {c.lower() for c in candidates}
        for path in sorted(self.directory.iterdir()):
            if path.name.lower() in wanted and path.is_file():
                return path
        return None

    def exists(self, name: str) -> bool:
        """True when a graph of that name is stored."""
        return self._find(name) is not None

    def load(self, name: str) -> Graph:
        """Load graph ``name``; :class:`GraphNotFoundError` when absent (nothing is created)."""
        path = self._find(name)
        if path is None:
            raise GraphNotFoundError(f"no graph named '{name}' in {self.directory}")
        graph = load_graph(path)
        if graph.name is None:
            graph.name = _split_suffix(path.name)[0]
        return graph

    def save(self, name: str, graph: Graph, fmt: str | None = None) -> Path:
        """Save ``graph`` as ``name`` atomically and return the file's path."""
        safe = normalize_graph_name(name)
        stem, suffix = _split_suffix(safe)
        if fmt is None:
            path = self.path_for(name)
            fmt = format_for(path)
        else:
            suffix = {"yaml": ".yaml", "json": ".json", "listing": ".listing"}.get(fmt)
            if suffix is None:
                raise GraphFormatError(f"unknown graph format {fmt!r}")
            path = _graph_path(self.directory / (stem + suffix))
        if graph.name is None:
            graph.name = stem
        text = dumps(graph, fmt)
        self.remove_stale_temp_files()
        atomic_write_text(path, text)
        return path

    def remove_stale_temp_files(self, max_age: float = STALE_TEMP_AGE) -> list[Path]:
        """Delete temp files of killed saves older than ``max_age`` seconds; the files removed.

        Only hidden ``.<graph file>.<random>.tmp`` files whose graph file has a graph suffix
        are touched; one that vanishes meanwhile (another process cleaning up) is skipped.
        """
        if not self.directory.is_dir():
            return []
        cutoff = time.time() - max_age
        removed = []
        for path in self.directory.iterdir():
            found = TEMP_FILE.match(path.name)
            if found is None or _split_suffix(found.group("target"))[1] is None:
                continue
            try:
                if path.is_file() and path.stat().st_mtime < cutoff:
                    path.unlink()
                    removed.append(path)
            except FileNotFoundError:
                continue
        return removed

    def delete(self, name: str) -> bool:
        """Remove graph ``name``; True when a file was removed."""
        path = self._find(name)
        if path is None:
            return False
        path.unlink()
        return True

    def names(self) -> list[str]:
        """The stored graphs' names (without suffix), sorted."""
        if not self.directory.is_dir():
            return []
        found = set()
        for path in self.directory.iterdir():
            stem, suffix = _split_suffix(path.name)
            if suffix and path.is_file() and not path.name.startswith(".") \
                    and path.name.lower() not in NOT_GRAPHS:
                found.add(stem)
        return sorted(found)
