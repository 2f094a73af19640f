"""The project's one process launcher for ROS 2 nodes (its stand-in for ``ros2 launch``).

It starts each node as a subprocess with its ``--ros-args``, waits until the node is up (a topic
of it has a publisher, its name appears in the ROS graph, or a line of its log matches a
pattern), keeps one log file per node, and tears everything down — on
:meth:`Supervisor.shutdown`, on leaving the ``with`` block, on Ctrl-C or SIGTERM — leaving no
process behind: every child runs in its own process group, which gets SIGINT, then SIGTERM,
then SIGKILL; on Linux a child also dies with the supervisor if the supervisor itself is killed.

The demo, the benchmarks and the test fleets all start their nodes here, so there is one
environment setup (:func:`node_environment`: DDS on loopback, the ROS domain id, unbuffered
output) and one list of executables: the ``console_scripts`` entry points of the installed
``taig_ros`` distribution (:func:`entry_points`, with :class:`NodeSpec` in
:mod:`taig_ros.tools.node_spec`), read from its package metadata — the same
list ``ros2 run taig_ros <exec>`` resolves on a ROS install.

Command line, with a ROS 2 YAML launch file (:mod:`taig_ros.tools.launch_file`)::

    python -m taig_ros.tools.supervisor config/launch/matching_game.launch.yaml [name:=value ...]
        [--log-dir out/logs] [--domain-id N] [--show-args] [--print]

Design: a node is started as ``python -c "from <module> import <fn>; ..."`` from its entry
point, not through the console script on PATH, so the running interpreter and the package
metadata decide what runs (the scripts live in ``lib/taig_ros`` under colcon and in ``bin``
in a venv); the log's first line gives the equivalent ``ros2 run`` line. Dropped: a table of
executables kept by hand beside ``setup.py``, which drifted.
"""
from __future__ import annotations

import argparse
import ctypes
import os
import re
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from taig_ros.runtime import configure_environment
from taig_ros.tools.launch_file import LaunchError, load_launch, split_launch_arguments
from taig_ros.tools.node_spec import (  # defined there, re-exported here
    PACKAGE,
    NodeSpec,
    SupervisorError,
    entry_points,
    launcher_command,
)


def node_environment(domain_id: int | None = None,
                     base: dict[str, str] | None = None) -> dict[str, str]:
    """A copy of ``base`` (default: this process's environment) for a node: DDS discovery on
    this machine, the ROS domain ``domain_id`` (when given), unbuffered and uncoloured output
    (it goes to a log file), and rclpy's prefix as the runtime sets it."""
    env = dict(os.environ if base is None else base)
    configure_environment(env)
    if domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(domain_id)
    env["PYTHONUNBUFFERED"] = "1"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    return env


def _die_with_parent() -> None:  # runs in the child between fork and exec
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


@dataclass
class ManagedProcess:
    """A running node: its spec, process and log file."""

    spec: NodeSpec
    process: subprocess.Popen
    log_path: Path
    started: float
    output_start: int = 0
    """Where the node's own output begins in its log (after the command line)."""
    stop_timeout: float = 5.0
    """How long each signal of :meth:`stop` gets to work."""

    @property
    def pid(self) -> int:
        """The child's process id (also its process group id)."""
        return self.process.pid

    def alive(self) -> bool:
        """True while the process runs."""
        return self.process.poll() is None

    def log(self) -> str:
        """The whole log: the command line, then what the node has written so far."""
        try:
            return self.log_path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return ""

    def output(self) -> str:
        """What the node has written so far."""
        try:
            with open(self.log_path, "rb") as handle:
                handle.seek(self.output_start)
                return handle.read().decode("utf-8", errors="replace")
        except OSError:
            return ""

    def log_tail(self, lines: int = 15) -> str:
        """The last lines of the node's log."""
        return "\n".join(self.log().splitlines()[-lines:])

    def stop(self) -> int | None:
        """SIGINT, then SIGTERM, then SIGKILL to the node's process group, each given
        :attr:`stop_timeout`; returns the exit status once nothing of the group is left."""
        process = self.process
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if process.poll() is not None:
                break
            try:
                os.killpg(process.pid, signum)
            except ProcessLookupError:
                break
            try:
                process.wait(self.stop_timeout)
            except subprocess.TimeoutExpired:
                continue
        else:
            process.wait(self.stop_timeout)
        self._end_group()
        return process.returncode

    def kill(self) -> int | None:
        """SIGKILL the node's process group at once (it cannot say goodbye to DDS)."""
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self.process.wait(self.stop_timeout)
        self._end_group()
        return self.process.returncode

    def _end_group(self) -> None:
        # Anything the node itself started shares its process group: leave none of it, and
        # return only once the kernel has really ended them (SIGKILL is not synchronous).
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        deadline = time.monotonic() + self.stop_timeout
        while _group_alive(self.process.pid) and time.monotonic() < deadline:
            time.sleep(0.01)


class Supervisor:
    """Starts, watches and stops node processes. Use as a context manager.

    ``log_dir`` receives ``<name>.log`` per node. Every child gets :func:`node_environment`
    (in ROS domain ``domain_id`` when given) plus ``env``. ``stop_timeout`` is how long each
    signal gets to work. ``handle_signals`` turns SIGTERM into a clean shutdown (Ctrl-C
    already is one) while the supervisor is open in the main thread.
    """

    def __init__(self, log_dir: str | Path = "out/logs", *, domain_id: int | None = None,
                 env: dict[str, str] | None = None, stop_timeout: float = 5.0,
                 handle_signals: bool = True) -> None:
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = {**node_environment(domain_id), **(env or {})}
        self.domain_id = domain_id
        self.stop_timeout = stop_timeout
        self.processes: dict[str, ManagedProcess] = {}
        self._handle_signals = handle_signals
        self._old_handlers: dict[int, Any] = {}
        self._probe = None
        self._lock = threading.Lock()

    # ---- lifecycle ---------------------------------------------------------------------------
    def __enter__(self) -> Supervisor:
        if self._handle_signals and threading.current_thread() is threading.main_thread():
            self._old_handlers[signal.SIGTERM] = signal.signal(signal.SIGTERM, self._on_sigterm)
        return self

    def __exit__(self, *exc: Any) -> None:
        self.shutdown()
        for signum, handler in self._old_handlers.items():
            signal.signal(signum, handler)
        self._old_handlers.clear()

    @staticmethod
    def _on_sigterm(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt("SIGTERM")

    def start(self, spec: NodeSpec, wait: bool = True) -> ManagedProcess:
        """Start ``spec``'s node; with ``wait``, return only once it is up.

        Raises :class:`SupervisorError` (with the log's tail) when the process exits or does not
        come up within ``spec.ready_timeout``; the process is stopped first."""
        if spec.name in self.processes and self.processes[spec.name].alive():
            raise SupervisorError(f"a node labelled {spec.name!r} is already running")
        command = spec.command()
        log_path = self.log_dir / f"{spec.name}.log"
        log = open(log_path, "w", encoding="utf-8")  # noqa: SIM115 - owned by the child
        header = f"$ {shlex.join(command)}\n"
        if isinstance(spec.executable, str):
            header += f"# {spec.ros2_run_line()}\n"
        log.write(header)
        log.flush()
        try:
            process = subprocess.Popen(
                command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                env={**self.env, **spec.env}, start_new_session=True,
                preexec_fn=_die_with_parent if sys.platform.startswith("linux") else None)
        except OSError as exc:
            raise SupervisorError(f"{spec.name}: cannot start {command[0]}: {exc}") from exc
        finally:
            log.close()
        managed = ManagedProcess(spec, process, log_path, time.monotonic(),
                                 len(header.encode("utf-8")),
                                 spec.stop_timeout or self.stop_timeout)
        with self._lock:
            self.processes[spec.name] = managed
        if wait:
            try:
                self.wait_ready(managed)
            except BaseException:
                self.stop(spec.name)
                raise
        return managed

    def start_all(self, specs: list[NodeSpec]) -> dict[str, float]:
        """Start every node at once, then wait until each is up; seconds each took from its
        start. A node that fails to come up raises as :meth:`wait_ready` does."""
        started = [self.start(spec, wait=False) for spec in specs]
        return {managed.spec.name: self.wait_ready(managed) for managed in started}

    def wait_ready(self, managed: ManagedProcess) -> float:
        """Block until the node is up; returns the seconds it took."""
        spec = managed.spec
        deadline = managed.started + spec.ready_timeout
        pattern = re.compile(spec.ready_log) if spec.ready_log else None
        full_name = spec.full_node_name()
        topic = spec.full_topic()
        while True:
            if not managed.alive():
                raise SupervisorError(
                    f"{spec.name} exited with status {managed.process.returncode} before it "
                    f"was up; log {managed.log_path}:\n{managed.log_tail()}")
            if topic is not None:
                if self._probe_node().count_publishers(topic) > 0:
                    break
            elif pattern is not None:
                if pattern.search(managed.output()):
                    break
            elif full_name is not None:
                if full_name in self.node_names():
                    break
            else:
                break  # nothing to wait for
            if time.monotonic() > deadline:
                raise SupervisorError(f"{spec.name} was not up within {spec.ready_timeout:.0f} s;"
                                      f" log {managed.log_path}:\n{managed.log_tail()}")
            time.sleep(0.1)
        return time.monotonic() - managed.started

    def node_names(self) -> set[str]:
        """Fully qualified names of the nodes currently in the ROS graph."""
        probe = self._probe_node()
        return {(ns.rstrip("/") + "/" + name) for name, ns in
                probe.get_node_names_and_namespaces()}

    def _probe_node(self) -> Any:
        if self._probe is None:
            configure_environment()
            import rclpy  # deferred: rclpy only when probing, after configure_environment()
            from rclpy.context import Context

            context = Context()
            rclpy.init(context=context, args=[], domain_id=self.domain_id)
            from taig_ros.transport.endpoints import LeanNode  # deferred: imports rclpy

            self._probe = LeanNode(f"supervisor_probe_{os.getpid()}", context=context)
        return self._probe

    def check(self) -> None:
        """Raise :class:`SupervisorError` if any supervised node has died."""
        for name, managed in list(self.processes.items()):
            if not managed.alive():
                raise SupervisorError(f"{name} died with status {managed.process.returncode}; "
                                      f"log {managed.log_path}:\n{managed.log_tail()}")

    def stop(self, name: str, forget: bool = False) -> int | None:
        """Stop one node (:meth:`ManagedProcess.stop`); returns its exit status. With
        ``forget`` the node is dropped from :attr:`processes` (so :meth:`check` no longer
        reports it)."""
        managed = self.processes.get(name)
        if managed is None:
            raise SupervisorError(f"no node labelled {name!r}")
        code = managed.stop()
        if forget:
            with self._lock:
                self.processes.pop(name, None)
        return code

    def shutdown(self) -> dict[str, int | None]:
        """Stop every node (most recently started first) and the readiness probe; the exit
        status of each."""
        codes = {name: self.stop(name) for name in reversed(list(self.processes))}
        if self._probe is not None:
            context = self._probe.context
            self._probe.destroy_node()
            context.try_shutdown()
            self._probe = None
        return codes


def _group_alive(pgid: int) -> bool:
    """True while some process of group ``pgid`` is still running (zombies count as ended)."""
    try:
        entries = os.listdir("/proc")
    except OSError:  # no procfs: fall back to asking the kernel about the group
        try:
            os.killpg(pgid, 0)
        except (ProcessLookupError, PermissionError):
            return False
        return True
    for entry in entries:
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as handle:
                stat = handle.read()
        except OSError:
            continue
        fields = stat[stat.rfind(")") + 2:].split()  # after "pid (comm) "
        if len(fields) > 2 and fields[0] != "Z" and fields[2] == str(pgid):
            return True
    return False


def main(argv: list[str] | None = None) -> int:
    """``python -m taig_ros.tools.supervisor FILE.launch.yaml [name:=value ...]``: start the nodes,
    run until Ctrl-C (0) or until one of them dies (1); a bad launch file exits 2."""
    parser = argparse.ArgumentParser(
        prog="python -m taig_ros.tools.supervisor",
        description="Run the nodes of a ROS 2 YAML launch file under the taig_ros supervisor.")
    parser.add_argument("launch_file")
    parser.add_argument("arguments", nargs="*", metavar="name:=value",
                        help="launch arguments, as for ros2 launch")
    parser.add_argument("--log-dir", default="out/logs", help="one <label>.log per node")
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS_DOMAIN_ID of the nodes (default: inherited)")
    parser.add_argument("-s", "--show-args", action="store_true",
                        help="list the launch arguments and exit")
    parser.add_argument("-p", "--print", action="store_true", dest="print_only",
                        help="print each node's ros2 run line and exit")
    args = parser.parse_intermixed_args(sys.argv[1:] if argv is None else argv)
    try:
        description = load_launch(args.launch_file, split_launch_arguments(args.arguments))
    except LaunchError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.show_args:
        for arg in description.arguments.values():
            default = "(required)" if arg.default is None else f"(default: {arg.default!r})"
            print(f"    '{arg.name}': {arg.description or ''} {default}".rstrip())
        return 0
    if args.print_only:
        for spec in description.nodes:
            print(spec.ros2_run_line())
        return 0
    try:
        with Supervisor(args.log_dir, domain_id=args.domain_id) as supervisor:
            started = [supervisor.start(spec, wait=False) for spec in description.nodes]
            for managed in started:
                took = supervisor.wait_ready(managed)
                print(f"up: {managed.spec.name} ({took:.1f} s)  log: {managed.log_path}",
                      flush=True)
            while True:
                supervisor.check()
                time.sleep(0.5)
    except KeyboardInterrupt:
        return 0
    except SupervisorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


__all__ = ["PACKAGE", "ManagedProcess", "NodeSpec", "Supervisor", "SupervisorError", "entry_points",
           "launcher_command", "main", "node_environment"]


if __name__ == "__main__":
    sys.exit(main())
