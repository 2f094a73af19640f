"""Safe on-disk caching for the learners' numba kernels.

Numba decides whether a cached compiled function is still valid from the source file that
defines it, but the training loops inline and link kernels from other files (the tree kernels,
the feature combinations, the environments' kernels). After an edit to any of those, the stale
machine code of the loop would be loaded and run against the new array layouts. This module
registers a cache locator, used for functions defined under ``cqi_learning/trees`` and
``cqi_learning/training``, whose freshness stamp is a hash of *every* source file those kernels
can reach (``trees``, ``training`` and ``envs``), so any edit there recompiles them all, and a
process never files machine code under the stamp of sources it did not compile (see
:func:`source_stamp`).

Import this module before defining ``@njit(cache=True)`` functions in those packages. It relies on
numba's (private) locator list; if that is unavailable, numba's default locator is used.
"""
from __future__ import annotations

import functools
import hashlib
import os

_PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_OWNED = tuple(os.path.join(_PKG, d) + os.sep for d in ("trees", "training"))
_WATCHED = tuple(os.path.join(_PKG, d) for d in ("trees", "training", "envs"))


def _watched_files() -> list[str]:
    out = []
    for d in _WATCHED:
        if os.path.isdir(d):
            out.extend(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".py"))
    return sorted(out)


@functools.lru_cache(maxsize=64)
def _combined_hash(stats: tuple) -> str:
    h = hashlib.sha256()
    for path, _mtime, _size in stats:
        h.update(path.encode())
        with open(path, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()


def _current_stamp() -> str:
    stats = []
    for path in _watched_files():
        st = os.stat(path)
        stats.append((path, st.st_mtime_ns, st.st_size))
    return _combined_hash(tuple(stats))


_AT_IMPORT = _current_stamp()


def source_stamp() -> str:
    """Hash of all the source files the learners' kernels depend on.

    A process compiles the code it imported. When the files have changed since then (an edit
    while a long run is going), the stamp is one that matches no cache entry, so this process
    neither loads kernels compiled from the new files nor saves its old ones under their stamp.
    """
    now = _current_stamp()
    return now if now == _AT_IMPORT else f"changed-since-import-{os.getpid()}-{_AT_IMPORT}"


def _register() -> bool:
    try:
        from numba.core import caching
    except ImportError:  # pragma: no cover
        return False
    # numba 0.68 renamed _CacheImpl to CacheImpl
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)
    locators = getattr(impl, "_locator_classes", None)
    if not isinstance(locators, list):
        return False  # pragma: no cover - numba internals changed; default caching applies
    if any(getattr(c, "_taig_stamped", False) for c in locators):
        return True
    # Wrap the file-backed locators (NUMBA_CACHE_DIR, in-tree __pycache__, the user-wide
    # directory) in the order numba tries them, so whichever applies uses the package stamp.
    bases = [getattr(caching, name, None) for name in
             ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator")]
    stamped = []
    for base in bases:
        if base is None:
            continue

        class Stamped(base):
            """A cache locator whose stamp covers every source file the kernels depend on."""

            _taig_stamped = True

            def get_source_stamp(self):
                return source_stamp()

            @classmethod
            def from_function(cls, py_func, py_file):
                if not os.path.abspath(py_file).startswith(_OWNED):
                    return None
                return super().from_function(py_func, py_file)

        Stamped.__name__ = f"PackageStamp{base.__name__}"
        stamped.append(Stamped)
    if not stamped:
        return False  # pragma: no cover
    locators[:0] = stamped
    return True


REGISTERED = _register()
