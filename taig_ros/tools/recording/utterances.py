"""The utterances a run's MCAP file holds: what the robot's speech recogniser heard, each with
its audio (issue 22, item 5).

The recorder (:mod:`taig_ros.nodes.recorder`) writes ``<robot>/speech/heard`` (a
:class:`~taig_interfaces_py.Heard` envelope per decoded utterance) and
``<robot>/speech/heard_audio`` (the samples the decoder got, 16 kHz mono S16LE bytes in a
std_msgs/UInt8MultiArray whose ``layout.dim[0].label`` is the utterance's id).
:func:`heard_utterances` pairs them by ``utterance_id``; :func:`write_wavs` saves each as a WAV
file to listen to.
"""
from __future__ import annotations

import wave
from dataclasses import dataclass
from pathlib import Path

from taig_interfaces_py import Heard, WireError, decode, names
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE
from taig_ros.nodes.recorder import HEARD_AUDIO


@dataclass(frozen=True)
class HeardUtterance:
    """One utterance of a recording: the recogniser's :class:`Heard`, its audio (S16LE bytes;
    empty when the file holds none for it), the topic it came on and its log time (UNIX ns)."""

    heard: Heard
    audio: bytes
    topic: str
    log_time: int

    @property
    def seconds(self) -> float:
        """The audio's length in seconds."""
        return len(self.audio) / 2 / AUDIO_SAMPLE_RATE


def heard_utterances(path: str | Path) -> list[HeardUtterance]:
    """Every ``speech/heard`` of the MCAP file at ``path``, in order, with its audio."""
    from mcap.reader import make_reader  # deferred: mcap only when reading a recording
    from mcap_ros2.decoder import DecoderFactory

    heard: list[tuple[str, int, Heard]] = []
    audio: dict[tuple[str, str], bytes] = {}
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, message, ros in reader.iter_decoded_messages():
            topic = channel.topic
            if topic.endswith("/" + names.SPEECH_HEARD.name):
                try:
                    heard.append((topic, message.log_time, decode(ros.data, Heard)))
                except WireError:
                    continue
            elif topic.endswith("/" + HEARD_AUDIO):
                label = ros.layout.dim[0].label if ros.layout.dim else ""
                robot = topic[:-len(HEARD_AUDIO)]
                audio[(robot, label)] = bytes(ros.data)
    found = []
    for topic, log_time, one in heard:
        robot = topic[:-len(names.SPEECH_HEARD.name)]
        found.append(HeardUtterance(one, audio.get((robot, one.utterance_id), b""), topic,
                                    log_time))
    return found


def write_wavs(path: str | Path, directory: str | Path) -> list[Path]:
    """Write the audio of each utterance of the recording at ``path`` to
    ``<directory>/<n>_<utterance_id>.wav``; returns the files written."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for n, utterance in enumerate(heard_utterances(path), 1):
        if not utterance.audio:
            continue
        name = "".join(c if c.isalnum() or c in "-_" else "_"
                       for c in utterance.heard.utterance_id) or "utterance"
        target = directory / f"{n:03d}_{name}.wav"
        with wave.open(str(target), "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(AUDIO_SAMPLE_RATE)
            w.writeframes(utterance.audio)
        written.append(target)
    return written
