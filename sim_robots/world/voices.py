"""Offline speech for the simulated people (flite) and the robot (espeak-ng), as 16 kHz samples.

:class:`PersonVoice` speaks text with one of flite's voices from Debian (``slt``, ``rms``,
``awb``, ``kal16``, ``kal``), optionally slowed or raised, and :func:`robot_speech` with
espeak-ng (the voice the robots already speak with, :mod:`sim_robots.world.speech`). Both return
float32 samples in [-1, 1] at :data:`~taig_interfaces_py.messages.AUDIO_SAMPLE_RATE` (16 kHz),
resampled with :func:`scipy.signal.resample_poly` when the synthesiser writes another rate
(espeak-ng: 22.05 kHz; flite's ``kal``: 8 kHz), with the leading and trailing silence the
synthesisers add trimmed off and the level normalised to :data:`SPEECH_DBFS` of active speech,
so that a mix's signal-to-noise ratio (:mod:`sim_robots.world.room_audio`) means the same for
every voice.

Design: people and robot speak with different synthesisers on purpose. The recogniser must not
be tested on the robot's formant voice (issue 22 measured espeak-ng at 11/48 exact sentences
where flite's voices reach 48/48), and the robot's own voice reaching its microphone must be
told apart from a person's (docs/gpsr.md, "Voice").
"""
from __future__ import annotations

import shutil
import subprocess
import tempfile
import wave
from dataclasses import dataclass
from functools import lru_cache
from math import gcd
from pathlib import Path

import numpy as np

from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE
from taig_interfaces_py.names import RELIABLE, STRING, Endpoint

SAY = Endpoint(
    "sim/voice/say", "topic", STRING, RELIABLE, None,
    "in: what a simulated person says (plain text, or JSON {text, voice}); the room's "
    "microphone speaks it with flite into audio/in")
SAID = Endpoint(
    "sim/voice/said", "topic", STRING, RELIABLE, None,
    "out: each utterance put into audio/in: JSON {text, voice, speaker, start, end} (stream s)")
UTTERANCE_AUDIO = Endpoint(
    "audio/utterance", "topic", "std_msgs/msg/UInt8MultiArray", RELIABLE, None,
    "out: each person's utterance as the microphone picked it up (S16LE, 0.3 s of room either "
    "side), layout.dim[0].label its sim/voice/said line")
"""The room's topics (relative to the robot's namespace; :mod:`sim_robots.world.microphone`
serves them): a simulated person speaks by publishing on :data:`SAY`."""

FLITE_VOICES = ("slt", "rms", "awb", "kal16", "kal")
"""The voices Debian's flite package has built in."""
SPEECH_DBFS = -26.0
"""The RMS level (dB full scale) of active speech after :func:`normalise` (a speaker about a
metre from the microphone)."""
ACTIVE_DB = -35.0
"""A 20 ms frame is active speech when its RMS is within this many dB of the loudest frame."""
FRAME = AUDIO_SAMPLE_RATE // 50
"""Samples per 20 ms analysis frame."""


class SynthesisError(RuntimeError):
    """A synthesiser is missing or failed (the message says which and how to install it)."""


@dataclass(frozen=True)
class PersonVoice:
    """One simulated person's voice: a flite ``voice``, a ``stretch`` of its durations (1.0 as
    built; 1.1 is 10 % slower) and a ``pitch`` shift of its mean F0 in Hz (0: as built)."""

    voice: str = "slt"
    stretch: float = 1.0
    pitch: float = 0.0

    def __post_init__(self) -> None:
        if self.voice not in FLITE_VOICES:
            raise ValueError(f"unknown flite voice {self.voice!r}; flite has {FLITE_VOICES}")
        if not 0.5 <= self.stretch <= 2.0:
            raise ValueError(f"stretch must be in [0.5, 2], got {self.stretch}")

    @property
    def label(self) -> str:
        """A short name (``rms``, ``slt+10%``)."""
        extra = (f"{(self.stretch - 1) * 100:+.0f}%" if self.stretch != 1.0 else "") + \
            (f"{self.pitch:+.0f}Hz" if self.pitch else "")
        return self.voice + extra

    def speak(self, text: str) -> np.ndarray:
        """``text`` spoken, as float32 samples at 16 kHz (normalised, silence trimmed)."""
        return _flite(text, self.voice, self.stretch, self.pitch).copy()


PEOPLE_VOICES: dict[str, PersonVoice] = {
    "operator": PersonVoice("slt"),
    "person": PersonVoice("rms"),
    "partner": PersonVoice("awb"),
    "guest": PersonVoice("kal16"),
}
"""Who speaks with which voice in the simulator: the GPSR operator, the house's people, the
teaching partner, and a spare."""


def person_voice(who: str) -> PersonVoice:
    """The voice of ``who``: a key of :data:`PEOPLE_VOICES`, or a flite voice name."""
    if who in PEOPLE_VOICES:
        return PEOPLE_VOICES[who]
    return PersonVoice(who)


def flite_available() -> bool:
    """True when the ``flite`` program is installed (``make system-deps``)."""
    return shutil.which("flite") is not None


def espeak_available() -> bool:
    """True when ``espeak-ng`` is installed."""
    return shutil.which("espeak-ng") is not None


@lru_cache(maxsize=512)
def _flite(text: str, voice: str, stretch: float, pitch: float) -> np.ndarray:
    program = shutil.which("flite")
    if program is None:
        raise SynthesisError("flite is not installed (apt-get install flite; make system-deps)")
    args = [program, "-voice", voice]
    if stretch != 1.0:
        args += ["--setf", f"duration_stretch={stretch}"]
    if pitch:
        base = {"slt": 170.0, "kal": 105.0, "kal16": 105.0}.get(voice, 110.0)
        args += ["--setf", f"int_f0_target_mean={base + pitch}"]
    return _run_to_samples(args + ["-t", text, "-o"], "flite")


@lru_cache(maxsize=256)
def _espeak(text: str, voice: str) -> np.ndarray:
    program = shutil.which("espeak-ng")
    if program is None:
        raise SynthesisError("espeak-ng is not installed (make system-deps)")
    return _run_to_samples([program, "-v", voice, "-w"], "espeak-ng", text_last=text)


def robot_speech(text: str, voice: str = "en") -> np.ndarray:
    """What the robot says (espeak-ng, ``voice`` as :class:`~sim_robots.world.speech.Voice`
    takes it) as float32 samples at 16 kHz, normalised like a person's speech."""
    return _espeak(text, voice).copy()


def _run_to_samples(args: list[str], what: str, text_last: str | None = None) -> np.ndarray:
    """Run a synthesiser that writes a WAV file (its path appended to ``args``, then ``--
    text_last`` when given) and return the file's speech."""
    with tempfile.TemporaryDirectory(prefix="taig-voice-") as tmp:
        path = Path(tmp) / "speech.wav"
        command = [*args, str(path)] + (["--", text_last] if text_last is not None else [])
        try:
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, timeout=30)
        except (subprocess.SubprocessError, OSError) as exc:
            raise SynthesisError(f"{what} failed: {exc}") from exc
        rate, samples = read_wav(path)
    samples = normalise(trim(resample(samples, rate)))
    samples.setflags(write=False)
    return samples


def read_wav(path: str | Path) -> tuple[int, np.ndarray]:
    """A 16-bit PCM WAV file's rate and its first channel as float32 in [-1, 1]."""
    with wave.open(str(path), "rb") as w:
        if w.getsampwidth() != 2:
            raise SynthesisError(f"{path}: expected 16-bit PCM, got {8 * w.getsampwidth()}-bit")
        data = np.frombuffer(w.readframes(w.getnframes()), dtype="<i2")
        data = data.reshape(-1, w.getnchannels())[:, 0]
        return w.getframerate(), data.astype(np.float32) / 32768.0


def write_wav(path: str | Path, samples: np.ndarray, rate: int = AUDIO_SAMPLE_RATE) -> Path:
    """Write float samples in [-1, 1] as a mono 16-bit WAV file."""
    path = Path(path)
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(to_s16le(samples))
    return path


def resample(samples: np.ndarray, rate: int, to: int = AUDIO_SAMPLE_RATE) -> np.ndarray:
    """``samples`` at ``rate`` Hz resampled to ``to`` Hz (polyphase, scipy)."""
    if rate == to:
        return samples.astype(np.float32)
    from scipy.signal import resample_poly  # deferred: start-up time (scipy.signal is slow)

    g = gcd(rate, to)
    return resample_poly(samples, to // g, rate // g).astype(np.float32)


def frame_rms(samples: np.ndarray) -> np.ndarray:
    """The RMS of each whole 20 ms frame."""
    n = len(samples) // FRAME
    if n == 0:
        return np.zeros(0, dtype=np.float64)
    frames = samples[:n * FRAME].astype(np.float64).reshape(n, FRAME)
    return np.sqrt(np.mean(frames ** 2, axis=1))


def active(samples: np.ndarray) -> np.ndarray:
    """The samples of the active-speech frames (:data:`ACTIVE_DB`); all when too short."""
    rms = frame_rms(samples)
    if len(rms) == 0 or rms.max() == 0:
        return samples
    keep = rms >= rms.max() * 10 ** (ACTIVE_DB / 20)
    n = len(rms)
    return samples[:n * FRAME].reshape(n, FRAME)[keep].ravel()


def speech_rms(samples: np.ndarray) -> float:
    """The RMS of the active speech in ``samples``: the S of a signal-to-noise ratio."""
    part = active(samples).astype(np.float64)
    return float(np.sqrt(np.mean(part ** 2))) if len(part) else 0.0


def trim(samples: np.ndarray, keep: float = 0.05) -> np.ndarray:
    """``samples`` without the silence before the first and after the last active frame,
    keeping ``keep`` seconds either side."""
    rms = frame_rms(samples)
    if len(rms) == 0 or rms.max() == 0:
        return samples
    loud = np.flatnonzero(rms >= rms.max() * 10 ** (ACTIVE_DB / 20))
    pad = int(keep * AUDIO_SAMPLE_RATE)
    start = max(0, int(loud[0]) * FRAME - pad)
    end = min(len(samples), (int(loud[-1]) + 1) * FRAME + pad)
    return samples[start:end]


def normalise(samples: np.ndarray, dbfs: float = SPEECH_DBFS) -> np.ndarray:
    """``samples`` scaled so that their active speech has an RMS of ``dbfs`` dB full scale."""
    rms = speech_rms(samples)
    if rms == 0:
        return samples.astype(np.float32)
    return (samples * (10 ** (dbfs / 20) / rms)).astype(np.float32)


def to_s16le(samples: np.ndarray) -> bytes:
    """Float samples in [-1, 1] as 16-bit little-endian bytes (clipped): ``audio/in``'s
    format."""
    return (np.clip(samples, -1.0, 32767 / 32768) * 32768.0).astype("<i2").tobytes()


def from_s16le(data: bytes) -> np.ndarray:
    """16-bit little-endian bytes as float32 samples in [-1, 1]."""
    return np.frombuffer(bytes(data), dtype="<i2").astype(np.float32) / 32768.0
