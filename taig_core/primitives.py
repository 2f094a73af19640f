"""Primitive tuples: ``<pid, t, f, name, description, matchFn, argparseFn, paramDescFn>``.

:class:`ActionPrimitive` and :class:`ConditionalPrimitive` keep the thesis's constructor
(``fn_name, fn, human_name, human_description, match_re_or_fn, argparse_re_or_fn,
parsed_description``), positional or by keyword. The primitive's function is called as
``fn(memory, *args)``. Matching and argument parsing accept a regular expression or a function;
regexes are searched case-insensitively, as spoken or typed input comes in any case.

A primitive declares its whole shape, so no caller probes for attributes: ``kind`` (action or
condition), its arity (``min_args``/``max_args``/``param_names``, :meth:`Primitive.accepts`,
:meth:`Primitive.arity_text`), ``runs_graph`` (True only for the built-in ``run_ig``, whose
"function" is the executor itself) and its halt behaviour, ``takes_token``: True when its
function declares the keyword-only ``token`` parameter through which a long primitive learns of
a halt or cancel (:mod:`taig_core.cancel`), or the constructor says so (``takes_token=True``
for a ``**kwargs`` wrapper). A primitive holds no resources of its own — those
belong to the library's and the memory's lifecycle (:mod:`taig_core.lifecycle`) — so it has no
close hook.
"""
from __future__ import annotations

import enum
import inspect
import re
from collections.abc import Callable, Sequence
from typing import Any

from .cancel import takes_token as _takes_token
from .errors import LibraryError

MatchSpec = str | re.Pattern | Callable[[str], bool] | None
ArgparseSpec = str | re.Pattern | Callable[[str], Sequence[str]] | None
DescribeSpec = str | Callable[[Sequence[Any]], str] | None


class PrimitiveKind(str, enum.Enum):
    """An action (run for its effect) or a condition (returns a bool)."""

    ACTION = "action"
    CONDITION = "condition"


def _compile(spec: str | re.Pattern) -> re.Pattern:
    if isinstance(spec, re.Pattern):
        return spec
    try:
        return re.compile(spec, re.IGNORECASE)
    except re.error as exc:
        raise LibraryError(f"invalid regular expression {spec!r}: {exc}") from exc


def _arity(fn: Callable) -> tuple[int, int | None, tuple[str, ...]]:
    """(min, max, names) of the arguments ``fn`` takes after the memory argument."""
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return 0, None, ()
    params = list(sig.parameters.values())
    positional = [
        p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
    ]
    if not positional and not any(p.kind is p.VAR_POSITIONAL for p in params):
        raise LibraryError(
            f"primitive function {getattr(fn, '__name__', fn)!r} must take the memory as its "
            "first argument"
        )
    rest = positional[1:]
    minimum = sum(1 for p in rest if p.default is p.empty)
    maximum: int | None = len(rest)
    if any(p.kind is p.VAR_POSITIONAL for p in params):
        maximum = None
    return minimum, maximum, tuple(p.name for p in rest)


def _accepts_token_keyword(fn: Callable) -> bool:
    """True when ``fn`` can be called with ``token=`` (or its signature cannot be read)."""
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return True
    return any(p.kind is p.VAR_KEYWORD or (p.name == "token" and p.kind in (
        p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)) for p in params)


class Primitive:
    """A primitive tuple. Use :class:`ActionPrimitive` or :class:`ConditionalPrimitive`."""

    kind: PrimitiveKind = PrimitiveKind.ACTION
    """Action (run for its effect) or condition (returns a bool)."""
    runs_graph: bool = False
    """True when calling it means running a nested graph (the executor does that itself)."""

    def __init__(
        self,
        fn_name: str,
        fn: Callable[..., Any],
        human_name: str | None = None,
        human_description: str | None = None,
        match_re_or_fn: MatchSpec = None,
        argparse_re_or_fn: ArgparseSpec = None,
        parsed_description: DescribeSpec = None,
        *,
        min_args: int | None = None,
        max_args: int | None = -1,
        takes_token: bool | None = None,
    ) -> None:
        if not isinstance(fn_name, str) or not fn_name.strip():
            raise LibraryError(f"a primitive id must be a non-empty string, got {fn_name!r}")
        if not callable(fn):
            raise LibraryError(f"primitive {fn_name!r}: fn must be callable")
        self.pid = fn_name
        self.fn = fn
        self.human_name = human_name or fn_name
        self.human_description = human_description or ""
        self._match = match_re_or_fn
        self._argparse = argparse_re_or_fn
        self._describe = parsed_description
        self._match_re = _compile(match_re_or_fn) if isinstance(match_re_or_fn, (str, re.Pattern)) else None
        self._argparse_re = (
            _compile(argparse_re_or_fn) if isinstance(argparse_re_or_fn, (str, re.Pattern)) else None
        )
        lo, hi, names = _arity(fn)
        self.min_args = lo if min_args is None else min_args
        self.max_args = hi if max_args == -1 else max_args
        self.param_names: tuple[str, ...] = names
        if takes_token and not _accepts_token_keyword(fn):
            raise LibraryError(f"primitive {fn_name!r}: takes_token=True, but its function has "
                               "no 'token' keyword parameter and no **kwargs to receive it")
        self.takes_token = _takes_token(fn) if takes_token is None else bool(takes_token)
        """True when the executor passes ``fn`` the cancel token as ``token=``: declared by the
        constructor's ``takes_token`` or, by default, read once from ``fn``'s signature (a
        keyword-only ``token`` parameter). Callers read this, never the signature."""

    # thesis attribute names
    @property
    def fn_name(self) -> str:
        """The primitive id (the thesis's name for it)."""
        return self.pid

    @property
    def match_re_or_fn(self) -> MatchSpec:
        return self._match

    @property
    def argparse_re_or_fn(self) -> ArgparseSpec:
        return self._argparse

    @property
    def parsed_description(self) -> DescribeSpec:
        return self._describe

    @property
    def match_pattern(self) -> str | None:
        """The match regex's source, or None when matching is a function or absent."""
        return self._match_re.pattern if self._match_re is not None else None

    @property
    def argparse_pattern(self) -> str | None:
        """The argparse regex's source, or None when parsing is a function or absent."""
        return self._argparse_re.pattern if self._argparse_re is not None else None

    @property
    def interactive(self) -> bool:
        """True when the Interactive Manager can recognise this primitive in text."""
        return self._match is not None

    def accepts(self, n_args: int) -> bool:
        """True when the primitive's function can be called with ``n_args`` arguments."""
        if n_args < self.min_args:
            return False
        return self.max_args is None or n_args <= self.max_args

    def arity_text(self) -> str:
        """Human-readable argument count, e.g. ``2``, ``1 to 3``, ``at least 1``."""
        if self.max_args is None:
            return f"at least {self.min_args}"
        if self.max_args == self.min_args:
            return str(self.min_args)
        return f"{self.min_args} to {self.max_args}"

    def matches(self, text: str) -> bool:
        """Does ``text`` refer to this primitive (thesis matchFn)?"""
        if self._match is None:
            return False
        if self._match_re is not None:
            return self._match_re.search(text) is not None
        return bool(self._match(text))  # type: ignore[operator]

    def parse_args(self, text: str) -> list[str]:
        """The arguments ``text`` gives this primitive (thesis argparseFn); [] when none."""
        if self._argparse is None:
            return []
        if self._argparse_re is not None:
            found = self._argparse_re.search(text)
            if found is None:
                return []
            return [g.strip() if isinstance(g, str) else g for g in found.groups() if g is not None]
        return list(self._argparse(text))  # type: ignore[operator]

    def describe(self, args: Sequence[Any] = ()) -> str:
        """This primitive with ``args`` in words (thesis paramDescFn, else the description)."""
        spec = self._describe
        if spec is None:
            return self.human_description or self.human_name
        if isinstance(spec, str):
            try:
                return spec % tuple(args) if args else spec
            except (TypeError, ValueError):
                return spec
        return str(spec(list(args)))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.pid!r})"


class ActionPrimitive(Primitive):
    """A primitive run for its effect; its return value is ignored."""

    kind = PrimitiveKind.ACTION


class ConditionalPrimitive(Primitive):
    """A primitive that tests a condition and returns True or False."""

    kind = PrimitiveKind.CONDITION


# The thesis's short aliases.
Action = ActionPrimitive
Cond = ConditionalPrimitive
