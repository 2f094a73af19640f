"""The inspector in the demos: its node spec, its URL, and keeping it up after the games.

The demos (``make demo``, ``make teach``) start an inspector beside their nodes, recording every
run to their ``out/`` directory, print its URL once it serves, and with ``--keep-inspector`` stay
up after the games until Ctrl-C, so the page (and the recordings) can be looked at.
"""
from __future__ import annotations

import re
import socket
import time
from pathlib import Path
from typing import Any

from taig_ros.tools.supervisor import NodeSpec

DEFAULT_PORT = 8080
_SERVING = re.compile(r"inspector: serving (http://\S+/)")


def port_or_free(preferred: int = DEFAULT_PORT, host: str = "127.0.0.1") -> int:
    """``preferred`` when it can be bound on ``host`` now, else 0 (the inspector then picks a
    free port and prints it): a second demo on the machine does not fail on a busy 8080."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        try:
            probe.bind((host, preferred))
        except OSError:
            return 0
    return preferred


def inspector_spec(executor_ns: str, graph_dir: str | Path, record_dir: str | Path,
                   port: int = DEFAULT_PORT, name: str = "inspector") -> NodeSpec:
    """The inspector node over ``executor_ns``, recording to ``record_dir``."""
    return NodeSpec(name, "inspector", None, {
        "executor_ns": executor_ns, "graph_dir": str(graph_dir),
        "record_dir": str(record_dir), "port": port_or_free(port) if port else 0},
        ready_log=_SERVING.pattern, ready_timeout=60.0)


def inspector_url(managed: Any) -> str:
    """The URL a started inspector printed (its log); '' when it printed none."""
    found = _SERVING.search(managed.log())
    return found.group(1) if found else ""


def keep_up(supervisor: Any, url: str, period: float = 0.5) -> None:
    """Keep the nodes up (the inspector at ``url``) until Ctrl-C or a node dies."""
    print(f"\nthe inspector stays up at {url} — press Ctrl-C to stop", flush=True)
    try:
        while True:
            supervisor.check()
            time.sleep(period)
    except KeyboardInterrupt:
        print("\nstopping", flush=True)
