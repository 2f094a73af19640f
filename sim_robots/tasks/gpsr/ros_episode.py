"""Run given GPSR commands on the simulated robot over ROS, and score each: the fleet of
``config/launch/gpsr.launch.yaml`` and a scripted operator.

:func:`run_commands_ros` starts the fleet through the project's one launcher
(:class:`~taig_ros.tools.supervisor.Supervisor` with the launch file: the house simulator
``gpsr_sim``, ``frame_parser``, the primitive server with
:class:`~sim_robots.tasks.gpsr.ros_memory.GpsrRosMemory` and the executor over the thesis's
graph store), waits until its own topics are matched both ways, then runs the thesis's parent
graph (Listing 4.2) on the executor as often as the commands take — three per run, as in
process; each run is given its own three (one it did not take is ``not reached``, and is not
given to the next run). Its own node (a
:class:`~taig_ros.testing.probe.Probe`, in the fleet's ROS domain) plays the operator:

- when the robot says "Please give me a task" and then listens in the ``gpsr`` frameset (its
  ``speech/frameset``), the next command is published on ``speech/text``, where people's
  answers come too — so the command goes through the same frame parser as any speech;
- when the robot, beside it at the start, listens in another frameset, it answers as in
  process (:func:`~sim_robots.tasks.gpsr.episode.operator_answers`: yes, where the person is,
  where to take them); it always speaks :data:`SPEAK_DELAY` after the robot began to listen;
- stuck in a subtask (nothing said, the base still, for ``stuck_after`` wall seconds), it
  presses Stop Subtask on the robot's buttons (``tablet/touch`` on Pepper's tablet; the
  profile's ``buttons.press_topic``); stuck with no subtask to stop, and when the robot
  asks for a command and none is left, it halts the run (``executor/halt``). That decision is
  :class:`~sim_robots.tasks.gpsr.episode.Operator`'s, watching this module's view of the robot
  (:class:`RobotOverRos`), not a second copy of it.

:func:`gpsr_fleet` (a context manager: the fleet up and ready, stopped on the way out) and
:func:`serve_batch` (one parent run) are the two halves, for callers that act on the fleet
between or during runs.

Each command's :class:`~sim_robots.tasks.gpsr.episode.CommandResult` is made as the in-process
runner makes it (:func:`~sim_robots.tasks.gpsr.episode.served`), the referee
(:func:`~sim_robots.tasks.gpsr.referee.judge`) judging against the truths of ``sim/house_truth``
(:func:`~sim_robots.tasks.gpsr.truth_wire.referee_truth`): the latest one when the robot starts
to serve a command, and the one when it starts the next (or when the run ends).

By voice (:attr:`RosSettings.voice`, ``taig-gpsr run --ros --voice``): the fleet gets the
room's microphone and the speech recogniser (:func:`~sim_robots.tasks.gpsr.voice.voice_node_specs`),
the house's people speak, and the operator says its commands and answers on ``sim/voice/say``
(the ``operator`` voice) instead of ``speech/text``; it answers the recogniser's "Did you say
...?" about its last words yes or no and says them again when asked
(:func:`~sim_robots.tasks.gpsr.voice.confirmation_answer`).

Design: the operator and the referee read the robot's topics and the house's truth topic, as
people beside a real robot would; nothing reads the robot's memory. The nodes start through
the project's one launcher (docs/decisions/supervisor.md).
"""
from __future__ import annotations

import math
import threading
import time
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.episode import (
    MARK,
    NEXT,
    PER_RUN,
    CommandResult,
    EpisodeResult,
    Operator,
    operator_answers,
    served,
    subtask_graph_of,
)
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.language.parser import FrameParser
from sim_robots.tasks.gpsr.referee import Truth, judge
from sim_robots.tasks.gpsr.ros_world import yaw_of
from sim_robots.tasks.gpsr.store import PARENT_GRAPH, gpsr_store
from sim_robots.tasks.gpsr.truth_wire import referee_truth
from sim_robots.tasks.gpsr.voice import DEFAULT_SNR_DB, confirmation_answer, voice_node_specs
from sim_robots.world.config import config_dir
from sim_robots.world.voices import SAY
from taig_interfaces_py import Frame, HouseTruth, RunRequest, WireError, decode, names
from taig_ros.runtime import choose_domain
from taig_ros.tools.launch_file import load_launch
from taig_ros.tools.supervisor import Supervisor

LAUNCH_FILE = config_dir() / "launch" / "gpsr.launch.yaml"
"""The GPSR fleet's launch file."""
MOVED = 0.01
"""Odometry that moved the base less than this (m, or rad of heading) is not progress."""
SPEAK_DELAY = 0.3
"""Wall seconds the operator waits, once the robot listens, before speaking: the frame parser
hears the frameset and the words on two topics, and must switch before the words come."""
AT_START = 0.5
"""Metres from the designated start within which the robot is beside the operator."""


@dataclass(frozen=True)
class RosSettings:
    """How the fleet runs: the launch file and its arguments beyond arena, map and scenario
    (``robot``: '' = the first registered robot that can play GPSR; the namespace is its
    config's); where logs and pictures go; the ROS domain; how long a parent run may take
    (wall s)."""

    launch_file: Path = LAUNCH_FILE
    robot: str = ""
    time_scale: float = 1.0
    out_dir: Path = Path("out")
    log_dir: Path | None = None
    domain_id: int | None = None
    run_timeout: float = 900.0
    ready_timeout: float = 120.0
    voice: bool = False
    """People speak and the robot hears them (module doc)."""
    snr_db: float | None = DEFAULT_SNR_DB
    """With ``voice``: the room noise's SNR in dB (None: a clean room)."""


class RobotOverRos:
    """The robot as the scripted operator sees it over ROS: what it said, where its base went,
    what its tablet shows; the commands still to give; and the house's latest truth. The
    attribute names are the ones :class:`~sim_robots.tasks.gpsr.episode.Operator` reads."""

    scans = 0
    """Scans turn the base, so they show in :attr:`trace`."""

    def __init__(self, probe: Any, ns: str, start: tuple[float, float],
                 robot_topics: topics.RobotTopics | None = None, voice: bool = False) -> None:
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String

        self.probe, self.ns, self.start = probe, ns.rstrip("/"), start
        ends = self.topics = robot_topics or topics.topics_of(topics.gpsr_robot("", ns))
        """The robot's endpoints (its speaker, its buttons, ...)."""
        self._commands: list[str] = []
        self._given: str | None = None
        """The command said last, until the robot starts to serve it (says :data:`MARK`)."""
        self.replies: list[str] = []
        """What the operator answers, in order, when the robot listens beside it (set when the
        robot starts to serve a command: :func:`~sim_robots.tasks.gpsr.episode.operator_answers`)."""
        self.said: list[str] = []
        self.trace: list[tuple[float, float]] = []
        self.shown: tuple[str, ...] = ()
        self.on_say: Callable[[str], None] | None = None
        self._lock = threading.Condition()
        self._asked = self._listening = False
        self._last: tuple[float, float, float] | None = None
        self.sim_time = 0.0
        """The latest odometry stamp (sim seconds since the house started)."""
        self._truth: HouseTruth | None = None
        self._truth_seen = threading.Event()
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup

        # One at a time, in the order they came: the operator's answers follow the robot's
        # words, never overtake them.
        node, group = probe.node, MutuallyExclusiveCallbackGroup()

        def sub(endpoint: names.Endpoint, callback: Callable[[Any], None],
                msg_type: Any = String) -> Any:
            return node.create_subscription(msg_type, self._topic(endpoint), callback,
                                            endpoint.qos.to_profile(), callback_group=group)

        self._subscriptions = [
            sub(ends.speech, self._on_speech), sub(names.SPEECH_FRAMESET, self._on_frameset),
            sub(ends.buttons_show, self._on_tablet), sub(ends.odom, self._on_odom, Odometry),
            sub(ends.house_truth, self._on_truth)]
        self.voice = voice
        """The operator speaks on ``sim/voice/say`` (module doc)."""
        self._last_said: str | None = None
        self._awaiting = False  # by voice: spoke since the robot's last ordinary words
        self._text = probe.publisher(self._topic(SAY if voice else ends.speech_text),
                                     (SAY if voice else ends.speech_text).qos.to_profile())
        self._touch = probe.publisher(self._topic(ends.buttons_press),
                                      ends.buttons_press.qos.to_profile())
        self._string = String

    def _topic(self, endpoint: names.Endpoint) -> str:
        return endpoint.resolve(self.ns)

    @property
    def operator(self) -> list[str]:
        """The commands the robot has not taken yet: those still to say, and the one said
        until the robot acknowledges it (so the operator never takes a command in flight for
        none left)."""
        with self._lock:
            return ([self._given] if self._given is not None else []) + list(self._commands)

    # --- callbacks -----------------------------------------------------------------------------
    def _on_speech(self, msg: Any) -> None:
        text = msg.data
        answer = confirmation_answer(text, self._last_said) if self.voice else None
        with self._lock:
            self.said.append(text)
            self._lock.notify_all()
            mine = self._awaiting
            if answer is None:
                self._awaiting = False
            if text.startswith(NEXT[0]):
                self._asked = True
            elif text.startswith(MARK):
                self._given = None
        if answer is not None:
            if mine:  # the robot asks about what the operator said: answer, as they would
                self._speak(answer, remember=False)
            return
        if self.on_say is not None:
            self.on_say(text)
        self._give_command()

    def _on_frameset(self, msg: Any) -> None:
        # The ask and the frameset travel on two topics: either may come first.
        frameset = msg.data.strip()
        with self._lock:
            self._listening = frameset == "gpsr"
            reply = self.replies.pop(0) if frameset != "gpsr" and self.replies and \
                self._last is not None and math.dist(self._last[:2], self.start) <= AT_START \
                else None
        if reply is not None:
            self._speak(reply)
        self._give_command()

    def _speak(self, text: str, remember: bool = True) -> None:
        """Say ``text`` on ``speech/text`` (by voice: ``sim/voice/say``) after
        :data:`SPEAK_DELAY` (never in a callback); ``remember``: what a confirmation asks
        about."""
        if self.voice:
            import json

            with self._lock:
                if remember:
                    self._last_said = text
                self._awaiting = True
            data = json.dumps({"text": text, "voice": "operator"})
        else:
            data = text
        timer = threading.Timer(SPEAK_DELAY, self._text.publish, (self._string(data=data),))
        timer.daemon = True
        timer.start()

    def _give_command(self) -> None:
        """Say the next command once the robot asked for one and listens for it."""
        with self._lock:
            if not (self._asked and self._listening and self._commands):
                return
            self._asked = self._listening = False
            command = self._given = self._commands.pop(0)
        self._speak(command)

    def _on_tablet(self, msg: Any) -> None:
        import json

        try:
            labels = json.loads(msg.data)
        except ValueError:
            return
        if isinstance(labels, list):
            self.shown = tuple(str(label) for label in labels)

    def _on_odom(self, msg: Any) -> None:
        p = msg.pose.pose
        pose = (p.position.x, p.position.y, yaw_of(p.orientation))
        self.sim_time = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        last = self._last
        if last is None or math.dist(last[:2], pose[:2]) >= MOVED or \
                abs(math.remainder(pose[2] - last[2], math.tau)) >= MOVED:
            self._last = pose
            self.trace.append(pose[:2])

    def _on_truth(self, msg: Any) -> None:
        try:
            truth = decode(msg.data, HouseTruth)
        except WireError:
            return
        with self._lock:
            if self._truth is None or truth.seq >= self._truth.seq:
                self._truth = truth
        self._truth_seen.set()

    # --- what the runner asks ------------------------------------------------------------------
    def give(self, commands: Sequence[str]) -> None:
        """The commands of the next parent run (what is left of the last one is dropped: each
        run's results are those of its own commands)."""
        with self._lock:
            self._commands, self._given = list(commands), None
            self._asked = self._listening = False

    def connected(self) -> bool:
        """True once every topic the operator watches has its publisher matched, and the
        robot hears what the operator says and touches (a volatile message sent before that is
        lost: a first ask unheard would look like a stuck robot)."""
        return all(s.get_publisher_count() > 0 for s in self._subscriptions) and \
            self._text.get_subscription_count() > 0 and self._touch.get_subscription_count() > 0
    def press(self, label: str) -> None:
        """The operator presses ``label`` on the robot's buttons."""
        self._touch.publish(self._string(data=label))

    def truth(self, arena: Arena) -> Truth:
        """The referee's truth of the latest ``sim/house_truth``, with the answers to
        ``arena``'s talk phrases now (:func:`~sim_robots.tasks.gpsr.truth_wire.referee_truth`)."""
        with self._lock:
            truth = self._truth
        if truth is None:
            raise RuntimeError("no sim/house_truth has come from the house")
        return referee_truth(truth, arena)

    def wait_said(self, prefix: str, timeout: float) -> bool:
        """Wait (at most ``timeout`` s) until the robot's last words start with ``prefix``."""
        deadline = time.monotonic() + timeout
        with self._lock:
            while not (self.said and self.said[-1].startswith(prefix)):
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._lock.wait(min(left, 0.5))
            return True

    def wait_truth(self, timeout: float) -> bool:
        """Wait until the house's first truth came; True when it did."""
        return self._truth_seen.wait(timeout)


class _Halt:
    """What the operator's ``executor.cancel()`` does over ROS: ``executor/halt``."""

    def __init__(self, probe: Any) -> None:
        self.probe = probe

    def cancel(self) -> None:
        self.probe.halt()


def fleet_arguments(arena: Arena, house_map_path: Path, scenario: str | Path,
                    settings: RosSettings) -> dict[str, str]:
    """The launch arguments of one episode (the robot and its namespace from its config)."""
    robot = topics.gpsr_robot(settings.robot)
    return {"arena": str(arena.directory), "map": str(house_map_path),
            "scenario": str(scenario), "time_scale": repr(float(settings.time_scale)),
            "out_dir": str(settings.out_dir), "robot": robot.robot,
            "namespace": robot.namespace.strip("/")}


@dataclass
class GpsrFleet:
    """A running GPSR fleet: its supervisor, the operator's node (a
    :class:`~taig_ros.testing.probe.Probe`) and the operator's view of the robot."""

    supervisor: Any
    probe: Any
    robot: RobotOverRos


@contextmanager
def gpsr_fleet(arena: Arena, house_map_path: Path, scenario: str | Path,
               settings: RosSettings = RosSettings()) -> Iterator[GpsrFleet]:
    """Start the fleet of ``settings.launch_file`` for this house, wait until it is ready (the
    executor has the robot's library, the house its truth, the operator's topics are matched),
    and stop every node on the way out. Raises :class:`~taig_ros.tools.supervisor.SupervisorError`
    when a node does not come up or dies, TimeoutError when it is not ready in time."""
    from taig_ros.testing.probe import Probe  # deferred: rclpy only when the fleet runs

    launch = load_launch(settings.launch_file,
                         fleet_arguments(arena, house_map_path, scenario, settings))
    domain = settings.domain_id if settings.domain_id is not None else choose_domain()
    ns = next(spec.namespace for spec in launch.nodes if spec.executable == "primitive_server")
    robot_topics = topics.robot_topics(topics.gpsr_robot(settings.robot).profile, ns)
    specs = list(launch.nodes)
    if settings.voice:  # the launch file's voice:=true, its nodes started by module if need be
        for spec in specs:
            if spec.executable == "gpsr_sim":
                spec.parameters["voice"] = True
        specs += voice_node_specs(ns, str(arena.directory),
                                  speaker_topic=robot_topics.speech.name,
                                  snr_db=settings.snr_db)
    start = load_house_map(arena, house_map_path).start_pose[:2]
    with Supervisor(settings.log_dir or settings.out_dir / "logs", domain_id=domain) as fleet:
        probe = Probe(domain)
        try:
            robot = RobotOverRos(probe, ns, start, robot_topics, voice=settings.voice)
            fleet.start_all(specs)
            _wait_ready(probe, robot, fleet, settings.ready_timeout)
            yield GpsrFleet(fleet, probe, robot)
        finally:
            probe.close()


def run_commands_ros(arena: Arena, house_map_path: Path, scenario: str | Path,
                     commands: Sequence[str], *, parser: FrameParser | None = None,
                     stuck_after: float = 5.0, settings: RosSettings = RosSettings(),
                     on_result: Callable[[CommandResult], None] | None = None,
                     on_fleet: Callable[[Any, RobotOverRos], None] | None = None
                     ) -> EpisodeResult:
    """Serve ``commands`` in order in one simulated house over ROS (module doc) and return the
    same results as :func:`~sim_robots.tasks.gpsr.episode.run_commands`. ``on_result`` gets each
    command's result as soon as its run ended; ``on_fleet`` the probe and the robot's view
    before the fleet is stopped (to take pictures). Raises as :func:`gpsr_fleet`."""
    if stuck_after <= 0:
        raise ValueError(f"stuck_after must be positive, got {stuck_after}")
    parser = parser or FrameParser(arena)
    texts = list(commands)
    results: list[CommandResult] = []
    runs: list[str] = []
    with gpsr_fleet(arena, house_map_path, scenario, settings) as fleet:
        for first in range(0, len(texts), PER_RUN):
            runs.append(serve_batch(fleet, texts[first:first + PER_RUN], arena, parser,
                                    stuck_after=stuck_after, run_timeout=settings.run_timeout,
                                    results=results, on_result=on_result))
        if on_fleet is not None:
            on_fleet(fleet.probe, fleet.robot)
        return EpisodeResult(results, runs, list(fleet.robot.trace), fleet.robot.sim_time)


def _wait_ready(probe: Any, robot: RobotOverRos, fleet: Any, timeout: float) -> None:
    """Until the executor has the robot's library description, the house its truth, and the
    operator's topics are matched both ways."""
    deadline = time.monotonic() + timeout
    while probe.wait_status(lambda s: not s.library.startswith("<no library"), 1.0) is None \
            or not robot.wait_truth(0.0) or not robot.connected():
        fleet.check()
        if time.monotonic() > deadline:
            raise TimeoutError(f"the GPSR fleet was not ready within {timeout:.0f} s "
                               f"(executor status: {probe.latest_status()})")


def serve_batch(fleet: GpsrFleet, batch: Sequence[str], arena: Arena, parser: FrameParser, *,
                stuck_after: float = 5.0, run_timeout: float = 900.0,
                results: list[CommandResult] | None = None,
                on_result: Callable[[CommandResult], None] | None = None) -> str:
    """One run of the parent graph on ``fleet`` serving ``batch`` (at most three commands):
    each command's result is appended to ``results`` and passed to ``on_result``; returns how
    the run ended (an entry of ``EpisodeResult.runs``)."""
    probe, supervisor, robot = fleet.probe, fleet.supervisor, fleet.robot
    batch = list(batch)
    results = results if results is not None else []
    store = gpsr_store()
    marks: list[tuple[int, Truth]] = []
    stops: list[int] = []
    judged: list[Frame] = []
    frames = [parser.parse(text) for text in batch]

    def on_say(text: str) -> None:
        if text.startswith(MARK):
            now = robot.truth(arena)
            marks.append((len(robot.said) - 1, now))
            if len(marks) <= len(batch):
                replies, frame = operator_answers(arena, frames[len(marks) - 1], now)
                robot.replies = replies
                judged.append(frame)
    robot.on_say = on_say
    robot.give(batch)
    request_id = uuid.uuid4().hex
    operator = Operator(robot, _Halt(probe), stuck_after, stops, marks)
    with operator:
        probe.run_request(RunRequest(request_id=request_id, graph=PARENT_GRAPH))
        deadline = time.monotonic() + run_timeout
        status = None
        while status is None:
            status = probe.wait_status(lambda s: s.last_run_id == request_id
                                       and s.state == "idle", 1.0)
            supervisor.check()
            if status is None and time.monotonic() > deadline:
                probe.halt()
                status = probe.wait_status(lambda s: s.last_run_id == request_id
                                           and s.state == "idle", 30.0)
                if status is None:
                    raise TimeoutError(f"the parent run did not end within "
                                       f"{run_timeout:.0f} s, nor when halted")
    outcome = status.last_outcome
    if outcome == "completed":  # its last words and the executor's status come on two topics
        robot.wait_said(NEXT[1], 10.0)
    robot.on_say = None
    run = "ended" if operator.ended else outcome if outcome == "completed" \
        else f"{outcome}: {status.last_error}"
    final = robot.truth(arena)
    said = list(robot.said)
    for i, (text, frame) in enumerate(zip(batch, frames)):
        graph = subtask_graph_of(frame, store)
        if i >= len(marks):
            result = CommandResult(text, frame, graph, "not reached",
                                   judge(frame, [], final, final), ())
        else:
            result = served(said, marks, i, stops, text, frame, graph, final, judged[i])
        results.append(result)
        if on_result is not None:
            on_result(result)
    return run
