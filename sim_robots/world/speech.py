"""Speaking text into WAV files with espeak-ng, when it is installed."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path


class Voice:
    """Writes each utterance to ``<directory>/<n>.wav`` through espeak-ng, in espeak-ng's
    ``voice`` (``-v``: a language, optionally ``+variant``, e.g. ``en-us+f3``).

    ``available`` is False (and :meth:`speak` returns None) when espeak-ng is not installed.
    """

    def __init__(self, directory: str | Path, program: str = "espeak-ng",
                 timeout: float = 10.0, voice: str = "en") -> None:
        self.directory = Path(directory)
        self.voice = voice
        self.program = shutil.which(program)
        self.timeout = timeout
        self.count = 0

    @property
    def available(self) -> bool:
        """True when espeak-ng was found."""
        return self.program is not None

    def speak(self, text: str) -> Path | None:
        """Write ``text`` as speech to the next WAV file; returns its path (None when there is
        no espeak-ng or it failed)."""
        if not self.program or not text.strip():
            return None
        self.directory.mkdir(parents=True, exist_ok=True)
        self.count += 1
        path = self.directory / f"{self.count:04d}.wav"
        try:
            subprocess.run([self.program, "-v", self.voice, "-w", str(path), "--", text], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=self.timeout)
        except (subprocess.SubprocessError, OSError):
            return None
        return path
