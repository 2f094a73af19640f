"""A process supervisor for ROS 2 nodes (the project's stand-in for ``ros2 launch``).

It starts each node as a subprocess with its ``--ros-args``, waits until the node is up (its
name appears in the ROS graph, or a line of its log matches a pattern), keeps one log file per
node, and tears everything down — on :meth:`Supervisor.shutdown`, on leaving the ``with``
block, on Ctrl-C or SIGTERM — leaving no process behind: every child runs in its own process
group, which gets SIGINT, then SIGTERM, then SIGKILL; on Linux a child also dies with the
supervisor if the supervisor itself is killed.

Command line: ``python -m taig_ros.supervisor nodes.yaml`` starts the nodes a YAML file lists
and runs until Ctrl-C::

    log_dir: out/logs
    nodes:
      - name: pepper_sim
        executable: robot_sim
        namespace: /pepper
        parameters: {robot: pepper}
        ready: {topic: sim/status}    # or {node: robot_sim} or {log: "simulation up"}
"""
from __future__ import annotations

import ctypes
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

PACKAGE = "taig_ros"


class SupervisorError(RuntimeError):
    """A node could not be started, did not come up in time, or died."""


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_format_value(v) for v in value) + "]"
    return str(value)


@dataclass
class NodeSpec:
    """One node to run.

    ``executable`` is a console script (found next to the running Python first, then on PATH)
    or a full command list. Readiness, checked in this order: ``ready_topic`` (a topic, relative
    to the namespace or absolute, has a publisher), ``ready_log`` (a regular expression matched
    against the node's log), ``node_name`` (the node's ROS name appears in the graph).
    """

    name: str
    executable: str | list[str]
    namespace: str | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    remappings: dict[str, str] = field(default_factory=dict)
    node_name: str | None = None
    ready_log: str | None = None
    ready_topic: str | None = None
    ready_timeout: float = 30.0
    env: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", self.name):
            raise SupervisorError(f"node label {self.name!r} must be letters, digits, _ . -")
        if self.ready_timeout <= 0:
            raise SupervisorError(f"{self.name}: ready_timeout must be positive")

    def ros_args(self) -> list[str]:
        """The ``--ros-args`` part of the command line."""
        args = ["--ros-args"]
        if self.namespace:
            args += ["-r", f"__ns:={self.namespace}"]
        for src, dst in self.remappings.items():
            args += ["-r", f"{src}:={dst}"]
        for key, value in self.parameters.items():
            args += ["-p", f"{key}:={_format_value(value)}"]
        return args

    def command(self) -> list[str]:
        """The full command line."""
        if isinstance(self.executable, list):
            base = list(self.executable)
        else:
            local = Path(sys.executable).parent / self.executable
            found = str(local) if local.exists() else shutil.which(self.executable)
            if found is None:
                raise SupervisorError(f"{self.name}: executable {self.executable!r} not found "
                                      f"(next to {sys.executable} or on PATH)")
            base = [found]
        return base + self.ros_args()

    def ros2_run_line(self) -> str:
        """The equivalent command on a ROS 2 install (``ros2 run taig_ros ...``)."""
        exe = self.executable if isinstance(self.executable, str) else self.executable[-1]
        return shlex.join(["ros2", "run", PACKAGE, exe, *self.ros_args()])

    def full_topic(self) -> str | None:
        """The readiness topic, resolved against the namespace."""
        if not self.ready_topic:
            return None
        if self.ready_topic.startswith("/"):
            return self.ready_topic
        return f"{(self.namespace or '').rstrip('/')}/{self.ready_topic}"

    def full_node_name(self) -> str | None:
        """``/namespace/node_name``, when a node name is known."""
        if not self.node_name:
            return None
        if self.node_name.startswith("/"):
            return self.node_name
        ns = (self.namespace or "/").rstrip("/")
        return f"{ns}/{self.node_name}"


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

    @property
    def pid(self) -> int:
        """The child's process id (also its process group id)."""
        return self.process.pid

    def alive(self) -> bool:
        """True while the process runs."""
        return self.process.poll() is None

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
        try:
            text = self.log_path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return ""
        return "\n".join(text.splitlines()[-lines:])


class Supervisor:
    """Starts, watches and stops node processes. Use as a context manager.

    ``log_dir`` receives ``<name>.log`` per node. ``env`` is added to every child's environment
    (``ROS_AUTOMATIC_DISCOVERY_RANGE`` defaults to LOCALHOST). ``stop_timeout`` is how long each
    signal gets to work. ``handle_signals`` turns SIGTERM into a clean shutdown (Ctrl-C already
    is one) while the supervisor is open in the main thread.
    """

    def __init__(self, log_dir: str | Path = "out/logs", *, env: dict[str, str] | None = None,
                 stop_timeout: float = 5.0, handle_signals: bool = True) -> None:
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env = {**os.environ, **(env or {})}
        self.env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self.env.pop("ROS_LOCALHOST_ONLY", None)
        self.env.setdefault("PYTHONUNBUFFERED", "1")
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
                                 len(header.encode("utf-8")))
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
            import rclpy
            from rclpy.context import Context

            context = Context()
            rclpy.init(context=context, args=[])
            self._probe = rclpy.create_node(f"supervisor_probe_{os.getpid()}", context=context)
        return self._probe

    def check(self) -> None:
        """Raise :class:`SupervisorError` if any supervised node has died."""
        for name, managed in list(self.processes.items()):
            if not managed.alive():
                raise SupervisorError(f"{name} died with status {managed.process.returncode}; "
                                      f"log {managed.log_path}:\n{managed.log_tail()}")

    def stop(self, name: str, forget: bool = False) -> int | None:
        """Stop one node (SIGINT, then SIGTERM, then SIGKILL to its process group); returns
        its exit status. With ``forget`` the node is dropped from :attr:`processes` (so
        :meth:`check` no longer reports it)."""
        managed = self.processes.get(name)
        if managed is None:
            raise SupervisorError(f"no node labelled {name!r}")
        process = managed.process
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
        # Anything the node itself started shares its process group: leave none of it, and
        # return only once the kernel has really ended them (SIGKILL is not synchronous).
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        deadline = time.monotonic() + self.stop_timeout
        while _group_alive(process.pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        if forget:
            with self._lock:
                self.processes.pop(name, None)
        return process.returncode

    def shutdown(self) -> None:
        """Stop every node (most recently started first) and the readiness probe."""
        for name in reversed(list(self.processes)):
            self.stop(name)
        if self._probe is not None:
            context = self._probe.context
            self._probe.destroy_node()
            context.try_shutdown()
            self._probe = None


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


def load_specs(path: str | Path) -> tuple[list[NodeSpec], Path]:
    """Node specs and the log directory from a YAML file (see the module docstring)."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise SupervisorError(f"{path}: cannot read: {exc}") from exc
    if not isinstance(data, dict) or not isinstance(data.get("nodes"), list):
        raise SupervisorError(f"{path}: expected a mapping with a 'nodes' list")
    specs = []
    for i, entry in enumerate(data["nodes"]):
        if not isinstance(entry, dict) or "name" not in entry or "executable" not in entry:
            raise SupervisorError(f"{path}: node {i} needs at least 'name' and 'executable'")
        ready = entry.get("ready") or {}
        specs.append(NodeSpec(
            name=entry["name"], executable=entry["executable"],
            namespace=entry.get("namespace"), parameters=dict(entry.get("parameters") or {}),
            remappings=dict(entry.get("remappings") or {}), node_name=ready.get("node"),
            ready_log=ready.get("log"), ready_topic=ready.get("topic"), ready_timeout=float(entry.get("ready_timeout", 30.0))))
    return specs, Path(data.get("log_dir", "out/logs"))


def main(argv: list[str] | None = None) -> int:
    """``python -m taig_ros.supervisor nodes.yaml``: start the nodes, run until Ctrl-C."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m taig_ros.supervisor NODES.yaml", file=sys.stderr)
        return 2
    try:
        specs, log_dir = load_specs(argv[0])
        with Supervisor(log_dir) as supervisor:
            for spec in specs:
                took = supervisor.wait_ready(supervisor.start(spec, wait=False))
                print(f"up: {spec.name} ({took:.1f} s)  log: {log_dir / (spec.name + '.log')}",
                      flush=True)
            while True:
                supervisor.check()
                time.sleep(0.5)
    except KeyboardInterrupt:
        return 0
    except SupervisorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
