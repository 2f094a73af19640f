"""The utterances a run's MCAP file holds: what the robot's speech recogniser heard, each with
its audio (issue 22, item 5).

The recorder (:mod:`taig_ros.nodes.recorder`) writes ``<robot>/speech/heard`` (a
:class:`~taig_interfaces_py.Heard` envelope per decoded utterance) and
``<robot>/speech/heard_audio`` (the samples the decoder got, 16 kHz mono S16LE bytes in a
std_msgs/UInt8MultiArray whose ``layout.dim[0].label`` is the utterance's id).
:func:`heard_utterances` pairs them by ``utterance_id``. In simulation the room's microphone
also publishes each person's utterance as it picked it up (``<robot>/audio/utterance``, labelled
with its ``sim/voice/said`` line); a Heard with no audio of its own gets the latest such
utterance that ended before it was heard and no earlier Heard took (``source`` says which).
:func:`write_wavs` saves each as a WAV file to listen to.
"""
from __future__ import annotations

import wave
from dataclasses import dataclass
from pathlib import Path

from taig_interfaces_py import Heard, WireError, decode, names
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE
from taig_ros.nodes.recorder import HEARD_AUDIO, MICROPHONE_UTTERANCE


@dataclass(frozen=True)
class HeardUtterance:
    """One utterance of a recording: the recogniser's :class:`Heard`, its audio (S16LE bytes;
    empty when the file holds none for it), the topic it came on and its log time (UNIX ns)."""

    heard: Heard
    audio: bytes
    topic: str
    log_time: int
    source: str = ""
    """Where the audio came from: ``recogniser`` (the samples it decoded), ``microphone``
    (the simulated room's cut of the utterance, ``said`` its line), or '' (none)."""
    said: str = ""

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
    room: list[tuple[str, int, str, bytes]] = []  # (robot, log time, said line, audio)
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
            elif topic.endswith("/" + MICROPHONE_UTTERANCE):
                label = ros.layout.dim[0].label if ros.layout.dim else ""
                room.append((topic[:-len(MICROPHONE_UTTERANCE)], message.log_time, label,
                             bytes(ros.data)))
    found = []
    taken: set[int] = set()
    for topic, log_time, one in heard:
        robot = topic[:-len(names.SPEECH_HEARD.name)]
        own = audio.get((robot, one.utterance_id))
        if own is not None:
            found.append(HeardUtterance(one, own, topic, log_time, "recogniser"))
            continue
        before = [i for i, (r, t, _, _) in enumerate(room)
                  if r == robot and t <= log_time and i not in taken]
        if before:
            taken.add(before[-1])
            _, _, said, samples = room[before[-1]]
            found.append(HeardUtterance(one, samples, topic, log_time, "microphone", said))
        else:
            found.append(HeardUtterance(one, b"", topic, log_time))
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
