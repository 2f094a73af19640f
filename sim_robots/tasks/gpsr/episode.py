"""Run given GPSR commands on the robot in the PyBullet house and score each (in process).

:func:`run_commands` builds one :class:`~sim_robots.tasks.gpsr.house.HouseWorld` from the
arena's map and a scenario, puts :class:`~sim_robots.tasks.gpsr.house_robot.HouseRobotWorld`
in it with the commands as the operator's, and runs the thesis's parent graph (Listing 4.2)
as often as it takes: the parent serves three commands per run, so four commands are two runs
in the same house (the robot's path and the people it moved carry over). When the commands run
out in the middle of a run, the operator ends that run at the robot's next "Please give me a
task" (reported as ``ended``, not as a failure of a command).

The scripted operator answers what the robot asks at the start (:data:`OPERATOR_ANSWERS`): yes
when asked to help carry or hold something, where the person named is (the truth), where to
take them (a beacon of another room, the same for the same command); asked where someone who
is not in the house is, it says nothing (the robot waits: a stuck case for Stop Subtask). The frame the referee
judges carries those answers (the ``beacon`` and ``destination`` the command left out); it is
back at the start, without the object of its own it gave, when the next command is given.

The scripted operator also watches the robot. When neither its words, its base nor its camera scans
changed for
``stuck_after`` wall seconds while a subtask runs (a person who never answers, a location
nobody gives), it presses Stop Subtask, as the thesis's operator does; stuck with no subtask
to stop, it cancels the run. Each command gets a :class:`CommandResult`: the text, its frame,
the subtask graph the parent queued for it, what became of it (:data:`OUTCOMES`) and the
referee's verdict (:func:`~sim_robots.tasks.gpsr.referee.judge`) against the house as it was
when the command was given.

Design: the subtask graph is named from the frame by the rule ``load_gpsr_by_frame`` applies
(:func:`subtask_graph_of`), not read back from the executor, so the report does not depend on
the executor's internals. This runner is in process; the same episode over ROS is
:mod:`sim_robots.tasks.gpsr.ros_episode`.
"""
from __future__ import annotations

import hashlib
import threading
import time
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sim_robots.tasks.gpsr.fake_world import OPERATOR_OBJECT
from sim_robots.tasks.gpsr.frame_plans import place_of, plan_of
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.house_map import HouseMap
from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.tasks.gpsr.language.frames import Sequence as FrameSequence
from sim_robots.tasks.gpsr.language.frames import frame_to_json
from sim_robots.tasks.gpsr.language.parser import FrameParser
from sim_robots.tasks.gpsr.library import GpsrLibrary, gpsr_memory
from sim_robots.tasks.gpsr.navigation import Planner
from sim_robots.tasks.gpsr.primitives import DESIGNATED_START, NOT_SERVED_GRAPH, STOP_SUBTASK
from sim_robots.tasks.gpsr.referee import Truth, Verdict, judge, take_truth
from sim_robots.tasks.gpsr.scenario import Scenario
from sim_robots.tasks.gpsr.store import gpsr_store
from sim_robots.tasks.gpsr.words import forms
from sim_robots.tasks.gpsr.world_api import Scan
from sim_robots.world.config import config_dir
from taig_core import CancelToken, Executor
from taig_core.formats import GRAPH_SUFFIXES
from taig_interfaces_py import Frame

PER_RUN = 3
"""Commands the parent graph takes per run (Listing 4.2: ``counter_less [3]``)."""
MARK = "The task (task "
"""How the parent starts to serve a command (its ``say_with_args``)."""
NEXT = ("Please give me a task", "GPSR has been completed")
OUTCOMES = ("done", "stopped", "not served", "not reached")
"""``done``: its subtask graph ran to its end; ``stopped``: Stop Subtask halted it; ``not
served``: the robot said what it understood and what was missing; ``not reached``: the run
ended (cancelled, failed) before the parent took it."""


OPERATOR_ANSWERS: dict[str, tuple[str, ...]] = {
    "placeobj": ("yes",), "deliverobjname": ("yes",), "deliverobjgesture": ("yes",),
    "guidenostart": ("where",), "guidenothing": ("where", "destination"),
    "guidenoend": ("destination",),
}
"""What the operator answers at the start, in order, per command frame: ``yes`` to a request
for help (``no`` when asked to bring an object that is nowhere in the house, :data:`FETCHED`); ``where`` the person named is; ``destination``, where to take them."""


FETCHED = ("deliverobjname", "deliverobjgesture")
"""Graphs that ask the operator to bring the object to deliver (Listings E.16, E.15): a yes
fetches it from wherever it is in the house."""


def _in_house(truth: Truth, what: str | None) -> bool:
    """True when an object that is (or is of) ``what`` lies or is held anywhere in the house
    (None: the command named none, and the operator's own object will do)."""
    if not what:
        return True
    key = normalise(what)
    return any(key in {normalise(f) for f in (*forms(o), *forms(truth.categories.get(o, "")))}
               for o in (*truth.objects, *truth.held))


def operator_answers(arena: Arena, frame: Frame | FrameSequence,
                     truth: Truth) -> tuple[list[str], Frame | FrameSequence]:
    """The operator's answers to the robot serving ``frame`` (:data:`OPERATOR_ANSWERS`, by the
    graph that serves it) in a house of ``truth``, and the frame completed with them (what
    the referee judges); a chained command gets its steps' answers in order."""
    if isinstance(frame, FrameSequence):
        replies: list[str] = []
        steps = []
        for step in frame.steps:
            said, completed = operator_answers(arena, step, truth)
            replies += said
            steps.append(completed)
        return replies, FrameSequence(frame.raw, tuple(steps))
    plan = plan_of(frame) if frame.frame is not None else None
    served_by = plan.graph if plan is not None and plan.graph is not None else frame.frame
    wanted = OPERATOR_ANSWERS.get(served_by or "", ())
    person = next((q for q in truth.people
                   if normalise(q.name) == normalise(frame.parameters.get("name", ""))), None)
    replies, completed = [], dict(frame.parameters)
    for what in wanted:
        if what == "yes":  # to bring an object that is nowhere in the house: no
            replies.append("no" if served_by in FETCHED and not _in_house(
                truth, frame.parameters.get("object") or frame.parameters.get("category"))
                else "yes")
        elif what == "where":
            where = person.location if person is not None and arena.location(
                person.location) is not None else person.room if person is not None else None
            if where is None:  # nobody of that name in the house: the operator is silent
                break
            replies.append(f"the {where}")
            completed.setdefault("beacon", where)
        else:
            away = sorted(loc.name for loc in arena.locations if loc.beacon
                          and (person is None or loc.room != person.room))
            goal = away[zlib.crc32(frame.raw.encode("utf-8")) % len(away)]
            replies.append(f"the {goal}")
            completed.setdefault("destination", goal)
    return replies, Frame(frame=frame.frame, raw=frame.raw, parameters=completed,
                          incomplete=frame.incomplete, missing=frame.missing,
                          unexpected=frame.unexpected)


@dataclass(frozen=True)
class CommandResult:
    """One command and what became of it."""

    command: str
    frame: Frame
    subtask_graph: str
    outcome: str
    """One of :data:`OUTCOMES`."""
    verdict: Verdict
    said: tuple[str, ...]
    """What the robot said while serving it."""

    def to_json(self) -> dict:
        """The result as one JSON object (the ``taig-gpsr run`` line)."""
        v = self.verdict
        return {"command": self.command, "frame": frame_to_json(self.frame),
                "subtask_graph": self.subtask_graph, "outcome": self.outcome,
                "score": {"scored": v.scored, "success": v.success, "why": v.why,
                          **({"steps": [m.to_json() for m in v.steps]} if v.steps else {})},
                "said": list(self.said)}


@dataclass
class EpisodeResult:
    """All the commands' results, how each parent run ended, and the robot's trail."""

    commands: list[CommandResult]
    runs: list[str]
    """Each parent run's outcome: ``completed``, ``ended`` (commands ran out), or the
    executor's outcome and error."""
    trace: list[tuple[float, float]] = field(default_factory=list)
    sim_time: float = 0.0

    @property
    def all_finished(self) -> bool:
        """Every command was taken and finished (done, stopped or explained)."""
        return all(c.outcome != "not reached" for c in self.commands)


def subtask_graph_of(frame: Frame | FrameSequence, store) -> str:
    """The graph ``load_gpsr_by_frame`` queues for ``frame``: a frame of the current set the
    graph the table maps it onto (:func:`~sim_robots.tasks.gpsr.frame_plans.plan_of`); a
    chained command its steps' graphs joined by ``+`` (as the parent's ``gpsr_sequence``
    queues them), or the not-served graph when a step cannot be served."""
    if isinstance(frame, FrameSequence):
        graphs, here = [], None
        for step in frame.steps:
            plan = plan_of(step, here)
            graph = _graph_of(step, plan, store)
            if graph == NOT_SERVED_GRAPH:
                return NOT_SERVED_GRAPH
            graphs.append(graph)
            here = place_of(plan.frame) or here
        return "+".join(graphs)
    return _graph_of(frame, plan_of(frame) if frame.frame is not None else None, store)


def _graph_of(frame: Frame, plan, store) -> str:
    if frame.frame is None or frame.incomplete or plan is None or plan.graph is None \
            or not store.exists(plan.graph):
        return NOT_SERVED_GRAPH
    return plan.graph


class _WatchedRobot(HouseRobotWorld):
    """The robot, counting its camera scans: a scan is progress, like a word or a step. With
    ``hear`` set (a voice episode, :class:`~sim_robots.tasks.gpsr.voice.VoiceChannel`), what
    the operator or a person says reaches the robot as the recogniser heard it."""

    scans = 0
    hear: Callable[[str, str, str], str] | None = None

    def parse(self, text: str, frameset: str) -> Frame:
        if self.hear is not None:
            who = "operator" if self.place.lower() == DESIGNATED_START else "person"
            text = self.hear(text, frameset, who)
        return super().parse(text, frameset)

    def scan(self, *, token: CancelToken | None) -> Scan:
        self.scans += 1
        return super().scan(token=token)


class Operator:
    """Presses Stop Subtask when the robot is stuck in a subtask, and ends a run when the robot
    asks for a command and none is left (module doc)."""

    def __init__(self, world: _WatchedRobot, executor: Executor, stuck_after: float,
                 stops: list[int], marks: list) -> None:
        self.world, self.executor, self.stuck_after = world, executor, stuck_after
        self.stops, self.marks = stops, marks
        self.expected = len(marks) + min(PER_RUN, len(world.operator))
        """How many commands this run takes: those left, at most the parent's three. Counted
        from the marks, not read off the operator's queue: the last command is off the queue
        before the robot says it takes it."""
        self.ended = False
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._watch, daemon=True, name="gpsr-operator")

    def none_left(self) -> bool:
        """True when the robot asks for a command and this run's commands were all taken."""
        said = self.world.said
        return bool(said) and said[-1].startswith(NEXT[0]) \
            and len(self.marks) >= self.expected and self.expected % PER_RUN != 0

    def _state(self) -> tuple[int, int, int]:
        return len(self.world.said), len(self.world.trace), self.world.scans

    def _watch(self) -> None:
        seen, since = self._state(), time.monotonic()
        while not self.done.wait(0.1):
            world = self.world
            if self.none_left():
                self.ended = True  # nothing left to say to it
                self.executor.cancel()
                return
            state = self._state()
            if state != seen:
                seen, since = state, time.monotonic()
            elif time.monotonic() - since > self.stuck_after:
                if STOP_SUBTASK not in world.shown:
                    self.executor.cancel()
                    return
                self.stops.append(len(self.marks))
                world.press(STOP_SUBTASK)
                since = time.monotonic()

    def __enter__(self) -> Operator:
        self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.done.set()
        self.thread.join()


def run_commands(arena: Arena, house_map: HouseMap, scenario: Scenario,
                 commands: Sequence[str], *, parser: FrameParser | None = None,
                 planner: Planner | None = None, stuck_after: float = 5.0,
                 renderer: str = "tiny", robot: str = "",
                 on_result: Callable[[CommandResult], None] | None = None,
                 on_house: Callable[[HouseWorld, HouseRobotWorld], None] | None = None,
                 hear: Callable[[str, str, str], str] | None = None
                 ) -> EpisodeResult:
    """Serve ``commands`` in order in one house (module doc). ``on_result`` is called with each
    command's result as soon as it is known (after its run); ``on_house`` with the house and the
    robot before the house is closed (to take pictures). ``robot`` names the robot that serves
    them ('' = the first registered robot that can play GPSR); its profile gives its body,
    base, head camera, voice and buttons, and every robot runs the same graphs. ``hear``
    (``hear(text, frameset, who)`` -> the text heard; ``who`` ``operator`` or ``person``)
    puts every human utterance through speech and the recogniser
    (:meth:`~sim_robots.tasks.gpsr.voice.VoiceChannel.hear`)."""
    if stuck_after <= 0:
        raise ValueError(f"stuck_after must be positive, got {stuck_after}")
    parser = parser or FrameParser(arena)
    store = gpsr_store()
    texts = list(commands)
    results: list[CommandResult] = []
    runs: list[str] = []
    with HouseWorld(arena, house_map, scenario, renderer=renderer) as house:
        world = _WatchedRobot(house, parser, [], planner=planner, robot=robot)
        world.hear = hear

        def truth() -> Truth:
            return take_truth(house, {q.name: q.location for q in world.people},
                              held=world.held, operator_at=world.operator_at,
                              operator_object=world.operator_object_at,
                              spoken_to=world.spoken_to)
        for first in range(0, len(texts), PER_RUN):
            batch = texts[first:first + PER_RUN]
            world.operator = list(batch)  # what a cancelled run left is not the next run's
            marks: list[tuple[int, Truth]] = []
            stops: list[int] = []
            judged: list[Frame] = []

            def on_say(text: str, marks=marks, batch=batch, judged=judged) -> None:
                if text.startswith(MARK):
                    now = truth()
                    marks.append((len(world.said) - 1, now))
                    world.operator_at, world.operator_object_at = DESIGNATED_START, None
                    world.held.pop(OPERATOR_OBJECT, None)
                    if len(marks) <= len(batch):
                        replies, frame = operator_answers(arena, parser.parse(
                            batch[len(marks) - 1]), now)
                        world.operator_replies = replies
                        judged.append(frame)
            world.on_say = on_say
            executor = Executor(GpsrLibrary(), gpsr_memory(world, arena, store), store,
                                poll_period=0.01)
            operator = Operator(world, executor, stuck_after, stops, marks)
            with operator:
                result = executor.run(store.load("gpsr"))
            outcome = result.outcome.value
            runs.append("ended" if operator.ended else outcome if outcome == "completed"
                        else f"{outcome}: {result.error}")
            final = truth()
            for i, text in enumerate(batch):
                frame = parser.parse(text)
                graph = subtask_graph_of(frame, store)
                if i >= len(marks):
                    results.append(CommandResult(text, frame, graph, "not reached",
                                                 judge(frame, [], final, final), ()))
                else:
                    results.append(served(world.said, marks, i, stops, text, frame, graph,
                                           final, judged[i]))
                if on_result is not None:
                    on_result(results[-1])
        world.on_say = None
        if on_house is not None:
            on_house(house, world)
        return EpisodeResult(results, runs, list(world.trace), world.sim_time)


def served(said_all: list[str], marks: list, i: int, stops: list[int], text: str,
            frame: Frame, graph: str, final: Truth, judged: Frame) -> CommandResult:
    """The result of the ``i``-th command of a run, which the parent took."""
    start = marks[i][0]
    end = marks[i + 1][0] if i + 1 < len(marks) else len(said_all)
    end = next((j for j in range(start + 1, end) if said_all[j].startswith(NEXT)), end)
    finished = end < len(said_all) and said_all[end].startswith(NEXT)
    after = marks[i + 1][1] if i + 1 < len(marks) else final
    said = said_all[start:end]
    outcome = "not reached" if not finished else "stopped" if (i + 1) in stops \
        else "not served" if graph == NOT_SERVED_GRAPH else "done"
    return CommandResult(text, frame, graph, outcome, judge(judged, said, marks[i][1], after),
                         tuple(said))


def graph_digests(store=None) -> dict[str, str]:
    """The SHA-256 of every graph file the GPSR store serves (``store``, default
    :func:`~sim_robots.tasks.gpsr.store.gpsr_store`), by its path under the config directory,
    sorted; a graph a higher layer holds shadows the lower one's file of that name. Every robot
    is served from these same files: ``taig-gpsr run`` and ``make gpsr`` print them per robot."""
    store = store or gpsr_store()
    root, digests, seen = config_dir().resolve(), {}, set()
    for layer in store.stores:
        for name in layer.names():
            if name in seen:
                continue
            path = next((layer.directory / (name + suffix) for suffix in GRAPH_SUFFIXES
                         if (layer.directory / (name + suffix)).is_file()), None)
            if path is None:
                continue
            seen.add(name)
            path = path.resolve()
            key = str(path.relative_to(root)) if path.is_relative_to(root) else str(path)
            digests[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return dict(sorted(digests.items()))


def read_commands(path: str | Path) -> list[str]:
    """The commands of a file, one per line; blank lines and ``#`` comments are skipped.
    ValueError names the file when it cannot be read, is not UTF-8 or holds no command."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot read the commands file: {exc}") from exc
    lines = [line.strip() for line in text.splitlines()]
    commands = [line for line in lines if line and not line.startswith("#")]
    if not commands:
        raise ValueError(f"{path}: no command in the file (one command per line)")
    return commands
