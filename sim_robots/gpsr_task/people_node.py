"""The house's simulated people on ROS: they hear the robot and answer it on ``speech/text``.

A node of its own (``gpsr_people``, in the robot's namespace) in the house simulator's process,
sharing its :class:`~sim_robots.gpsr_task.house_node.HouseSimNode`: it hears what the robot
says (``speech``) and which frameset the robot's front end listens in (``speech/frameset``,
which the robot publishes each time it begins listening). The person the robot addresses is
the one nearest to it in its room, within ``hearing_distance``; they answer by the one
dialogue rule of :meth:`sim_robots.gpsr_task.fake_world.FakePerson.answer` — yes or no as
scripted helpful, "my name is …", their question; nothing when scripted never to answer — after
``answer_delay`` sim seconds (a person takes a moment; the robot's parser has its frameset by
then).

When a person answers: once the robot has both spoken and begun listening in a dialogue
frameset (``yesno``, ``names``, ``questions``) since the last answer, in either order (the
thesis's graphs do both: "what is your name?" after ``begin_frame_listen``, "would you follow
me?" before it). One question gets one answer; what the robot says after it is not asked
again until it listens anew. A person who says yes follows the robot
(:meth:`~sim_robots.gpsr_task.house_node.HouseSimNode.follow`) until the first thing the robot
says after leading them at least :data:`RELEASE_AFTER` m ("we have reached our destination"),
as the fake world releases a follower after the next move.

Design: the frameset says what kind of answer is asked for, as in the fake world. Dropped:
reading the kind of question from the robot's sentence (a second copy of the graphs' wording).
"""
from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from sim_robots.gpsr_task import topics
from sim_robots.gpsr_task.fake_world import FakePerson
from taig_interfaces_py import names

if TYPE_CHECKING:
    from sim_robots.gpsr_task.house_node import HouseSimNode

DIALOGUE_FRAMESETS = frozenset({"yesno", "names", "questions"})
"""The framesets in which the robot listens to a person (the others are the operator's)."""
RELEASE_AFTER = 1.0
"""Metres a follower is led before the robot's next words release them."""
CHECK_PERIOD_S = 0.02
"""Wall seconds between checks for answers that are due."""


class PeopleNode:
    """The scenario's people as a ROS node (module doc)."""

    def __init__(self, node: Any, sim: HouseSimNode) -> None:
        from std_msgs.msg import String

        self.node = node
        self.sim = sim
        self._string = String
        self.people = {q.name: FakePerson.of(q) for q in sim.house.scenario.people}
        self.heard: list[str] = []
        """What the robot said, in order."""
        self.answered: list[tuple[str, str]] = []
        """(person, answer) for every answer given, in order."""
        self.unanswered: list[tuple[str | None, str]] = []
        """(person or None for nobody near, frameset) for every question left unanswered."""
        self._lock = threading.Lock()
        self._frameset: str | None = None
        self._listening = False  # the robot began listening since the last answer
        self._asked = False  # the robot spoke since the last answer
        self._due: list[tuple[float, str, str]] = []  # (sim time, person, text)
        self._spin: Any = None
        self.text_pub = node.create_publisher(String, topics.SPEECH_TEXT.name,
                                              topics.SPEECH_TEXT.qos.to_profile())
        node.create_subscription(String, topics.SPEECH.name, self._on_speech,
                                 topics.SPEECH.qos.to_profile())
        node.create_subscription(String, names.SPEECH_FRAMESET.name, self._on_frameset,
                                 names.SPEECH_FRAMESET.qos.to_profile())
        node.create_timer(CHECK_PERIOD_S, self._say_due)

    @classmethod
    def start(cls, sim: HouseSimNode) -> PeopleNode:
        """A people node beside ``sim``'s node (same context and namespace), spun on a thread
        of its own."""
        import rclpy

        from taig_ros.runtime import SpinThread

        host = sim.node
        node = rclpy.create_node("gpsr_people", namespace=host.get_namespace(),
                                 context=host.context)
        people = cls(node, sim)
        people._spin = SpinThread([node], num_threads=1, context=host.context)
        return people

    # ---- hearing ----------------------------------------------------------------------------
    def _on_speech(self, msg: Any) -> None:
        text = msg.data.strip()
        if not text:
            return
        released = self.sim.release_followers(RELEASE_AFTER)
        with self._lock:
            self.heard.append(text)
            self._asked = True
        if released:
            self.node.get_logger().info(f"released {', '.join(released)}")
        self._consider()

    def _on_frameset(self, msg: Any) -> None:
        with self._lock:
            self._frameset = msg.data.strip()
            self._listening = True
        self._consider()

    def _consider(self) -> None:
        with self._lock:
            frameset = self._frameset
            if not (self._asked and self._listening and frameset in DIALOGUE_FRAMESETS):
                return
            self._asked = self._listening = False
        name = self.sim.addressed_person(self.sim.params.hearing_distance)
        if name is None:
            self.node.get_logger().info(f"nobody is near enough to answer ({frameset})")
            with self._lock:
                self.unanswered.append((None, frameset))
            return
        person = self.people[name]
        if person.follows(frameset):
            self.sim.follow(name)
        reply = person.answer(frameset)
        if reply is None:
            self.node.get_logger().info(f"{name} does not answer ({frameset})")
            with self._lock:
                self.unanswered.append((name, frameset))
            return
        with self._lock:
            self._due.append((self.sim.sim_time + self.sim.params.answer_delay, name, reply))

    def _say_due(self) -> None:
        now = self.sim.sim_time
        with self._lock:
            due = [d for d in self._due if d[0] <= now]
            self._due = [d for d in self._due if d[0] > now]
        for _, name, reply in due:
            self.text_pub.publish(self._string(data=reply))
            with self._lock:
                self.answered.append((name, reply))
            self.node.get_logger().info(f"{name} answers: {reply}")

    def close(self) -> None:
        """Stop spinning and destroy the node."""
        if self._spin is not None:
            self._spin.stop()
            self._spin = None
        self.node.destroy_node()
