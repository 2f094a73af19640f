"""Halt -> the simulated robot stopped: ``executor/halt`` during a 60 s ``drive_for`` of Pepper.

Processes, all under the project's supervisor, on loopback in one private ROS domain: the
simulated Pepper (``robot_sim``, the demo's game scene), a ``primitive_server`` in ``/pepper``
hosting Pepper's memory (:class:`sim_robots.tasks.matching_game.pepper.PepperMemory`, whose ``drive_for`` follows the
call's cancel token) with one ``drive_for seconds vx wz`` primitive
(:class:`sim_robots.tasks.matching_game.pepper.PepperDriveLibrary`), and an ``executor`` bound to it; with
``--load N``, N CPU-bound processes.

Each round runs a one-node graph that drives the base for 60 s, waits until the simulator's
odometry shows the base moving, lets it drive a random 0.3-0.8 s more, calls ``executor/halt``
and records, from the moment the halt request is sent:

* *cmd_vel 0*: until the memory's zero command to the base arrives here (on ``cmd_vel``);
* *sim stopped*: until the simulator's base has stopped for good — the stamp of the first
  ``odom`` message (nav_msgs/Odometry, sampled from the physics at ``odom_rate_hz``, 50 Hz) with
  a zero twist after the last moving one, once the base has stayed still for 0.5 s; its
  resolution is the odometry period;
* *run ended*: until the executor reports the run cancelled.

Target (issue 14): halt -> stopped <= 200 ms. A base whose commands go quiet stops by itself after
0.5 s (the simulator's cmd_vel timeout); a figure near that means the halt did not reach it.

    .venv/bin/python benchmarks/halt_bench.py [--halts 10] [--load 2]

The figures depend on the machine and on what else runs on it.
"""
from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

NS = "/pepper"
GRAPH = "drive60"
START_TIMEOUT = 120.0
COMMAND_TIMEOUT_S = 0.5
"""The simulator stops a base whose cmd_vel went quiet this long (bridge.CMD_VEL_TIMEOUT_S)."""


class Watcher:
    """The probe's node, plus what it hears of the base: cmd_vel and odometry."""

    def __init__(self, domain_id: int) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry

        from taig_ros.testing.probe import Probe

        self.probe = Probe(domain_id)
        self.cond = threading.Condition()
        self.commands: list[tuple[float, float]] = []  # (arrival, |twist|)
        self.odoms: list[tuple[float, float, tuple[float, float]]] = []  # (stamp, |twist|, xy)
        node = self.probe.node
        node.create_subscription(Twist, f"{NS}/cmd_vel", self._on_command, 50,
                                 callback_group=self.probe.group)
        node.create_subscription(Odometry, f"{NS}/odom", self._on_odom, 50,
                                 callback_group=self.probe.group)

    @staticmethod
    def _speed(twist: Any) -> float:
        return abs(twist.linear.x) + abs(twist.linear.y) + abs(twist.angular.z)

    def _on_command(self, msg: Any) -> None:
        with self.cond:
            self.commands.append((time.time(), self._speed(msg)))
            self.cond.notify_all()

    def _on_odom(self, msg: Any) -> None:
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        position = msg.pose.pose.position
        with self.cond:
            self.odoms.append((stamp, self._speed(msg.twist.twist), (position.x, position.y)))
            self.cond.notify_all()

    def first(self, what: str, predicate: Any, timeout: float) -> Any:
        """The first of ``commands`` or ``odoms`` matching ``predicate``, waiting up to
        ``timeout``; SystemExit when none comes."""
        with self.cond:
            found = self.cond.wait_for(
                lambda: next((m for m in getattr(self, what) if predicate(m)), None), timeout)
        if found is None:
            raise SystemExit(f"error: no {what} message as expected within {timeout:.0f} s")
        return found

    def still_since(self, after: float) -> float | None:
        """The stamp after ``after`` from which every odometry received is still (the one after
        the last moving one); None while the newest one moves. Call under :attr:`cond`."""
        if not self.odoms or self.odoms[-1][1] > 0:
            return None
        moving = [stamp for stamp, speed, _ in self.odoms if speed > 0 and stamp > after]
        return next(stamp for stamp, speed, _ in self.odoms
                    if stamp > max(moving, default=after) and speed == 0)

    def restarts(self, after: float) -> bool:
        """Whether the base was still, then moved again, after ``after``."""
        with self.cond:
            speeds = [speed for stamp, speed, _ in self.odoms if stamp > after]
        return any(a == 0 and b > 0 for a, b in zip(speeds, speeds[1:]))

    def clear(self) -> None:
        with self.cond:
            self.commands.clear()
            self.odoms.clear()


def start_fleet(supervisor: Any, graph_dir: Path, load: int) -> None:
    """The simulated Pepper, its primitive server with the drive library, the executor and
    ``load`` busy loops, all under ``supervisor``; returns once each is up."""
    from sim_robots.tasks.matching_game.runner import executor_spec, game_node_specs
    from taig_ros.tools.supervisor import NodeSpec

    sim = game_node_specs("pepper", seed=3, out_dir=str(graph_dir.parent))[0]
    server = NodeSpec("pepper_server", "primitive_server", NS,
                      {"library": "sim_robots.tasks.matching_game.pepper:PepperDriveLibrary",
                       "memory": "sim_robots.tasks.matching_game.pepper:PepperMemory"},
                      node_name="primitive_server", ready_timeout=START_TIMEOUT)
    executor = executor_spec(NS, str(graph_dir))
    supervisor.start_all([sim, server, executor])
    for index in range(load):
        supervisor.start(NodeSpec(f"load{index}", [sys.executable, "-c", "while True: pass"]))


def wait_ready(watcher: Watcher) -> None:
    """Until the executor runs a graph on the server (a 0 s drive completes)."""
    probe = watcher.probe
    deadline = time.monotonic() + START_TIMEOUT
    while time.monotonic() < deadline:
        after = probe.run("drive0")
        status = probe.wait_outcome(graph="drive0", after=after, timeout=5.0)
        if status is not None and status.last_outcome == "completed":
            break
        time.sleep(0.5)
    else:
        raise SystemExit(f"error: the executor never ran drive0: {probe.latest_status()}")
    if probe.halt() is None:  # the halt service is discovered before anything is measured
        raise SystemExit("error: executor/halt does not answer")


def measure(watcher: Watcher, halts: int) -> list[dict[str, float]]:
    """One row of latencies (s) per halt."""
    probe = watcher.probe
    rows = []
    restarts = 0
    for _ in range(halts):
        watcher.clear()
        after = probe.run(GRAPH)
        running = probe.wait_status(lambda s, a=after: s.seq > a[0] and s.state == "running"
                                    and s.graph == GRAPH, 30.0)
        if running is None:
            raise SystemExit(f"error: {GRAPH} did not start: {probe.latest_status()}")
        watcher.first("odoms", lambda m: m[1] > 0, 20.0)  # the simulated base moves
        time.sleep(random.uniform(0.3, 0.8))
        halted = time.time()
        response = probe.halt()
        if response is None or not response.success:
            raise SystemExit(f"error: halt refused: {response}")
        command = watcher.first("commands", lambda m, h=halted: m[0] > h and m[1] == 0, 10.0)
        status = probe.wait_outcome(run_id=running.run_id, timeout=10.0)
        ended = time.time()
        if status is None or status.last_outcome != "cancelled":
            raise SystemExit(f"error: the halted run ended as {status}")
        # Stopped for good: the first still odometry after the last moving one, once the base
        # has been still for the simulator's cmd_vel timeout. (A memory starved of the CPU for
        # longer than that lets the simulator stop the base by itself before the halt's own
        # zero arrives; its next command moves it again, and that earlier stop does not count.)
        def settled(m: Any, h: float = halted) -> bool:
            since = watcher.still_since(h)
            return since is not None and m[0] >= since + COMMAND_TIMEOUT_S

        watcher.first("odoms", settled, 10.0)
        with watcher.cond:
            stopped = watcher.still_since(halted)
        if watcher.restarts(halted):
            restarts += 1
        rows.append({"command": command[0] - halted, "stopped": stopped - halted,
                     "ended": ended - halted})
    if restarts:
        print(f"note: in {restarts} of {halts} halts the simulator had stopped the starved base "
              f"by itself ({COMMAND_TIMEOUT_S} s without cmd_vel) before it moved again")
    return rows


def report(rows: list[dict[str, float]], load: int) -> None:
    load_text = f"{load} CPU-bound processes started by the benchmark" if load else "no added load"
    print(f"\nhalt during a 60 s drive_for of the simulated Pepper, {len(rows)} halts "
          f"({load_text}; domain {os.environ['ROS_DOMAIN_ID']})")
    print(f"{'from executor/halt sent until':<48} {'median ms':>9} {'max ms':>8}")
    labels = {"command": "the memory commands cmd_vel 0",
              "stopped": "the simulated base has stopped (odom stamp)",
              "ended": "the run is reported cancelled"}
    for key, label in labels.items():
        values = [row[key] for row in rows]
        print(f"{label:<48} {statistics.median(values) * 1e3:9.0f} {max(values) * 1e3:8.0f}")
    worst = max(row["stopped"] for row in rows)
    verdict = "met" if worst <= 0.2 else "MISSED"
    print(f"target: halt -> stopped <= 200 ms: worst {worst * 1e3:.0f} ms {verdict}"
          + ("  (near the 0.5 s cmd_vel timeout: the halt did not stop the base)"
             if worst >= COMMAND_TIMEOUT_S * 0.9 else ""))
    if hasattr(os, "getloadavg"):
        print(f"machine load while measuring: {os.getloadavg()[0]:.2f} (1 min) on "
              f"{os.cpu_count()} cores")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--halts", type=int, default=10, help="halt measurements (10)")
    parser.add_argument("--load", type=int, default=0, metavar="N",
                        help="start N CPU-bound processes while measuring (0)")
    options = parser.parse_args(argv)
    if options.halts < 1 or options.load < 0:
        parser.error("--halts must be at least 1 and --load at least 0")
    from taig_core import Graph, save_graph
    from taig_ros.runtime import choose_domain, configure_environment
    from taig_ros.tools.supervisor import Supervisor, SupervisorError

    configure_environment()
    domain_id = choose_domain()
    with tempfile.TemporaryDirectory(prefix="halt_bench_") as tmp:
        graph_dir = Path(tmp) / "graphs"
        graph_dir.mkdir()
        for name, seconds in ((GRAPH, 60.0), ("drive0", 0.0)):
            graph = Graph(name)
            graph.add_action("drive_for", args=[seconds, 0.1, 0.3])
            save_graph(graph_dir / f"{name}.yaml", graph)
        watcher = None
        try:
            with Supervisor(Path(tmp) / "logs", domain_id=domain_id) as supervisor:
                try:
                    start_fleet(supervisor, graph_dir, options.load)
                    watcher = Watcher(domain_id)
                    wait_ready(watcher)
                    rows = measure(watcher, options.halts)
                except SystemExit:
                    for label, process in supervisor.processes.items():
                        print(f"--- {label} ---\n{process.log()[-1500:]}", file=sys.stderr)
                    raise
                finally:
                    if watcher is not None:
                        watcher.probe.close()
        except SupervisorError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
    report(rows, options.load)
    return 0


if __name__ == "__main__":
    sys.exit(main())
