"""GPSR by voice (issue 22): every human utterance of an episode spoken and recognised.

Over ROS (:func:`voice_node_specs`, started by :func:`~sim_robots.tasks.gpsr.ros_episode.gpsr_fleet`
when :attr:`~sim_robots.tasks.gpsr.ros_episode.RosSettings.voice` is set, and by
``config/launch/gpsr.launch.yaml voice:=true``): the room's microphone
(:mod:`sim_robots.world.microphone`) speaks what the operator and the house's people say on
``sim/voice/say`` (the operator in the ``operator`` voice, the people in the ``person`` voice:
flite's ``slt`` and ``rms``, neither the robot's espeak-ng) over room noise into the robot's
``audio/in``, the robot's own words too; the ``speech_recognizer`` decodes it with the GPSR
grammars of the frameset the robot listens in and publishes what it heard on ``speech/text``,
where the frame parser reads it as it reads typed text.

In process (:class:`VoiceChannel`, ``taig-gpsr run --voice`` without ``--ros``): each utterance is
synthesised, mixed with the room's noise at the SNR asked for and decoded by the same
recogniser with the same grammars, and the robot gets what was heard instead of the text.
In process there is no confirmation dialogue ("Did you say ...?" is the node's); the heard
text is taken as it is.

Answering the node's confirmation is :func:`confirmation_answer`'s rule for every simulated
speaker: "yes" when the robot repeats what they said, else "no"; asked to say it again, they
repeat it.
"""
from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sim_robots.world.room_audio import mix
from sim_robots.world.voices import person_voice, to_s16le
from taig_interfaces_py import Heard
from taig_ros.tools.node_spec import NodeSpec, entry_or_module

GPSR_GRAMMARS = "sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars"
"""The grammar provider of the GPSR framesets (the ear's module)."""
CONFIRM_PREFIX = "did you say"
"""How the recogniser's node asks about a doubtful result ("Did you say ...?")."""
REPEAT_PREFIX = "please say it again"
"""What the node says when the answer to its question was no (or none came)."""
DEFAULT_SNR_DB = 20.0
"""The room's noise level when none is asked for: a quiet room."""
VOICE_LATENCY_S = 30.0
"""Wall seconds a spoken exchange adds to the operator's patience (``stuck_after``): over ROS
the robot's own words take real time to say before a person answers (the GPSR greeting is
12 s of speech), a command takes seconds to say, the recogniser waits for half a second of silence
and decodes, a doubtful result is confirmed first; in process the decoding alone takes about
the utterance's length on a loaded machine. Typed text took none of that."""


def _plain(text: str) -> str:
    return " ".join(re.sub(r"[^a-z0-9' ]+", " ", text.lower()).split())


def confirmation_answer(robot_said: str, last_said: str | None) -> str | None:
    """What a simulated speaker who said ``last_said`` answers the robot's ``robot_said``:
    "yes"/"no" to "Did you say X?" (yes when X is what they said, words compared without case
    and punctuation), ``last_said`` again to "Please say it again", None to anything else."""
    plain = _plain(robot_said)
    if plain.startswith(CONFIRM_PREFIX) and last_said is not None:
        asked = plain[len(CONFIRM_PREFIX):].strip()
        return "yes" if asked == _plain(last_said) else "no"
    if plain.startswith(REPEAT_PREFIX) and last_said is not None:
        return last_said
    return None


def voice_node_specs(ns: str, arena: str, *, speaker_topic: str = "speech",
                     snr_db: float | None = DEFAULT_SNR_DB, seed: int = 0,
                     robot_voice: str = "en") -> list[Any]:
    """The room's microphone and the robot's speech recogniser in namespace ``ns`` (the
    nodes ``gpsr.launch.yaml voice:=true`` adds; their installed entry points, else their
    modules)."""
    mic = {"seed": seed, "robot_voice": robot_voice, "robot_speech_topic": speaker_topic,
           "voice": "operator"}
    if snr_db is None:
        mic["clean"] = True
    else:
        mic["snr_db"] = float(snr_db)
    ears = {"grammars": GPSR_GRAMMARS, "grammar": "gpsr", "outputs": "speech/text",
            "self_speech": speaker_topic, "say": speaker_topic}
    if arena:  # an empty value is no ROS argument ('-p arena:=' does not parse): the default
        ears["arena"] = arena
    return [
        NodeSpec("room_microphone", entry_or_module("room_microphone",
                                                    "sim_robots.world.microphone"),
                 ns, mic, ready_topic="audio/in", ready_timeout=90.0),
        NodeSpec("speech_recognizer", entry_or_module("speech_recognizer",
                                                      "taig_ros.nodes.speech_recognizer"),
                 ns, ears,
                 ready_topic="speech/heard", ready_timeout=180.0),
    ]


@dataclass
class HeardLine:
    """One utterance of an in-process voice episode: who said what, and what was heard."""

    who: str
    said: str
    frameset: str
    heard: Heard


@dataclass
class VoiceChannel:
    """People's words through the room and the recogniser, in process (module doc): call
    :meth:`hear` with what a person says; it returns what the robot heard. ``lines`` keeps
    every utterance; ``on_line`` is told of each."""

    arena: str = ""
    snr_db: float | None = DEFAULT_SNR_DB
    seed: int = 0
    recognizer: Any = None
    lines: list[HeardLine] = field(default_factory=list)
    on_line: Callable[[HeardLine], None] | None = None

    def prepare(self) -> VoiceChannel:
        """Build the recogniser and its grammars now (seconds), not at the first utterance:
        the operator would take the robot's long silence for a stuck run."""
        self._recognizer()
        return self

    def _recognizer(self) -> Any:
        if self.recognizer is None:
            # deferred: the voice extra (pocketsphinx) only when a voice episode runs
            from taig_ros.voice import GrammarContext, Recognizer, load_providers

            grammars = load_providers(GPSR_GRAMMARS, GrammarContext(arena=self.arena))
            self.recognizer = Recognizer(grammars, active="gpsr")
        return self.recognizer

    def hear(self, text: str, frameset: str, who: str = "operator") -> str:
        """What the robot hears when ``who`` (a role of the people's voices) says ``text``
        while it listens in ``frameset``."""
        recognizer = self._recognizer()
        speech = person_voice(who).speak(text)
        clip = mix(speech, self.snr_db, seed=self.seed + len(self.lines))
        samples = np.frombuffer(to_s16le(clip), dtype="<i2")
        grammar = frameset if frameset in recognizer.grammars else None
        heard = recognizer.decode(samples, grammar)
        line = HeardLine(who, text, frameset, heard)
        self.lines.append(line)
        if self.on_line is not None:
            self.on_line(line)
        return heard.text
