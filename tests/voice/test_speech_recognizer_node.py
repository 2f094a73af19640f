"""The ``speech_recognizer`` node over real topics: audio chunks in, text out (one spoken GPSR
command end to end), noise heard as nothing, a doubtful result confirmed by a spoken "yes"
before its text goes out, and the robot's own speech not heard."""
from __future__ import annotations

import sys
import threading
import uuid
from contextlib import ExitStack

import numpy as np
import pytest

pytest.importorskip("rclpy")
pytest.importorskip("pocketsphinx")

from taig_interfaces_py import decode, names  # noqa: E402
from taig_ros.runtime import SpinThread  # noqa: E402
from taig_ros.testing.context import process_domain, ros_context  # noqa: E402
from taig_ros.testing.waiting import poll, wait_for  # noqa: E402
from taig_ros.tools.supervisor import NodeSpec, Supervisor  # noqa: E402
from tests.gpsr.arenas import TINY, write_arena  # noqa: E402
from tests.voice.audio import utterance, white_noise  # noqa: E402

pytestmark = pytest.mark.ros
WAIT = 25.0
NODE = [sys.executable, "-m", "taig_ros.nodes.speech_recognizer"]
PROVIDER = "sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars"


class Ears:
    """The test's side of one recogniser: a microphone, and what comes out."""

    def __init__(self, node, ns: str) -> None:
        from std_msgs.msg import String, UInt8MultiArray

        self.String, self.Audio = String, UInt8MultiArray
        self.cond = threading.Condition()
        self.texts: list[str] = []
        self.utterances: list[str] = []
        self.heard: list = []
        self.said: list[str] = []
        self.mic = node.create_publisher(UInt8MultiArray, f"{ns}/{names.AUDIO_IN.name}",
                                         names.AUDIO_IN.qos.to_profile())
        self.robot_speaks = node.create_publisher(String, f"{ns}/speech", 10)
        from std_msgs.msg import Bool

        self.Bool = Bool
        self.loudspeaker = node.create_publisher(Bool, f"{ns}/{names.SPEECH_SPEAKING.name}",
                                                 names.SPEECH_SPEAKING.qos.to_profile())
        text_qos = names.SPEECH_TEXT.qos.to_profile()
        node.create_subscription(String, f"{ns}/speech/text", self._into(self.texts), text_qos)
        node.create_subscription(String, f"{ns}/dialogue/utterance",
                                 self._into(self.utterances), text_qos)
        node.create_subscription(String, f"{ns}/speech", self._into(self.said), 10)
        node.create_subscription(String, f"{ns}/{names.SPEECH_HEARD.name}", self._on_heard,
                                 names.SPEECH_HEARD.qos.to_profile())

    def _into(self, out: list):
        def on(msg) -> None:
            with self.cond:
                out.append(msg.data)
                self.cond.notify_all()
        return on

    def _on_heard(self, msg) -> None:
        with self.cond:
            self.heard.append(decode(msg.data, names.SPEECH_HEARD.payload))
            self.cond.notify_all()

    def speak(self, samples: np.ndarray) -> None:
        """Send ``samples`` as 100 ms chunks, once the recogniser listens."""
        wait_for(lambda: self.mic.get_subscription_count() > 0, WAIT, "the recogniser to listen")
        for chunk in np.array_split(samples, max(1, len(samples) // 1600)):
            self.mic.publish(self.Audio(data=chunk.astype("<i2").tobytes()))

    def wait(self, what: str, ready) -> object:
        return wait_for(ready, WAIT, what, changed=self.cond)


@pytest.fixture(scope="module")
def ears(tmp_path_factory):
    """``(plain, doubtful)``: two recognisers of the tiny arena's GPSR grammars, the second
    confirming every result (``confirm_below`` 1.0)."""
    arena = write_arena(tmp_path_factory.mktemp("arena"), TINY)
    supervisor = Supervisor(tmp_path_factory.mktemp("ears_logs"), domain_id=process_domain(),
                            handle_signals=False)
    plain, doubtful = f"/e{uuid.uuid4().hex[:8]}", f"/d{uuid.uuid4().hex[:8]}"
    common = {"grammars": PROVIDER, "grammar": "gpsr", "arena": str(arena)}
    first = supervisor.start(NodeSpec("plain", NODE, plain, dict(common),
                                      ready_topic="speech/heard", ready_timeout=90.0), wait=False)
    supervisor.start(NodeSpec("doubtful", NODE, doubtful,
                              {**common, "confirm_below": 1.0, "words_per_second": 20.0,
                               "speech_guard": 0.0, "confirm_timeout": 6.0}, ready_topic="speech/heard",
                              ready_timeout=90.0))
    supervisor.wait_ready(first)
    with ExitStack() as stack:
        import rclpy

        context = stack.enter_context(ros_context())
        node = rclpy.create_node("ears_client", context=context)
        out = Ears(node, plain), Ears(node, doubtful)
        spin = SpinThread([node], context=context)
        yield supervisor, out
        spin.stop()
        node.destroy_node()
    codes = {name: supervisor.stop(name) for name in list(supervisor.processes)}
    supervisor.shutdown()
    assert all(code == 0 for code in codes.values()), codes


def test_a_spoken_command_reaches_speech_text(ears):
    _supervisor, (plain, _doubtful) = ears
    plain.speak(utterance("bring me the hammer"))
    plain.wait("the command on speech/text", lambda: plain.texts)
    assert plain.texts == ["bring me the hammer"]
    plain.wait("the same on dialogue/utterance", lambda: plain.utterances)
    assert plain.utterances == ["bring me the hammer"]
    heard = plain.wait("the Heard on speech/heard", lambda: plain.heard and plain.heard[-1])
    assert (heard.text, heard.grammar, heard.confirmed) == ("bring me the hammer", "gpsr", False)
    assert heard.confidence >= 0.5 and heard.duration > 0.5


def test_noise_is_heard_as_nothing(ears):
    supervisor, (plain, _doubtful) = ears
    with plain.cond:
        before = len(plain.heard)
    plain.speak(np.concatenate([white_noise(2.0), white_noise(1.0, level=300.0, seed=4)]))
    plain.speak(utterance("bring me the spatula", "rms"))  # a marker after the noise
    plain.wait("the spatula command", lambda: "bring me the spatula" in plain.texts
               and any(h.text == "bring me the spatula" for h in plain.heard[before:]))
    with plain.cond:
        assert [h.text for h in plain.heard[before:]] == ["bring me the spatula"]
    supervisor.check()


def test_a_doubtful_command_is_confirmed_before_it_is_published(ears):
    _supervisor, (_plain, doubtful) = ears
    doubtful.speak(utterance("bring me the hammer"))
    doubtful.wait("the question", lambda: "Did you say bring me the hammer?" in doubtful.said)
    assert doubtful.texts == [] and doubtful.heard[-1].confirmed is False

    def answered_yes() -> bool:  # said again while the robot's own question still mutes it
        doubtful.speak(utterance("yes", "rms"))
        return poll(lambda: bool(doubtful.texts), 4.0, changed=doubtful.cond) is not None

    assert poll(answered_yes, WAIT, interval=0.1), "the confirmed text never came"
    assert doubtful.texts == ["bring me the hammer"]
    # speech/heard is another topic: its messages may come after the text
    doubtful.wait("the answer and the confirmed result on speech/heard", lambda: any(
        h.confirmed for h in doubtful.heard) and any(h.grammar == "yesno" and h.text == "yes"
                                                     for h in doubtful.heard))
    assert [h.text for h in doubtful.heard if h.confirmed] == ["bring me the hammer"]


def test_the_robot_does_not_hear_itself(ears):
    _supervisor, (plain, _doubtful) = ears
    with plain.cond:
        before = len(plain.texts)
    plain.robot_speaks.publish(plain.String(data="bring me the spatula from the workbench"))
    plain.wait("the robot's own words to reach the test", lambda: plain.said)
    plain.speak(utterance("bring me the spatula from the workbench"))  # its own voice, heard back

    def person_heard() -> bool:
        plain.speak(utterance("bring me the hammer", "awb"))
        return poll(lambda: "bring me the hammer" in plain.texts[before:], 4.0,
                    changed=plain.cond) is not None

    assert poll(person_heard, WAIT, interval=0.1)
    assert "bring me the spatula from the workbench" not in plain.texts[before:]


def test_a_doubtful_command_denied_is_not_published(ears):
    _supervisor, (_plain, doubtful) = ears
    with doubtful.cond:
        texts, said = len(doubtful.texts), len(doubtful.said)
    doubtful.speak(utterance("bring me the spatula", "awb"))
    doubtful.wait("the question", lambda: "Did you say bring me the spatula?"
                  in doubtful.said[said:])

    def answered_no() -> bool:
        doubtful.speak(utterance("no", "slt"))
        return poll(lambda: "Please say it again." in doubtful.said[said:], 4.0,
                    changed=doubtful.cond) is not None

    assert poll(answered_no, WAIT, interval=0.1), "the denial was never taken"
    assert doubtful.texts[texts:] == []


def test_an_unanswered_confirmation_asks_again(ears):
    _supervisor, (_plain, doubtful) = ears
    question = "Did you say bring me the hammer?"
    with doubtful.cond:
        texts, said = len(doubtful.texts), len(doubtful.said)

    def asked() -> bool:  # said again while an earlier test's leftover confirmation runs out
        doubtful.speak(utterance("bring me the hammer", "rms"))
        return poll(lambda: question in doubtful.said[said:], 8.0,
                    changed=doubtful.cond) is not None

    assert poll(asked, 2 * WAIT, interval=0.1), "the question never came"
    with doubtful.cond:
        at = said + doubtful.said[said:].index(question)
    doubtful.wait("the request to say it again once confirm_timeout passed unanswered",
                  lambda: "Please say it again." in doubtful.said[at:])
    assert doubtful.texts[texts:] == []


def test_nothing_is_heard_while_the_loudspeaker_says_it_plays(ears):
    """Last in this module: once speech/speaking is heard of, the node trusts it alone."""
    _supervisor, (plain, _doubtful) = ears
    with plain.cond:
        before = len(plain.texts)
    wait_for(lambda: plain.loudspeaker.get_subscription_count() > 0, WAIT,
             "the recogniser to hear the loudspeaker")
    plain.loudspeaker.publish(plain.Bool(data=True))

    def muted_heard() -> bool:  # said while the robot is speaking: nothing comes of it
        plain.speak(utterance("bring me the spatula", "awb"))
        return poll(lambda: "bring me the spatula" in plain.texts[before:], 3.0,
                    changed=plain.cond) is not None

    assert not any(muted_heard() for _ in range(2))
    plain.loudspeaker.publish(plain.Bool(data=False))

    def heard() -> bool:
        plain.speak(utterance("bring me the hammer", "awb"))
        return poll(lambda: "bring me the hammer" in plain.texts[before:], 4.0,
                    changed=plain.cond) is not None

    assert poll(heard, WAIT, interval=0.1)
    assert "bring me the spatula" not in plain.texts[before:]
