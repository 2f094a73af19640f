"""Spoken test sentences: flite's voices (Debian, ``make system-deps``) at 16 kHz, and noise."""
from __future__ import annotations

import functools
import shutil
import subprocess
import tempfile
import wave
from pathlib import Path

import numpy as np
import pytest

RATE = 16000


@functools.lru_cache(maxsize=64)
def spoken(text: str, voice: str = "slt") -> np.ndarray:
    """``text`` said by flite's ``voice``, as int16 samples at 16 kHz (skips without flite)."""
    soxr = pytest.importorskip("soxr")
    flite = shutil.which("flite")
    if flite is None:
        pytest.skip("flite is not installed (make system-deps)")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "said.wav"
        subprocess.run([flite, "-voice", voice, "-t", text, "-o", str(path)], check=True,
                       timeout=30)
        with wave.open(str(path)) as w:
            rate = w.getframerate()
            samples = np.frombuffer(w.readframes(w.getnframes()), dtype=np.int16)
    if rate != RATE:
        samples = soxr.resample(samples, rate, RATE).astype(np.int16)
    return samples


def silence(seconds: float) -> np.ndarray:
    """Digital silence."""
    return np.zeros(int(seconds * RATE), dtype=np.int16)


def white_noise(seconds: float, level: float = 2000.0, seed: int = 0) -> np.ndarray:
    """Steady white noise (webrtcvad alone calls it speech)."""
    rng = np.random.default_rng(seed)
    return (rng.standard_normal(int(seconds * RATE)) * level).astype(np.int16)


def hum(seconds: float, hz: float = 150.0, level: float = 5000.0) -> np.ndarray:
    """A mains-like hum."""
    t = np.arange(int(seconds * RATE)) / RATE
    return (np.sin(2 * np.pi * hz * t) * level).astype(np.int16)


def brown_noise(seconds: float, seed: int = 1) -> np.ndarray:
    """Rumble: integrated white noise, low-passed."""
    rng = np.random.default_rng(seed)
    walk = np.cumsum(rng.standard_normal(int(seconds * RATE)))
    walk -= np.convolve(walk, np.ones(400) / 400, mode="same")
    return np.clip(walk * 80, -32000, 32000).astype(np.int16)


def utterance(text: str, voice: str = "slt", pad: float = 0.6) -> np.ndarray:
    """``text`` spoken with ``pad`` seconds of silence either side (so the VAD closes it)."""
    return np.concatenate([silence(pad), spoken(text, voice), silence(pad)])
