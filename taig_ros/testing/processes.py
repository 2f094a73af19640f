"""Run TAIG nodes as real subprocesses (for integration tests and benchmarks)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ENTRY_POINTS = {
    "primitive_server": "taig_ros.primitive_server",
    "executor": "taig_ros.executor_node",
    "interactive_manager": "taig_ros.interactive_manager_node",
}


def ros_environment(domain_id: int, base: dict[str, str] | None = None) -> dict[str, str]:
    """A copy of the environment for a node on loopback in ROS domain ``domain_id``."""
    env = dict(os.environ if base is None else base)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env["PYTHONUNBUFFERED"] = "1"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    return env


class NodeProcess:
    """One node in its own process, its output in ``log_dir/<label>.log``."""

    def __init__(self, node: str, ros_args: list[str], env: dict[str, str], log_dir: Path,
                 label: str | None = None) -> None:
        self.label = label or node
        self.log_path = Path(log_dir) / f"{self.label}.log"
        self._log = open(self.log_path, "ab")  # noqa: SIM115 - closed in stop()
        module = ENTRY_POINTS[node]
        command = [sys.executable, "-c",
                   f"import sys; from {module} import main; sys.exit(main())",
                   "--ros-args", *ros_args]
        self.process = subprocess.Popen(command, env=env, stdout=self._log,
                                        stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)

    @property
    def pid(self) -> int:
        return self.process.pid

    def alive(self) -> bool:
        """True while the process runs."""
        return self.process.poll() is None

    def log(self) -> str:
        """Everything the node printed so far."""
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def wait_for_log(self, text: str, timeout: float) -> bool:
        """Wait until ``text`` appears in the output (False on timeout or exit)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.log():
                return True
            if not self.alive():
                return text in self.log()
            time.sleep(0.05)
        return False

    def stop(self, timeout: float = 10.0) -> int:
        """SIGINT, then SIGKILL after ``timeout`` s; the exit status."""
        if self.alive():
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5.0)
        self._log.close()
        return self.process.returncode

    def kill(self) -> None:
        """SIGKILL: the node dies without saying goodbye to DDS."""
        self.process.kill()
        self.process.wait(5.0)
