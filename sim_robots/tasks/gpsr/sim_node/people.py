"""The house's simulated people on ROS: they hear the robot and answer it on ``speech/text``.

A node of its own (``gpsr_people``, in the robot's namespace) in the house simulator's process,
sharing its state and its people (:mod:`.followers`, :mod:`.handovers`): it hears what the robot
says (``speech``) and which frameset the robot's front end listens in (``speech/frameset``,
which the robot publishes each time it begins listening). The person the robot addresses is
the one it faces in its room, within ``hearing_distance``
(:func:`~sim_robots.tasks.gpsr.navigation.addressee`, the in-process house's rule too; the
robot goes up to whom it means to ask); they answer by the one
dialogue rule of :meth:`sim_robots.tasks.gpsr.fake_world.FakePerson.answer` — yes or no as
scripted helpful, "my name is …", their question; nothing when scripted never to answer — after
``answer_delay`` sim seconds (a person takes a moment), and at least
:data:`MIN_WALL_DELAY_S` wall seconds (the robot's parser has its frameset by then).

When a person answers: once the robot has both spoken and begun listening in a dialogue
frameset (``yesno``, ``names``, ``questions``) since the last answer, in either order (the
thesis's graphs do both: "what is your name?" after ``begin_frame_listen``, "would you follow
me?" before it). One question gets one answer; what the robot says after it is not asked
again until it listens anew. A person who says yes follows the robot
(:meth:`.followers.Followers.follow`) until the first thing the robot says after leading them
at least :data:`RELEASE_AFTER` m ("we have reached our destination"), as the fake world
releases a follower after the next move. A person the robot asked to walk ahead ("I will
follow you", :func:`~sim_robots.tasks.gpsr.fake_world.asked_to_lead`) walks instead to the
place it named last, or one of their own (:func:`~sim_robots.tasks.gpsr.fake_world.lead_goal`;
:meth:`.followers.Followers.lead`), the robot following them — setting off at the robot's
first words after their yes ("Please go ahead"), not while it still waits for the answer.

Carrying, by the fake world's rules (:mod:`sim_robots.tasks.gpsr.fake_world`): who says yes
takes up the object the robot named since the last answer
(:func:`~sim_robots.tasks.gpsr.fake_world.named_object`) when it lies in the robot's room;
released, they hand it to the person the robot asks to take it
(:data:`~sim_robots.tasks.gpsr.fake_world.HAND_OVER`: "please take it from my operator"), to
the operator at the start, or leave it on the placement at hand when the robot moves on
(:meth:`.handovers.Handovers.hand_over`). At the designated start the operator answers, not
the house's people: a yes the operator says on ``speech/text`` (what arrives there that our
people did not say) to a yes/no question makes the operator follow and take up the named
object (anywhere), else hand over their own object; the operator is back at the start when
the robot asks for the next command there (frameset ``gpsr``).

The frameset says what kind of answer is asked for, as in the fake world: the robot's sentence
is not read for it (that would copy the graphs' wording).

By voice (parameter ``voice``, issue 22): the people say their answers on ``sim/voice/say`` in
the ``person`` voice, the room's microphone speaks them into the robot's ``audio/in``, and the
recogniser's text comes back on ``speech/text`` (compared with ours without case and
punctuation). The recogniser's "Did you say ...?" about what one of ours said last is answered
yes or no, "Please say it again" with the answer again
(:func:`~sim_robots.tasks.gpsr.voice.confirmation_answer`); neither counts as the robot's words.
"""
from __future__ import annotations

import collections
import json
import threading
import time
from typing import Any

from sim_robots.tasks.gpsr.fake_world import (
    HAND_OVER,
    OPERATOR,
    FakePerson,
    asked_to_lead,
    lead_goal,
    named_object,
)
from sim_robots.tasks.gpsr.language.arena import normalise
from sim_robots.tasks.gpsr.sim_node.followers import Followers
from sim_robots.tasks.gpsr.sim_node.handovers import Handovers
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import publisher, subscription
from sim_robots.tasks.gpsr.voice import confirmation_answer
from sim_robots.world.voices import SAY
from taig_interfaces_py import names
from taig_ros.runtime import SpinThread

DIALOGUE_FRAMESETS = frozenset({"yesno", "names", "questions"})
"""The framesets in which the robot listens to a person (the others are the operator's)."""
RELEASE_AFTER = 1.0
"""Metres a follower is led before the robot's next words release them."""
MIN_WALL_DELAY_S = 0.1
"""Wall seconds an answer waits at least, however fast the house runs: the robot's frame
parser hears the frameset on another topic and must have switched before the words come."""
CHECK_PERIOD_S = 0.02
"""Wall seconds between checks for answers that are due."""


class PeopleNode:
    """The scenario's people as a ROS node (module doc): built from the house's parts,
    :meth:`setup` beside the house's node, :meth:`shutdown` at the end."""

    def __init__(self, state: HouseState, following: Followers, handovers: Handovers) -> None:
        self.state = state
        self.following = following
        self.handovers = handovers
        self.people = {q.name: FakePerson.of(q, state.house.arena)
                       for q in state.house.scenario.people}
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
        self._due: list[tuple[float, float, str, str]] = []  # (sim t, wall t, person, text)
        self._leads: dict[str, str] = {}
        """person -> where they will walk ahead of the robot, once their yes is said."""
        self._ready: dict[str, str] = {}
        """Leads whose yes was said: they set off at the robot's next words ("Please go
        ahead"), not while it is still listening, so that it can keep them in sight."""
        self._asked_from = 0  # what the robot said since the last answer: heard[_asked_from:]
        self._ours: collections.deque[str] = collections.deque()  # our answers, to come back
        self.voice = bool(getattr(state.params, "voice", False))
        self.say_pub: Any = None  # by voice: sim/voice/say (made in setup)
        self._last_ours: str | None = None  # by voice: our last answer, until the robot goes on
        self.node: Any = None
        self._spin: Any = None

    def setup(self, host: Any) -> None:
        """Create the people's node beside ``host`` (same context and namespace), its
        endpoints, and spin it on a thread of its own."""
        from std_msgs.msg import String  # deferred: see wiring

        from taig_ros.transport.endpoints import LeanNode  # deferred: see wiring

        self._string = String
        self.node = node = LeanNode("gpsr_people", namespace=host.get_namespace(),
                                    context=host.context)
        ours = self.state.topics
        self.text_pub = publisher(node, ours.speech_text)
        self.say_pub = publisher(node, SAY) if self.voice else None
        subscription(node, ours.speech, self._on_speech)
        subscription(node, ours.speech_text, self._on_heard)
        subscription(node, names.SPEECH_FRAMESET, self._on_frameset)
        node.create_timer(CHECK_PERIOD_S, self._say_due)
        self._spin = SpinThread([node], context=host.context)

    # ---- hearing ----------------------------------------------------------------------------
    def _on_speech(self, msg: Any) -> None:
        text = msg.data.strip()
        if not text:
            return
        if self.voice and self._confirm(text):
            return
        released = self.handovers.release_followers(RELEASE_AFTER)
        hearer = None if self.following.at_start() else self.following.addressed_person(
            self.state.params.hearing_distance)
        if hearer is not None:
            with self.state.lock:
                self.state.spoken_to.append(hearer)
        with self._lock:
            self.heard.append(text)
            self._asked = True
            ready, self._ready = self._ready, {}
        for name, goal in ready.items():
            self.following.lead(name, goal)
        if any(phrase in normalise(text) for phrase in HAND_OVER):
            self.handovers.hand_over([text])
        if released:
            self.node.get_logger().info(f"released {', '.join(released)}")
        self._consider()

    def _on_frameset(self, msg: Any) -> None:
        frameset = msg.data.strip()
        with self._lock:
            self._frameset = frameset
            self._listening = True
        if frameset == "gpsr" and self.following.at_start():
            self.following.operator_back()  # the operator gives the next command from the start
        self._consider()

    def _confirm(self, text: str) -> bool:
        """By voice: answer the recogniser's question about our last answer; True when
        ``text`` was such a question (or a request to say it again), ours or not."""
        with self._lock:
            last = self._last_ours
        answer = confirmation_answer(text, last if last is not None else "")
        if answer is None:
            with self._lock:
                self._last_ours = None  # the robot went on: the next question is not ours
            return False
        if last is not None:
            with self._lock:
                self._due.append((self.state.sim_time, time.monotonic() + MIN_WALL_DELAY_S,
                                  "(confirming)", answer))
        return True

    @staticmethod
    def _plain(text: str) -> str:
        return normalise(text).strip(" .!?,")

    def _on_heard(self, msg: Any) -> None:
        """What the robot hears that is not our people's: the operator's words. A yes at the
        start, to a yes/no question, is the operator agreeing to help."""
        text = msg.data.strip()
        with self._lock:
            if self._ours and (self._ours[0] == text or (
                    self.voice and self._plain(self._ours[0]) == self._plain(text))):
                self._ours.popleft()
                return
            frameset = self._frameset
        if frameset == "yesno" and normalise(text) in self.state.house.arena.yes \
                and self.following.at_start():
            self.following.follow(OPERATOR)
            self.handovers.take_up(OPERATOR, self._named())
        with self._lock:  # an answer: what the robot says next asks about something new
            self._asked_from = len(self.heard)

    def _named(self) -> str | None:
        """The object the robot named last since the last answer."""
        with self._lock:
            words = self.heard[self._asked_from:]
        return named_object(self.state.house.arena, words)

    def _consider(self) -> None:
        with self._lock:
            frameset = self._frameset
            if not (self._asked and self._listening and frameset in DIALOGUE_FRAMESETS):
                return
            self._asked = self._listening = False
        name = None if self.following.at_start() else self.following.addressed_person(
            self.state.params.hearing_distance)  # at the start the operator answers
        if name is None:
            self.node.get_logger().info(f"nobody is near enough to answer ({frameset})")
            with self._lock:
                self.unanswered.append((None, frameset))
            return
        person = self.people[name]
        with self._lock:
            words = self.heard[self._asked_from:]
        house = self.state.house
        with self.state.lock:
            room = house.map.room_at(*house.position(house.body_of("person", name))[:2]) or ""
        goal = lead_goal(house.arena, words, name, room) if asked_to_lead(words) else None
        if person.follows(frameset) and goal is not None:  # asked to walk ahead of the robot
            with self._lock:
                self._leads[name] = goal
        elif person.follows(frameset):
            self.following.follow(name)
            self.handovers.take_up(name, self._named())
        reply = person.answer(frameset)
        with self._lock:
            self._asked_from = len(self.heard)
        if reply is None:
            self.node.get_logger().info(f"{name} does not answer ({frameset})")
            with self._lock:
                self.unanswered.append((name, frameset))
            return
        with self._lock:
            self._due.append((self.state.sim_time + self.state.params.answer_delay,
                              time.monotonic() + MIN_WALL_DELAY_S, name, reply))

    def _say_due(self) -> None:
        now, wall = self.state.sim_time, time.monotonic()
        with self._lock:
            due = [d for d in self._due if d[0] <= now and d[1] <= wall]
            self._due = [d for d in self._due if d not in due]
        for _, _, name, reply in due:
            with self._lock:
                self._ours.append(reply)
                self.answered.append((name, reply))
                self._last_ours = reply
                if name in self._leads:
                    self._ready[name] = self._leads.pop(name)
            if self.say_pub is not None:
                self.say_pub.publish(self._string(data=json.dumps(
                    {"text": reply, "voice": "person"})))
            else:
                self.text_pub.publish(self._string(data=reply))
            self.node.get_logger().info(f"{name} answers: {reply}")

    def shutdown(self) -> None:
        """Stop spinning and destroy the node (what :meth:`setup` made of them; idempotent)."""
        if self._spin is not None:
            self._spin.stop()
            self._spin = None
        if self.node is not None:
            self.node.destroy_node()
            self.node = None
