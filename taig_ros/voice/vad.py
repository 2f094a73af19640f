"""Utterances out of a stream of 16 kHz audio: webrtcvad, an energy floor and a flatness gate.

The stream is cut into 30 ms frames. A frame is speech when webrtcvad (mode 3, its most
aggressive) says so, its level is above ``floor`` (dBFS; silence and dither never open an
utterance) and its spectrum is not flat (``max_flatness``: webrtcvad calls steady white noise
speech; voiced speech has a peaked spectrum). An utterance opens when most of the last
``window`` frames are speech (with those frames kept, so its first syllable is not cut), and
closes after ``end_silence`` seconds without speech; shorter than ``min_speech`` seconds of
speech, it is dropped as a click or a cough. The decoder sees the utterance with its lead-in
and trailing silence.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from .errors import require

RATE = 16000
FRAME = 480
"""Samples per VAD frame (30 ms at 16 kHz)."""


@dataclass
class Utterance:
    """One utterance found in the stream: its samples and where it starts (seconds)."""

    samples: np.ndarray
    start: float

    @property
    def duration(self) -> float:
        """Its length in seconds."""
        return len(self.samples) / RATE


def frame_level(frame: np.ndarray) -> float:
    """The frame's RMS level in dBFS (-100 for digital silence)."""
    rms = float(np.sqrt(np.mean(frame.astype(np.float64) ** 2)))
    return 20.0 * np.log10(rms / 32768.0) if rms > 0 else -100.0


def spectral_flatness(frame: np.ndarray) -> float:
    """Geometric over arithmetic mean of the frame's power spectrum, 100 Hz-4 kHz: near 1
    for white noise, well below for voiced speech."""
    spectrum = np.abs(np.fft.rfft(frame.astype(np.float64) * np.hanning(len(frame)))) ** 2
    band = spectrum[3:121] + 1e-9  # 33 Hz bins: 100 Hz .. 4 kHz
    return float(np.exp(np.mean(np.log(band))) / np.mean(band))


class Segmenter:
    """Feeds on audio chunks, yields :class:`Utterance` objects (see the module doc)."""

    def __init__(self, mode: int = 3, floor: float = -50.0, max_flatness: float = 0.35,
                 window: int = 10, ratio: float = 0.6, end_silence: float = 0.5,
                 min_speech: float = 0.25, max_utterance: float = 20.0) -> None:
        webrtcvad = require("webrtcvad")
        self._vad = webrtcvad.Vad(mode)
        self.floor = floor
        self.max_flatness = max_flatness
        self.window = window
        self.ratio = ratio
        self.end_frames = max(1, round(end_silence * RATE / FRAME))
        self.min_frames = max(1, round(min_speech * RATE / FRAME))
        self.max_frames = round(max_utterance * RATE / FRAME)
        self.reset()

    def reset(self) -> None:
        """Forget buffered audio and any open utterance (the clock runs on)."""
        self._pending = np.zeros(0, dtype=np.int16)
        self._ring: deque[tuple[np.ndarray, bool]] = deque(maxlen=self.window)
        self._open: list[np.ndarray] | None = None
        self._voiced = 0
        self._quiet = 0
        self._start_frame = 0
        self._frames_seen = getattr(self, "_frames_seen", 0)

    @property
    def clock(self) -> float:
        """Seconds of audio framed so far."""
        return self._frames_seen * FRAME / RATE

    def is_speech(self, frame: np.ndarray) -> bool:
        """One frame's verdict (see the module doc)."""
        if frame_level(frame) < self.floor:
            return False
        if spectral_flatness(frame) > self.max_flatness:
            return False
        return bool(self._vad.is_speech(frame.tobytes(), RATE))

    def feed(self, samples: np.ndarray) -> list[Utterance]:
        """Take more samples; the utterances they finish."""
        data = np.concatenate([self._pending, samples.astype(np.int16, copy=False)])
        whole = len(data) // FRAME * FRAME
        self._pending = data[whole:]
        out: list[Utterance] = []
        for i in range(0, whole, FRAME):
            done = self._frame(data[i:i + FRAME])
            if done is not None:
                out.append(done)
        return out

    def flush(self) -> list[Utterance]:
        """End an open utterance now (the stream stopped)."""
        done = self._close() if self._open is not None else None
        self._pending = np.zeros(0, dtype=np.int16)
        return [done] if done is not None else []

    def _frame(self, frame: np.ndarray) -> Utterance | None:
        speech = self.is_speech(frame)
        self._frames_seen += 1
        if self._open is None:
            self._ring.append((frame, speech))
            if sum(s for _, s in self._ring) >= self.ratio * self.window:
                self._open = [f for f, _ in self._ring]
                self._voiced = sum(s for _, s in self._ring)
                self._start_frame = self._frames_seen - len(self._ring)
                self._quiet = 0
                self._ring.clear()
            return None
        self._open.append(frame)
        if speech:
            self._voiced += 1
            self._quiet = 0
        else:
            self._quiet += 1
        if self._quiet >= self.end_frames or len(self._open) >= self.max_frames:
            return self._close()
        return None

    def _close(self) -> Utterance | None:
        frames, voiced = self._open or [], self._voiced
        self._open, self._voiced, self._quiet = None, 0, 0
        if voiced < self.min_frames:
            return None
        return Utterance(np.concatenate(frames), self._start_frame * FRAME / RATE)
