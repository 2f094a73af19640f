"""Running the matching game through the ROS nodes, and scoring it (used by the demo and tests).

:func:`game_node_specs` lists the nodes of one robot's game (simulator, human partner,
primitive server); :class:`GameObserver` is a small rclpy node that sends run requests to the
executor, switches its ``library`` parameter, and watches the robots' ``game/report`` against
the simulators' ``sim/table_truth`` to measure recognition accuracy.
"""
from __future__ import annotations

import json
import threading
import time
import uuid
from dataclasses import dataclass, field
from typing import Any

from sim_robots.robots.profiles import profile, robot_names
from taig_interfaces_py import ExecutorStatus, RunRequest, decode, encode, names
from taig_ros.runtime import SpinThread, configure_environment
from taig_ros.tools.supervisor import NodeSpec

TRUTH_STATE = {"face_down": "face_down", "face_up": "face_up", "removed": "empty"}


def game_node_specs(robot: str, *, seed: int | None = None, n_pairs: int = 0,
                    reaction_s: float | None = None, abandon_after_s: float | None = None,
                    out_dir: str = "out", renderer: str = "auto") -> list[NodeSpec]:
    """Simulator, human partner and primitive server of ``robot`` (a registered robot; its
    profile names the library and memory classes)."""
    robot_profile = profile(robot)
    ns = "/" + robot
    sim_params: dict[str, Any] = {"robot": robot, "n_pairs": n_pairs, "renderer": renderer,
                                  "snapshot_dir": out_dir, "speech_dir": f"{out_dir}/speech"}
    human_params: dict[str, Any] = {"robot": robot}
    server_params: dict[str, Any] = {"library": robot_profile.library,
                                     "memory": robot_profile.memory}
    if seed is not None:
        sim_params["seed"] = seed
        human_params["seed"] = seed + 1
        server_params["seed"] = seed
    if reaction_s is not None:
        human_params["reaction_s"] = reaction_s
    if abandon_after_s is not None:
        server_params["abandon_after_s"] = abandon_after_s
    return [
        NodeSpec(f"{robot}_sim", "robot_sim", ns, sim_params, ready_topic="sim/status",
                 ready_timeout=60.0),
        NodeSpec(f"{robot}_human", "human_partner", ns, human_params,
                 ready_topic="human_partner/status"),
        NodeSpec(f"{robot}_server", "primitive_server", ns, server_params,
                 node_name="primitive_server", ready_timeout=60.0),
    ]


def executor_spec(library: str, graph_dir: str, poll_period: float = 0.05,
                  call_timeout: float = 20.0) -> NodeSpec:
    """The executor node, initially bound to ``library`` (a server namespace)."""
    return NodeSpec("executor", "executor", None,
                    {"library": library, "graph_dir": graph_dir, "poll_period": poll_period,
                     "call_timeout": call_timeout}, ready_topic="/executor/status",
                    ready_timeout=60.0)


@dataclass
class RobotScore:
    """What was observed of one robot's game."""

    readings: int = 0
    slots: int = 0
    correct: int = 0
    final: dict[str, Any] = field(default_factory=dict)
    first_two_up: bool = False

    @property
    def accuracy(self) -> float | None:
        """Fraction of slot readings that matched the simulator (None before any)."""
        return self.correct / self.slots if self.slots else None


class GameObserver:
    """An rclpy node (spun on its own thread) that drives and watches the games of ``robots``
    (default: every registered robot)."""

    def __init__(self, robots: tuple[str, ...] | None = None) -> None:
        import rclpy
        from rcl_interfaces.srv import SetParameters
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        configure_environment()
        if not rclpy.ok():
            rclpy.init()
        self._string = String
        # deferred: rclpy after configure_environment()
        from taig_ros.transport.endpoints import LeanNode

        self.node = LeanNode(f"game_observer_{uuid.uuid4().hex[:6]}")
        robots = robot_names() if robots is None else tuple(profile(r).name for r in robots)
        self.scores = {robot: RobotScore() for robot in robots}
        self._truth: dict[str, dict[float, list]] = {robot: {} for robot in robots}
        self._pending: dict[str, list] = {robot: [] for robot in robots}
        self._lock = threading.Lock()
        self._status = None
        self._status_cond = threading.Condition(self._lock)
        for robot in robots:
            self.node.create_subscription(String, f"/{robot}/game/report",
                                          lambda m, r=robot: self._on_report(r, m), 100)
            self.node.create_subscription(String, f"/{robot}/sim/table_truth",
                                          lambda m, r=robot: self._on_truth(r, m), 100)
        status_ep = names.EXECUTOR_STATUS
        self.node.create_subscription(String, "/" + status_ep.name, self._on_status,
                                      status_ep.qos.to_profile())
        run_ep = names.EXECUTOR_RUN
        self._run_pub = self.node.create_publisher(String, "/" + run_ep.name,
                                                   run_ep.qos.to_profile())
        self._set_params = self.node.create_client(SetParameters, "/executor/set_parameters")
        self._snapshot = {robot: self.node.create_client(Trigger, f"/{robot}/sim/snapshot")
                          for robot in robots}
        self._trigger = Trigger
        self._spin = SpinThread([self.node])

    # ---- scoring ---------------------------------------------------------------------------
    def _on_truth(self, robot: str, msg: Any) -> None:
        data = json.loads(msg.data)
        with self._lock:
            truths = self._truth[robot]
            truths[data["stamp"]] = data["slots"]
            while len(truths) > 400:
                truths.pop(next(iter(truths)))
            pending, self._pending[robot] = self._pending[robot], []
        for report in pending:
            self._score(robot, report)

    def _on_report(self, robot: str, msg: Any) -> None:
        data = json.loads(msg.data)
        score = self.scores[robot]
        if data.get("event") == "state":
            score.final = data
            if len(data.get("face_up", [])) == 2:
                score.first_two_up = True
        elif "slots" in data:
            self._score(robot, data)

    def _score(self, robot: str, report: dict) -> None:
        with self._lock:
            truth = self._truth[robot].get(report["stamp"])
            if truth is None:
                # The image's truth may arrive after the report that used it; keep a few.
                if len(self._pending[robot]) < 50:
                    self._pending[robot].append(report)
                return
        by_slot = {entry["slot"]: entry for entry in truth}
        score = self.scores[robot]
        score.readings += 1
        for number, state, colour in report["slots"]:
            expected = by_slot.get(number)
            score.slots += 1
            if expected is not None and TRUTH_STATE[expected["state"]] == state \
                    and expected.get("colour") == colour:
                score.correct += 1

    # ---- executor --------------------------------------------------------------------------
    def _on_status(self, msg: Any) -> None:
        status = decode(msg.data, ExecutorStatus)
        with self._status_cond:
            self._status = status
            self._status_cond.notify_all()

    def wait_status(self, predicate, timeout: float) -> Any:
        """The first executor status satisfying ``predicate``; TimeoutError after ``timeout``."""
        deadline = time.monotonic() + timeout
        with self._status_cond:
            while self._status is None or not predicate(self._status):
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"executor status not reached within {timeout:.0f} s "
                                       f"(last: {self._status})")
                self._status_cond.wait(min(left, 0.5))
            return self._status

    def set_library(self, target: str, timeout: float = 20.0) -> None:
        """Set the executor's ``library`` parameter (refused while a graph runs)."""
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters

        if not self._set_params.wait_for_service(timeout_sec=timeout):
            raise TimeoutError("the executor's set_parameters service is not available")
        request = SetParameters.Request()
        request.parameters = [Parameter(name="library", value=ParameterValue(
            type=ParameterType.PARAMETER_STRING, string_value=target))]
        result = self._call(self._set_params, request, timeout)
        if not result.results[0].successful:
            raise RuntimeError(f"executor refused library {target}: {result.results[0].reason}")
        self.wait_status(lambda s: s.robot == target, timeout)

    def _call(self, client: Any, request: Any, timeout: float) -> Any:
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(timeout):
            client.remove_pending_request(future)
            raise TimeoutError(f"no answer from {client.srv_name} within {timeout:.0f} s")
        return future.result()

    def run_graph(self, graph: str, timeout: float) -> Any:
        """Ask the executor to run ``graph``; returns its final status."""
        # deferred: rclpy only with a ROS observer
        from taig_ros.transport.endpoints import wait_for_reader

        request_id = uuid.uuid4().hex
        # executor/run is volatile: a request sent before discovery matched it would be lost.
        if not wait_for_reader(self._run_pub, time.time() + min(timeout, 20.0)):
            raise TimeoutError("no executor subscribes to /executor/run")
        self._run_pub.publish(self._string(data=encode(RunRequest(request_id=request_id,
                                                                  graph=graph))))
        return self.wait_status(lambda s: s.last_run_id == request_id and s.state == "idle",
                                timeout)

    def wait_game_over(self, robot: str, timeout: float = 5.0) -> dict[str, Any]:
        """``robot``'s last game state once it says the game is over (or after ``timeout``).

        The game's final report travels on its own topic and can arrive after the executor's
        idle status, so a caller that saw the run complete waits here for it.
        """
        score = self.scores[robot]
        deadline = time.monotonic() + timeout
        while not score.final.get("over") and time.monotonic() < deadline:
            time.sleep(0.05)
        return score.final

    def snapshot(self, robot: str, timeout: float = 20.0) -> list[str]:
        """Ask ``robot``'s simulator to save its pictures; returns their paths."""
        client = self._snapshot[robot]
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"/{robot}/sim/snapshot is not available")
        result = self._call(client, self._trigger.Request(), timeout)
        if not result.success:
            raise RuntimeError(result.message)
        return result.message.split()

    def close(self) -> None:
        """Stop spinning and destroy the node."""
        self._spin.stop()
        self.node.destroy_node()
