"""``room_microphone``: the simulated robot's microphone, with the people in the room speaking.

Topics, relative to the node's namespace (the robot's, ``/pepper``):

``audio/in`` (std_msgs/UInt8MultiArray, out; :data:`taig_interfaces_py.names.AUDIO_IN`)
    the microphone: 16 kHz mono S16LE bytes in chunks of ``chunk_ms``, in real time (each
    timer tick publishes what wall time has made due, so the stream neither drifts nor bursts
    after a slow moment beyond :data:`MAX_BEHIND_S`). Room noise all the time
    (:mod:`sim_robots.world.room_audio`, at ``snr_db``), speech when someone speaks.
``sim/voice/say`` (std_msgs/String, in; :data:`SAY`)
    what a simulated person says: plain text (in the ``voice`` parameter's voice), or JSON
    ``{"text": ..., "voice": ...}`` with ``voice`` a role of
    :data:`~sim_robots.world.voices.PEOPLE_VOICES` (``operator``, ``person``, ``partner``,
    ``guest``) or a flite voice (``slt``, ``rms``, ``awb``, ``kal16``, ``kal``). Spoken with
    flite; people speak one after another.
the robot's speaker topic (``robot_speech_topic``, default ``speech``; std_msgs/String, in)
    what the robot says, spoken with espeak-ng's ``robot_voice`` and heard by its own microphone
    :data:`~sim_robots.world.room_audio.OWN_VOICE_GAIN_DB` louder than a person (``hear_self``
    false leaves it out): the recogniser must not take it for a person's words.
``sim/voice/said`` (std_msgs/String, out; :data:`SAID`)
    one JSON line per utterance put into the stream: ``{"text", "voice", "speaker"
    ("person"|"robot"), "start", "end"}``, the times in seconds of stream (samples / 16000
    since the node's first sample), for tests, benchmarks and the recorder.
``speech/speaking`` (std_msgs/Bool, out, latched; :data:`taig_interfaces_py.names.SPEECH_SPEAKING`)
    true while the robot's speech is in the chunks going out, false once it has ended: the
    recogniser's exact "the robot is speaking", as a real robot's text-to-speech reports it.
``audio/utterance`` (std_msgs/UInt8MultiArray, out; :data:`UTTERANCE_AUDIO`)
    once a person's utterance has been streamed: what the microphone picked up from
    :data:`UTTERANCE_PAD_S` before it to as long after (S16LE, the mixture as published on
    ``audio/in``), ``layout.dim[0].label`` its ``sim/voice/said`` line. The run recorder keeps
    these (:mod:`taig_ros.nodes.recorder`), so a recording holds each utterance's audio.

Parameters: ``snr_db`` (default 20), ``clean`` (no noise at all), ``seed`` (of the noise),
``chunk_ms`` (default 50), ``voice`` (default ``operator``), ``robot_voice`` (default ``en``),
``robot_speech_topic``, ``hear_self`` (default true).

Design: one node for the room's sound, as a real room has one air: people and the robot's own
loudspeaker add into one stream, so the recogniser meets the same mixture a robot's
microphone would (docs/gpsr.md, "Voice").
"""
from __future__ import annotations

import json
import sys
import threading
import time
from typing import Any

import numpy as np

from sim_robots.world.room_audio import RoomMicrophone
from sim_robots.world.ros_main import run
from sim_robots.world.voices import (
    PEOPLE_VOICES,
    SAID,
    SAY,
    UTTERANCE_AUDIO,
    SynthesisError,
    person_voice,
    robot_speech,
    to_s16le,
)
from taig_interfaces_py import names
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE
from taig_interfaces_py.names import RELIABLE

UTTERANCE_PAD_S = 0.3
"""Seconds of room kept before and after an utterance on ``audio/utterance``."""
KEEP_S = 30.0
"""Seconds of stream the node keeps to cut utterances from (a longer utterance is cut short)."""
REACTION_S = 0.5
"""Seconds of stream between a person's words arriving on ``sim/voice/say`` and their being
placed in the stream: the robot's words that came meanwhile (on another topic, in any order)
are placed first, and the person waits for them to end."""
MAX_BEHIND_S = 1.0
"""A tick that finds the stream further behind wall time than this goes on from now, as if
the stall had not happened (a stalled process neither floods the recogniser with a backlog nor
cuts an utterance short)."""


def parse_say(data: str, default_voice: str) -> tuple[str, str]:
    """``(text, voice)`` of a ``sim/voice/say`` message (plain text or JSON)."""
    text, voice = data, default_voice
    stripped = data.strip()
    if stripped.startswith("{"):
        try:
            body = json.loads(stripped)
        except ValueError:
            body = None
        if isinstance(body, dict) and isinstance(body.get("text"), str):
            text = body["text"]
            voice = str(body.get("voice") or default_voice)
    return text.strip(), voice


class RoomMicrophoneNode:
    """The node's behaviour around an rclpy node (module doc)."""

    def __init__(self, node: Any) -> None:
        from rcl_interfaces.msg import ParameterDescriptor
        from std_msgs.msg import String, UInt8MultiArray

        self.node = node

        def declare(name: str, default: Any, description: str) -> Any:
            return node.declare_parameter(name, default, ParameterDescriptor(
                description=description)).value

        snr = float(declare("snr_db", 20.0, "room noise: SNR in dB of speech over noise"))
        clean = declare("clean", False, "no room noise at all")
        seed = declare("seed", 0, "seed of the room noise")
        chunk_ms = declare("chunk_ms", 50, "milliseconds per audio/in message (5-1000)")
        self.voice = declare("voice", "operator", f"voice of plain-text sim/voice/say "
                             f"({', '.join(PEOPLE_VOICES)} or a flite voice)")
        self.robot_voice = declare("robot_voice", "en", "espeak-ng voice of the robot's speech")
        speech_topic = declare("robot_speech_topic", "speech",
                               "the robot's speaker topic (what it says)")
        hear_self = declare("hear_self", True, "the robot's own speech reaches its microphone")
        if not 5 <= int(chunk_ms) <= 1000 or int(seed) < 0:
            raise ValueError(f"chunk_ms must be in [5, 1000] and seed >= 0, got {chunk_ms}, "
                             f"{seed}")
        person_voice(self.voice)  # a bad voice name fails at start-up, with the reason
        self.mic = RoomMicrophone(None if clean else float(snr), seed=int(seed))
        self.chunk = max(1, AUDIO_SAMPLE_RATE * int(chunk_ms) // 1000)
        self._lock = threading.Lock()
        self._String, self._Audio = String, UInt8MultiArray
        self._audio = node.create_publisher(UInt8MultiArray, names.AUDIO_IN.name,
                                            names.AUDIO_IN.qos.to_profile())
        self._utterance_audio = node.create_publisher(UInt8MultiArray, UTTERANCE_AUDIO.name,
                                                      UTTERANCE_AUDIO.qos.to_profile())
        self._kept: list[tuple[int, np.ndarray]] = []  # (stream position, chunk), oldest first
        self._pending: list[tuple[int, int, str]] = []  # person utterances: start, end, said
        self._waiting: list[tuple[int, str, str, Any]] = []  # (due, text, voice, samples)
        self._said = node.create_publisher(String, SAID.name, SAID.qos.to_profile())
        from std_msgs.msg import Bool  # deferred: beside String and UInt8MultiArray above

        self._Bool = Bool
        self._speaking_pub = node.create_publisher(Bool, names.SPEECH_SPEAKING.name,
                                                   names.SPEECH_SPEAKING.qos.to_profile())
        self._robot_spans: list[tuple[int, int]] = []  # where the robot's speech is in the stream
        self._speaking = False
        self._speaking_pub.publish(Bool(data=False))
        node.create_subscription(String, SAY.name, self._on_say, SAY.qos.to_profile())
        if hear_self:
            node.create_subscription(String, speech_topic, self._on_robot_speech,
                                     RELIABLE.to_profile())
        self._started = time.monotonic()
        node.create_timer(self.chunk / AUDIO_SAMPLE_RATE, self._tick)
        node.get_logger().info(
            f"room_microphone ready: {'clean' if clean else f'{snr:g} dB SNR'}, "
            f"{self.chunk} samples per chunk, people's voice {self.voice}, robot "
            f"{'heard' if hear_self else 'not heard'} on {speech_topic}")

    def _publish_said(self, text: str, voice: str, speaker: str, span: tuple[int, int]) -> None:
        start, end = (s / AUDIO_SAMPLE_RATE for s in span)
        line = json.dumps({"text": text, "voice": voice, "speaker": speaker,
                           "start": round(start, 4), "end": round(end, 4)})
        self._said.publish(self._String(data=line))
        if speaker == "person":
            with self._lock:
                self._pending.append((span[0], span[1], line))

    def _on_say(self, msg: Any) -> None:
        text, voice = parse_say(msg.data, self.voice)
        if not text:
            return
        try:
            samples = person_voice(voice).speak(text)
        except (SynthesisError, ValueError) as exc:
            self.node.get_logger().error(f"cannot speak {text!r} in voice {voice!r}: {exc}")
            return
        with self._lock:
            due = self.mic.position + int(REACTION_S * AUDIO_SAMPLE_RATE)
            self._waiting.append((due, text, voice, samples))
        self.node.get_logger().info(f"{voice} says: {text}")

    def _on_robot_speech(self, msg: Any) -> None:
        text = msg.data.strip()
        if not text:
            return
        try:
            samples = robot_speech(text, self.robot_voice)
        except SynthesisError as exc:
            self.node.get_logger().warning(f"the robot's own voice is not heard: {exc}")
            return
        with self._lock:
            span = self.mic.robot_says(samples)
            self._robot_spans.append(span)
        self._publish_said(text, self.robot_voice, "robot", span)

    def _tick(self) -> None:
        with self._lock:  # people whose reaction time is over speak now (after the robot)
            ready = [w for w in self._waiting if w[0] <= self.mic.position]
            self._waiting = [w for w in self._waiting if w[0] > self.mic.position]
            spans = [(text, voice, self.mic.say(samples)) for _, text, voice, samples in ready]
        for text, voice, span in spans:
            self._publish_said(text, voice, "person", span)
        due = int((time.monotonic() - self._started) * AUDIO_SAMPLE_RATE)
        with self._lock:
            behind = due - self.mic.position
            if behind > MAX_BEHIND_S * AUDIO_SAMPLE_RATE:  # stalled: go on from now, no backlog
                self._started += (behind - self.chunk) / AUDIO_SAMPLE_RATE
                behind = self.chunk
            chunks = []
            for _ in range(behind // self.chunk):
                chunks.append((self.mic.position, self.mic.read(self.chunk)))
            self._kept += chunks
            horizon = self.mic.position - int(KEEP_S * AUDIO_SAMPLE_RATE)
            while self._kept and self._kept[0][0] + len(self._kept[0][1]) < horizon:
                self._kept.pop(0)
            pad = int(UTTERANCE_PAD_S * AUDIO_SAMPLE_RATE)
            done = [u for u in self._pending if u[1] + pad <= self.mic.position]
            self._pending = [u for u in self._pending if u not in done]
            cuts = [(self._cut(start - pad, end + pad), line) for start, end, line in done]
        for position, samples in chunks:
            self._loudspeaker(position, position + len(samples))
            self._audio.publish(self._Audio(data=to_s16le(samples)))
        for samples, line in cuts:
            self._publish_utterance(samples, line)

    def _loudspeaker(self, start: int, end: int) -> None:
        """Publish ``speech/speaking`` when the robot's speech starts or stops within the chunk
        from sample ``start`` to ``end`` (before the chunk itself goes out)."""
        with self._lock:
            self._robot_spans = [s for s in self._robot_spans if s[1] > start]
            speaking = any(s[0] < end for s in self._robot_spans)
            changed, self._speaking = speaking != self._speaking, speaking
        if changed:
            self._speaking_pub.publish(self._Bool(data=speaking))

    def _cut(self, start: int, end: int) -> np.ndarray:
        """The kept stream from sample ``start`` to ``end`` (what is still kept of it)."""
        parts = [chunk[max(0, start - pos):max(0, end - pos)] for pos, chunk in self._kept
                 if pos < end and pos + len(chunk) > start]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.float32)

    def _publish_utterance(self, samples: np.ndarray, line: str) -> None:
        from std_msgs.msg import MultiArrayDimension

        data = to_s16le(samples)
        msg = self._Audio(data=data)
        msg.layout.dim.append(MultiArrayDimension(label=line, size=len(data) // 2, stride=2))
        self._utterance_audio.publish(msg)

    def close(self) -> None:
        """Nothing to release beyond the node's own entities."""


def main(argv: list[str] | None = None) -> int:
    """Console script ``room_microphone``."""
    return run("room_microphone", RoomMicrophoneNode, argv)


if __name__ == "__main__":
    sys.exit(main())
