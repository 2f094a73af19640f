"""The ``room_microphone`` node (issue 22, item 4): it streams whole 16 kHz S16LE chunks on
``audio/in`` in real time, speaks what a person says on ``sim/voice/say`` into them, and lets
the robot's own speech reach its microphone."""
from __future__ import annotations

import json
import sys
import threading
import uuid

import numpy as np
import pytest

from sim_robots.world import voices
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE

pytest.importorskip("rclpy")
pytestmark = pytest.mark.skipif(not voices.flite_available(),
                                reason="flite is not installed (make system-deps)")


class Ear:
    """The test's side of the microphone: the chunks and the ``sim/voice/said`` lines."""

    def __init__(self, context, ns: str) -> None:
        import rclpy
        from std_msgs.msg import String, UInt8MultiArray

        from taig_interfaces_py import names
        from taig_ros.runtime import SpinThread

        self.changed = threading.Condition()
        self.chunks: list[bytes] = []
        self.said: list[dict] = []
        self.speaking: list[tuple[bool, int]] = []  # (state, chunks received before it)
        self.utterances: list[tuple[str, bytes]] = []
        self.node = rclpy.create_node("mic_test", namespace=ns, context=context)
        self.node.create_subscription(UInt8MultiArray, names.AUDIO_IN.name, self._on_audio,
                                      names.AUDIO_IN.qos.to_profile())
        self.node.create_subscription(String, "sim/voice/said", self._on_said, 10)
        self.node.create_subscription(UInt8MultiArray, "audio/utterance", self._on_utterance, 10)
        from std_msgs.msg import Bool

        self.node.create_subscription(Bool, names.SPEECH_SPEAKING.name, self._on_speaking,
                                      names.SPEECH_SPEAKING.qos.to_profile())
        self.say = self.node.create_publisher(String, "sim/voice/say", 10)
        self.robot = self.node.create_publisher(String, "speech", 10)
        self.String = String
        self.spin = SpinThread([self.node], context=context)

    def _on_audio(self, msg) -> None:
        with self.changed:
            self.chunks.append(bytes(msg.data))
            self.changed.notify_all()

    def _on_utterance(self, msg) -> None:
        with self.changed:
            self.utterances.append((msg.layout.dim[0].label, bytes(msg.data)))
            self.changed.notify_all()

    def _on_speaking(self, msg) -> None:
        with self.changed:
            self.speaking.append((bool(msg.data), len(self.chunks)))
            self.changed.notify_all()

    def _on_said(self, msg) -> None:
        with self.changed:
            self.said.append(json.loads(msg.data))
            self.changed.notify_all()

    def wait(self, predicate, timeout: float, what: str):
        from taig_ros.testing.waiting import wait_for

        return wait_for(predicate, timeout, what, changed=self.changed)

    def close(self) -> None:
        self.spin.stop()
        self.node.destroy_node()


@pytest.fixture
def microphone(tmp_path, ros_context):
    from taig_ros.testing.context import process_domain
    from taig_ros.tools.supervisor import NodeSpec, Supervisor

    ns = f"/m{uuid.uuid4().hex[:8]}"
    spec = NodeSpec("room_microphone", [sys.executable, "-m", "sim_robots.world.microphone"],
                    ns, {"snr_db": 15.0, "seed": 1, "chunk_ms": 50}, ready_topic="audio/in",
                    ready_timeout=60.0)
    with Supervisor(tmp_path / "logs", domain_id=process_domain(),
                    handle_signals=False) as supervisor:
        supervisor.start(spec)
        ear = Ear(ros_context, ns)
        try:
            yield ear, supervisor
        finally:
            ear.close()


def test_microphone_streams_chunks_with_a_person_and_the_robot_speaking(microphone):
    ear, supervisor = microphone
    ear.wait(lambda: len(ear.chunks) >= 5, 20.0, "audio/in chunks")
    assert all(len(c) == 2 * AUDIO_SAMPLE_RATE // 20 for c in ear.chunks)  # 50 ms, whole S16LE
    ear.wait(lambda: ear.say.get_subscription_count() and ear.robot.get_subscription_count(),
             20.0, "the microphone subscribed")
    with ear.changed:
        first = len(ear.chunks)
    ear.say.publish(ear.String(data=json.dumps({"text": "bring me the apple",
                                                "voice": "person"})))
    line = ear.wait(lambda: next((s for s in ear.said if s["speaker"] == "person"), None), 20.0,
                    "sim/voice/said for the person")
    assert line["text"] == "bring me the apple" and line["voice"] == "person"
    assert line["end"] > line["start"]
    # the chunks run in real time: wait until the utterance has been streamed, plus a little
    ear.wait(lambda: (len(ear.chunks) - first) * 0.05 > line["end"] - line["start"] + 1.0, 30.0,
             "the utterance streamed")
    with ear.changed:
        stream = voices.from_s16le(b"".join(ear.chunks[first:]))
    level = voices.frame_rms(stream)
    noise_floor = np.median(level[:3])  # the first 60 ms: before flite had spoken it
    assert level.max() > 3 * noise_floor  # the speech stands out of the 15 dB room noise
    # the utterance as the microphone picked it up, 0.3 s of room either side
    label, audio = ear.wait(lambda: ear.utterances and ear.utterances[0], 20.0,
                            "audio/utterance")
    assert json.loads(label) == line
    assert len(audio) // 2 == pytest.approx((line["end"] - line["start"] + 0.6) * 16000, abs=2)
    ear.robot.publish(ear.String(data="Please give me a task"))
    robot = ear.wait(lambda: next((s for s in ear.said if s["speaker"] == "robot"), None), 20.0,
                     "sim/voice/said for the robot's own speech")
    assert robot["text"] == "Please give me a task" and robot["voice"] == "en"
    assert len(ear.utterances) == 1  # the robot's own words are not a person's utterance
    # the loudspeaker says when it plays: true, then false about the sentence's length later
    ear.wait(lambda: [state for state, _ in ear.speaking][-2:] == [True, False], 30.0,
             "speech/speaking true, then false")
    with ear.changed:
        (_, began), (_, ended) = ear.speaking[-2:]
        assert ear.speaking[0][0] is False  # latched: not speaking at the start
    assert (ended - began) * 0.05 == pytest.approx(robot["end"] - robot["start"], abs=0.15)
    supervisor.check()
