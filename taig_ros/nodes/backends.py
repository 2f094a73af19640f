"""Where a node's primitives live: a primitive server (by namespace) or this process.

The ``library`` parameter of the executor and the interactive manager names one of:

* ``/pepper`` — the primitive server in namespace ``/pepper`` (a :class:`ProxyLibrary` over a
  :class:`LibraryClient`, with a :class:`RemoteMemory`);
* ``python:module:Class`` — a library built in this process (with the ``memory`` parameter's
  class as its memory).

A namespace whose primitive server runs in this very process (``hosted``: the robot process of
``primitive_server --ros-args -p dialogue:=true``, :mod:`taig_ros.nodes.primitive_server`) is used
directly instead: the server's own library (a
:class:`~taig_ros.nodes.primitive_server.HostedLibrary`, whose calls run off the spinning thread) and
its own memory object — one memory per robot still, and no DDS hop. Any other namespace is a
remote library, as above.

:class:`Backends` keeps one client per namespace, so switching back and forth is immediate.
A runtime change to a server's namespace is taken at once and never waits for that server in a
callback: until its description arrives, :meth:`Backend.unavailable_reason` says so, and runs
are refused with that reason.
An in-process library and its memory are set up (``setup(context)`` with the owning node, see
:mod:`taig_core.lifecycle`) when first built, and shut down by :meth:`Backends.close`.
"""
from __future__ import annotations

import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from taig_core import LifecycleError, TaigError
from taig_core.lifecycle import Lifecycles
from taig_ros.nodes.construction import build, build_library, setup_context
from taig_ros.runtime import wait_until
from taig_ros.transport.endpoints import Rejections
from taig_ros.transport.remote_library import (
    LibraryClient,
    ProxyLibrary,
    RemoteMemory,
    normalize_namespace,
    valid_namespace,
)

PYTHON_PREFIX = "python:"


@dataclass
class Backend:
    """A library and the memory to run it with; ``client`` is set for remote libraries."""

    target: str
    library: Any
    memory: Any
    client: LibraryClient | None = None

    @property
    def remote(self) -> bool:
        return self.client is not None

    def unavailable_reason(self) -> str | None:
        """Why graphs cannot run on this backend right now, or None when they can."""
        if self.client is None:
            return None
        if self.client.description is None:
            return (f"no library description from a primitive server at {self.target} yet "
                    "(is it running?)")
        return self.client.gone_reason()

    def wait_ready(self, timeout: float) -> str | None:
        """Wait up to ``timeout`` s for a remote server; the reason it is not ready, or None.

        On the node's spinning thread the node is spun meanwhile
        (:func:`~taig_ros.runtime.wait_until`), so the description can arrive.
        """
        if self.client is None:
            return None
        deadline = time.monotonic() + timeout
        if self.client.wait_for_description(timeout) is None:
            return (f"no primitive server at {self.target} answered (no library description "
                    f"within {timeout:.1f} s)")
        if not wait_until(self.client.server_present, deadline - time.monotonic()):
            return f"the primitive server at {self.target} is not running"
        return None


def check_library_spec(spec: Any) -> str | None:
    """Why ``spec`` is not a valid ``library`` value, or None."""
    if not isinstance(spec, str) or not spec.strip():
        return ("library must name a primitive server namespace (e.g. /pepper) or an in-process "
                "library (python:module:Class)")
    spec = spec.strip()
    if spec.startswith(PYTHON_PREFIX):
        rest = spec[len(PYTHON_PREFIX):]
        if not rest or (":" not in rest and "." not in rest):
            return f"'{spec}' should be python:module:Class"
        return None
    if not spec.startswith("/"):
        return (f"'{spec}' is neither a namespace (it must start with '/', e.g. /pepper) nor "
                "python:module:Class")
    if not valid_namespace(normalize_namespace(spec)):
        return f"'{spec}' is not a valid ROS namespace"
    return None


class Backends:
    """Builds and caches backends for one node."""

    def __init__(self, node: Any, memory_spec: str, call_timeout: float, callback_group: Any,
                 rejections: Rejections, hosted: Iterable[Any] = ()) -> None:
        self.node = node
        self._hosted = {normalize_namespace(server.get_namespace()): server.hosted_library()
                        for server in hosted}
        """Libraries of the primitive servers in this process, by namespace."""
        self.memory_spec = memory_spec
        self.call_timeout = call_timeout
        self.group = callback_group
        self.rejections = rejections
        self._clients: dict[str, LibraryClient] = {}
        self._local: dict[str, Backend] = {}
        self._lifecycles = Lifecycles()
        self._lock = threading.Lock()

    def get(self, spec: str) -> Backend:
        """The backend for ``spec`` (built on first use); TaigError when it cannot be built."""
        problem = check_library_spec(spec)
        if problem:
            raise TaigError(problem)
        spec = spec.strip()
        with self._lock:
            if spec.startswith(PYTHON_PREFIX):
                backend = self._local.get(spec)
                if backend is None:
                    library = build_library(spec[len(PYTHON_PREFIX):], self.node)
                    memory = build(self.memory_spec, self.node, "memory")
                    self._lifecycles.setup((memory, library), setup_context(self.node))
                    backend = Backend(spec, library, memory)
                    self._local[spec] = backend
                return backend
            namespace = normalize_namespace(spec)
            hosted = self._hosted.get(namespace)
            if hosted is not None:
                hosted.call_timeout = self.call_timeout
                return Backend(namespace, hosted, hosted.server.memory)
            client = self._clients.get(namespace)
            if client is None:
                client = LibraryClient(self.node, namespace, call_timeout=self.call_timeout,
                                       callback_group=self.group, rejections=self.rejections)
                self._clients[namespace] = client
            client.call_timeout = self.call_timeout
            return Backend(namespace, ProxyLibrary(client), RemoteMemory(client), client)

    def close(self) -> None:
        """Shut down every in-process library and memory set up here (newest first); a failing
        shutdown is logged and the others still run."""
        with self._lock:
            try:
                self._lifecycles.shutdown()
            except LifecycleError as exc:
                self.node.get_logger().warning(str(exc))
            self._local.clear()

    def set_call_timeout(self, value: float) -> None:
        """Use ``value`` seconds for every client's calls from now on."""
        with self._lock:
            self.call_timeout = float(value)
            for client in self._clients.values():
                client.call_timeout = float(value)
            for hosted in self._hosted.values():
                hosted.call_timeout = float(value)
