"""Helpers for the multi-process ROS tests: a fleet of real node processes and a probe.

Every fleet runs in the test process's ROS domain (:mod:`taig_ros.testing.context`) under a
random namespace prefix, so fleets of different tests do not hear each other (and other test
runs on this machine have domains of their own). The nodes run under the project's supervisor
(:mod:`taig_ros.tools.supervisor`), as the demo's do. (It lives here, not in
:mod:`taig_ros.testing`, which may not import :mod:`taig_ros.tools`.)
"""
from __future__ import annotations

import time
import uuid
from dataclasses import dataclass
from pathlib import Path

from taig_core import Graph, save_graph
from taig_ros.testing.context import process_domain
from taig_ros.testing.probe import Probe
from taig_ros.testing.waiting import poll, wait_for
from taig_ros.tools.supervisor import ManagedProcess, NodeSpec, Supervisor

FAKES = "taig_ros.testing.fake_robots"
PEPPER = f"{FAKES}:FakePepperLibrary"
BAXTER = f"{FAKES}:FakeBaxterLibrary"
MEMORY = f"{FAKES}:FakeRobotMemory"
START_TIMEOUT = 90.0
"""Generous: node start-up is import-bound and this machine may be busy."""


def write_graphs(directory: Path) -> None:
    """The graphs the tests run."""
    directory.mkdir(parents=True, exist_ok=True)

    def count_loop(g: Graph, limit: int) -> None:
        g.add_action("set_counter", args=[0])
        g.add_loop("counter_less", args=[limit])
        g.add_action("inc_counter")
        g.add_end_loop()

    g = Graph("noop")
    g.add_action("say", args=["ready"])
    save_graph(directory / "noop.yaml", g)

    g = Graph("count")
    count_loop(g, 5)
    g.add_action("say", args=["counted"])
    save_graph(directory / "count.yaml", g)

    g = Graph("greet_ann")
    g.add_action("greet", args=["Ann"])
    count_loop(g, 4)
    g.add_action("say", args=["done"])
    save_graph(directory / "greet_ann.yaml", g)

    g = Graph("wait_forever")
    g.add_loop("always")
    g.add_end_loop()
    save_graph(directory / "wait_forever.yaml", g)

    g = Graph("spin_forever")
    g.add_loop("always")
    g.add_action("sleep", args=[0.05])
    g.add_end_loop()
    save_graph(directory / "spin_forever.yaml", g)

    g = Graph("nap")  # one 15 s primitive: three times the executor_timeout it must outlast
    g.add_action("sleep", args=[15.0])
    g.add_action("say", args=["rested"])
    save_graph(directory / "nap.yaml", g)

    g = Graph("nested")
    g.add_action("run_ig", args=["count"])
    g.add_action("queue_graph", args=["noop"])
    g.add_action("run_ig")
    g.add_action("say", args=["nested done"])
    save_graph(directory / "nested.yaml", g)

    g = Graph("broken")
    g.add_action("say", args=["before"])
    g.add_action("fail", args=["the gripper is stuck"])
    g.add_action("say", args=["never said"])
    save_graph(directory / "broken.yaml", g)

    g = Graph("unknown_pid")
    g.add_action("teleport", args=["mars"])
    save_graph(directory / "unknown_pid.yaml", g)

    g = Graph("long_nap")  # a 60 s primitive: only a halt ends it early
    g.add_action("sleep", args=[60.0])
    g.add_action("say", args=["woke up"])
    save_graph(directory / "long_nap.yaml", g)

    g = Graph("subtask_parent")  # a parent that goes on after its child is halted
    g.add_action("say", args=["parent started"])
    g.add_action("run_ig", args=["long_nap"])
    g.add_action("say", args=["parent continued"])
    save_graph(directory / "subtask_parent.yaml", g)

    g = Graph("nap_until_counted")  # halts when someone else sets the counter to 1000
    g.add_action("set_counter", args=[0])
    g.add_action("sleep", args=[60.0])
    g.add_action("say", args=["nap not halted"])
    g.set_halt_condition("counter_less", args=[1000], negation=True)
    save_graph(directory / "nap_until_counted.yaml", g)


@dataclass
class Fleet:
    """Processes of one test scenario (under one supervisor) and the probe that talks to
    them."""

    domain_id: int
    ns: str
    graph_dir: Path
    log_dir: Path
    supervisor: Supervisor
    probe: Probe

    @property
    def procs(self) -> dict[str, ManagedProcess]:
        """The fleet's processes by label."""
        return self.supervisor.processes

    def start(self, label: str, node: str, ros_args: list[str] = (), *,
              namespace: str | None = None, params: dict | None = None) -> ManagedProcess:
        """Start executable ``node`` (not waiting for it): ``namespace`` and ``params`` become
        its ``--ros-args``, followed by ``ros_args`` as they are."""
        spec = NodeSpec(label, node, namespace, dict(params or {}), arguments=list(ros_args))
        return self.supervisor.start(spec, wait=False)

    def server(self, label: str, robot_ns: str, library: str) -> ManagedProcess:
        return self.start(label, "primitive_server", namespace=robot_ns,
                          params={"library": library, "memory": MEMORY})

    def logs(self) -> str:
        return "\n".join(f"--- {label} ---\n{p.log()}" for label, p in self.procs.items())

    def run_until_done(self, graph: str, timeout: float = 30.0):
        """Run ``graph`` and wait for its outcome; the final status."""
        after = self.probe.run(graph)
        status = self.probe.wait_outcome(graph=graph, after=after, timeout=timeout)
        assert status is not None, f"no outcome for {graph}\n{self.logs()}"
        return status

    def wait_until_ready(self, graph: str = "noop", timeout: float = START_TIMEOUT) -> None:
        """Run ``graph`` until it completes (the executor and its server are up)."""
        last = [None]

        def completed() -> bool:
            after = self.probe.run(graph)
            last[0] = self.probe.wait_outcome(graph=graph, after=after, timeout=5.0)
            return last[0] is not None and last[0].last_outcome == "completed"

        wait_for(completed, timeout, lambda: f"the fleet to be ready: last status {last[0]}\n"
                 f"{self.logs()}", interval=0.3)

    def teach_and_run(self, spoken: str, name: str, steps: list[tuple[str, str]]) -> None:
        """Teach graph ``name`` ("I will teach you to <spoken>") by dialogue, each step
        ``(utterance, the manager's question)`` confirmed with "yes"; check it is saved, then
        run it by dialogue to completion."""
        dialogue = [(f"I will teach you to {spoken}", f"I will learn to {spoken}?"),
                    ("yes", "Ok, I am ready to learn. What is first?")]
        for step in steps:
            dialogue += [step, ("yes", "Ok, what's next?")]
        dialogue.append(("done learning", f"I have learned {name}."))
        for utterance, expected in dialogue:
            assert self.probe.say(utterance) == [expected], utterance
        assert (self.graph_dir / f"{name}.yaml").is_file()
        replies = self.probe.say(f"run {spoken}", replies=2, timeout=30.0)
        assert replies == [f"Running {name}.", f"Finished running {name} (completed)."], replies

    def wait_for_dialogue(self, timeout: float = START_TIMEOUT) -> None:
        """Ask the interactive manager something until it answers (every question asked
        answered, so no late reply is left over for a test: :func:`say_until_answered`)."""
        if say_until_answered(self.probe, "what can you do", timeout) is None:
            raise AssertionError(f"the interactive manager does not answer\n{self.logs()}")

    def ready_or_stopped(self, dialogue: bool = False) -> None:
        """Wait until the executor (and, with ``dialogue``, the interactive manager) answers;
        on any failure stop every process before re-raising."""
        try:
            self.wait_until_ready()
            if dialogue:
                self.wait_for_dialogue()
        except BaseException:
            self.stop_all()
            raise

    def stop_all(self) -> dict[str, int | None]:
        """Stop every process (the exit status of each) and the probe."""
        try:
            return self.supervisor.shutdown()
        finally:
            self.probe.close()

    def stop_all_cleanly(self) -> None:
        """:meth:`stop_all`, failing the test unless every process exited with status 0."""
        codes = self.stop_all()
        assert all(code == 0 for code in codes.values()), f"unclean exits {codes}\n{self.logs()}"


ANSWER_WAIT = 30.0
"""Seconds :func:`say_until_answered` waits for a reply before it says its utterance again:
well over a first dialogue turn (which may wait ``call_timeout`` for the library's description)
on a busy machine, so it says it again only when the utterance or its reply was lost."""
SETTLE_WAIT = 30.0
"""Seconds :func:`say_until_answered` waits, once answered, for the replies still owed."""


def say_until_answered(probe: Probe, text: str, timeout: float = START_TIMEOUT) -> str | None:
    """Say ``text`` to the interactive manager behind ``probe`` until it answers; the first
    reply (None when none came within ``timeout``).

    It is said only once the manager listens and its reply publisher is seen, and said again
    only after ``ANSWER_WAIT`` s without a reply. Every utterance gets exactly one reply, in
    order, so once answered this waits (up to ``SETTLE_WAIT`` s) until each time ``text`` was
    said has had its reply: none is left to arrive later, where a test would take it for the
    reply to an utterance of its own."""
    publisher = probe.publisher(f"{probe.ns}/dialogue/utterance")
    reply_topic = f"{probe.ns}/dialogue/reply"
    readers = [sub for sub in probe._subs if sub.topic_name == reply_topic]

    def matched() -> bool:
        return publisher.get_subscription_count() > 0 and all(
            sub.get_publisher_count() > 0 for sub in readers)

    with probe._cond:
        start = len(probe.replies)
    said = [0]
    deadline = time.monotonic() + timeout

    def say_once() -> bool:
        """Say ``text`` once both ends are matched; whether it was answered."""
        if not probe.wait_for(matched, min(max(deadline - time.monotonic(), 0.0), 10.0)):
            return False
        publisher.publish(probe._String(data=text))
        said[0] += 1
        return bool(probe.wait_for(lambda: len(probe.replies) > start,
                                   min(ANSWER_WAIT, max(deadline - time.monotonic(), 0.1))))

    if not poll(say_once, timeout, interval=0.01):
        return None
    probe.wait_for(lambda: len(probe.replies) >= start + said[0], SETTLE_WAIT)
    with probe._cond:
        return probe.replies[start]


def make_fleet(tmp_path: Path) -> Fleet:
    """A fleet with no processes yet: its graphs and log folder under ``tmp_path``."""
    domain = process_domain()
    ns = f"/t{uuid.uuid4().hex[:8]}"
    graph_dir = tmp_path / "graphs"
    write_graphs(graph_dir)
    log_dir = tmp_path / "logs"
    log_dir.mkdir(exist_ok=True)
    supervisor = Supervisor(log_dir, domain_id=domain, stop_timeout=10.0, handle_signals=False)
    probe = Probe(domain, ns)
    return Fleet(domain, ns, graph_dir, log_dir, supervisor, probe)


def dialogue_fleet(tmp_path: Path, baxter: bool = False) -> Fleet:
    """A fake pepper (and, with ``baxter``, a fake baxter) server in ``<ns>/<robot>``, an
    executor and an interactive manager in ``<ns>``, all pointed at pepper, answering; the
    probe watches what each robot says."""
    f = make_fleet(tmp_path)
    robots = {"pepper": PEPPER, **({"baxter": BAXTER} if baxter else {})}
    for robot in robots:
        f.probe.watch_said(f"{f.ns}/{robot}")
    for robot, library in robots.items():
        f.server(robot, f"{f.ns}/{robot}", library)
    common = {"library": f"{f.ns}/pepper", "graph_dir": str(f.graph_dir)}
    f.start("executor", "executor", namespace=f.ns,
            params={**common, "call_timeout": 3.0, "memory": MEMORY})
    f.start("im", "interactive_manager", namespace=f.ns, params=common)
    f.ready_or_stopped(dialogue=True)
    return f
