"""Two fake robots serving the same primitive ids with different behaviour.

They stand in for real robots in the ROS integration tests and the benchmark. The memory gets
the primitive server's node at setup and publishes what the robot "says" on the relative topic
``said`` (so ``/pepper/said`` for a server in ``/pepper``), which is how a test observes which
robot ran a graph. ``greet`` is matched by *functions* rather than regexes, so an interactive
manager has to match it remotely.
"""
from __future__ import annotations

import threading
import time
from typing import Any

from taig_core import ActionPrimitive as Action
from taig_core import BasePrimitiveLibrary, DefaultMemory, SetupContext
from taig_core import ConditionalPrimitive as Cond


class FakeRobotMemory(DefaultMemory):
    """A DefaultMemory that publishes the robot's speech on ``said`` once set up with a node."""

    def __init__(self) -> None:
        super().__init__()
        self.node: Any = None
        self.said: list[str] = []
        self._said_lock = threading.Lock()
        self._publisher = None

    def setup(self, context: SetupContext) -> None:
        """Publish on ``said`` of the host node (when there is one)."""
        node = context.node
        if node is None:
            return
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from std_msgs.msg import String

        self.node = node
        self._msg_type = String
        # latched history: a test that subscribes late (discovery is slow under load) still
        # hears what was said before it matched
        self._publisher = node.create_publisher(
            String, "said", QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL))

    def shutdown(self) -> None:
        """Stop publishing (the host node destroys the publisher with itself)."""
        self._publisher = None

    def memory_name(self) -> str:
        return "Fake_Robot_Memory"

    def speak(self, text: str) -> None:
        """Record (and publish, with a node) one utterance of the robot.

        A fresh publisher waits up to 2 s for its first listener, so a test that subscribed
        just before does not miss the first words.
        """
        with self._said_lock:
            self.said.append(text)
        publisher = self._publisher
        if publisher is not None:
            # deferred: rclpy only when publishing to ROS
            from taig_ros.transport.endpoints import wait_for_reader

            wait_for_reader(publisher, time.time() + 2.0)
            publisher.publish(self._msg_type(data=text))


def _int(value: Any) -> int:
    return int(float(value)) if isinstance(value, str) else int(value)


class _FakeRobotLibrary(BasePrimitiveLibrary):
    ROBOT = "robot"

    def library_name(self) -> str:
        return f"Fake_{self.ROBOT.capitalize()}_Library"

    # behaviour that differs between the robots
    def greeting(self, name: str) -> str:
        raise NotImplementedError

    def list_action_primitives(self) -> list[Action]:
        return [
            Action("say", self.say, "Say", "Say the text.",
                   match_re_or_fn=r"^say (.+)", argparse_re_or_fn=r"^say (.+)",
                   parsed_description="say '%s'"),
            Action("greet", self.greet, "Greet", "Greet a person by name.",
                   match_re_or_fn=lambda text: text.lower().startswith("greet "),
                   argparse_re_or_fn=lambda text: [text.split(maxsplit=1)[1]],
                   parsed_description=lambda args: f"greet {args[0]}"),
            Action("set_counter", self.set_counter, "Set Counter", "Set the counter.",
                   match_re_or_fn=r"^set (?:the )?counter to -?[0-9]+",
                   argparse_re_or_fn=r"(-?[0-9]+)$",
                   parsed_description="set the counter to %s"),
            Action("inc_counter", self.inc_counter, "Increment Counter",
                   "Add one to the counter.", match_re_or_fn=r"^increment (?:the )?counter",
                   parsed_description="increment the counter"),
            Action("sleep", self.sleep, "Sleep", "Do nothing for some seconds.",
                   match_re_or_fn=r"^sleep [0-9.]+", argparse_re_or_fn=r"([0-9.]+)",
                   parsed_description="sleep %s seconds"),
            Action("fail", self.fail, "Fail", "Raise an error (for tests).",
                   match_re_or_fn=r"^fail (.+)", argparse_re_or_fn=r"^fail (.+)"),
            Action("queue_graph", self.queue_graph, "Queue Graph",
                   "Queue a graph for an argument-less run_ig."),
            Action("echo", self.echo, "Echo", "Return the value given (for tests)."),
        ]

    def list_conditional_primitives(self) -> list[Cond]:
        return [
            Cond("counter_less", self.counter_less, "Counter Less",
                 "Is the counter less than the number?",
                 match_re_or_fn=r"counter (?:is )?less than [0-9]+",
                 argparse_re_or_fn=r"([0-9]+)", parsed_description="the counter is less than %s"),
            Cond("always", self.always, "Always", "Always true.",
                 match_re_or_fn=r"^always$", parsed_description="always"),
            Cond("is_robot", self.is_robot, "Is Robot", "Is this robot the named one?"),
        ]

    # --- primitives ---
    def say(self, memory: FakeRobotMemory, text: Any) -> None:
        memory.speak(f"{self.ROBOT}: {text}")

    def greet(self, memory: FakeRobotMemory, name: Any) -> None:
        memory.speak(f"{self.ROBOT}: {self.greeting(str(name))}")

    def set_counter(self, memory: DefaultMemory, value: Any) -> None:
        memory.set("counter", _int(value))

    def inc_counter(self, memory: DefaultMemory) -> int:
        value = memory.get("counter", 0) + 1
        memory.set("counter", value)
        return value

    def sleep(self, memory: Any, seconds: Any, *, token: Any = None) -> None:
        # a cooperative long primitive: wakes at once when its cancel token fires
        if token is not None:
            token.wait(float(seconds))
        else:
            time.sleep(float(seconds))

    def fail(self, memory: Any, message: Any) -> None:
        raise RuntimeError(str(message))

    def echo(self, memory: Any, value: Any) -> Any:
        return value

    def queue_graph(self, memory: DefaultMemory, name: str) -> None:
        memory.queue_ig_as_primitive(name)

    def counter_less(self, memory: DefaultMemory, limit: Any) -> bool:
        return memory.get("counter", 0) < _int(limit)

    def always(self, memory: Any) -> bool:
        return True

    def is_robot(self, memory: Any, name: str) -> bool:
        return str(name).lower() == self.ROBOT


class FakePepperLibrary(_FakeRobotLibrary):
    """The Pepper-like fake robot: greets warmly."""

    ROBOT = "pepper"

    def greeting(self, name: str) -> str:
        return f"Hello {name}, nice to meet you!"


class FakeBaxterLibrary(_FakeRobotLibrary):
    """The Baxter-like fake robot: greets tersely and counts in twos."""

    ROBOT = "baxter"

    def greeting(self, name: str) -> str:
        return f"Greetings, {name}."

    def inc_counter(self, memory: DefaultMemory) -> int:
        value = memory.get("counter", 0) + 2
        memory.set("counter", value)
        return value
