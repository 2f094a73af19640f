"""Pronunciations for words the dictionary lacks, made offline with espeak-ng.

espeak-ng's own letter-to-sound rules give the phonemes (``espeak-ng -q -x --sep=_``, its
ASCII phoneme names); :data:`ESPEAK_TO_ARPABET` maps them to the CMU (ARPAbet, no stress)
phones of pocketsphinx's en-us model. No download, no model: espeak-ng is a Debian package the
robots already speak with (``make system-deps``). When espeak-ng is missing, a crude spelling
rule (:func:`spelled`) still gives every word some pronunciation, and the start-up report says
which words got which.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from collections.abc import Iterable

ESPEAK_TO_ARPABET: dict[str, str] = {
    # vowels and diphthongs (en-us)
    "a": "AE", "aa": "AE", "a#": "AH", "A:": "AA", "A@": "AA R", "A": "AA", "0": "AA",
    "O:": "AO", "O@": "AO R", "O": "AO", "o@": "AO R", "V": "AH", "@": "AH", "@2": "AH",
    "@5": "AH", "@L": "AH L", "3": "ER", "3:": "ER", "a@": "AA R", "E": "EH", "E2": "EH",
    "e@": "EH R", "I": "IH", "I2": "IH", "I#": "IH", "i": "IY", "i:": "IY", "i@": "IH R",
    "i@3": "IH R", "u:": "UW", "u": "UW", "U": "UH", "U@": "UH R", "eI": "EY", "aI": "AY",
    "aI@": "AY ER", "aI3": "AY ER", "aU": "AW", "aU@": "AW ER", "oU": "OW", "OI": "OY",
    "e": "EH", "o": "OW", "@r": "ER", "3r": "ER",
    # consonants
    "p": "P", "b": "B", "t": "T", "d": "D", "k": "K", "g": "G", "f": "F", "v": "V",
    "T": "TH", "D": "DH", "s": "S", "z": "Z", "S": "SH", "Z": "ZH", "h": "HH", "tS": "CH",
    "dZ": "JH", "m": "M", "n": "N", "N": "NG", "l": "L", "r": "R", "w": "W", "j": "Y",
    "n-": "N", "l-": "L", "m-": "M", "t#": "T", "d#": "D", "x": "K", "r-": "R", "*": "T",
    "?": "",
}
_LETTERS: dict[str, str] = {
    "a": "AE", "b": "B", "c": "K", "d": "D", "e": "EH", "f": "F", "g": "G", "h": "HH",
    "i": "IH", "j": "JH", "k": "K", "l": "L", "m": "M", "n": "N", "o": "AA", "p": "P",
    "q": "K", "r": "R", "s": "S", "t": "T", "u": "AH", "v": "V", "w": "W", "x": "K S",
    "y": "Y", "z": "Z",
}


def spelled(word: str) -> str:
    """A last-resort pronunciation, one phone per letter (when espeak-ng is missing)."""
    return " ".join(_LETTERS[c] for c in word.lower() if c in _LETTERS) or "AH"


def arpabet(espeak_phonemes: str) -> str:
    """ARPAbet phones of espeak-ng's ``-x --sep=_`` output for one word."""
    phones: list[str] = []
    for token in re.split(r"[_\s]+", espeak_phonemes.strip()):
        token = token.lstrip("',;%=")
        while token and token not in ESPEAK_TO_ARPABET:
            token = token[:-1]  # drop a length or variant mark the table does not know
        if token:
            phones.extend(ESPEAK_TO_ARPABET[token].split())
    return " ".join(phones)


class Pronouncer:
    """Pronunciations of new words through espeak-ng (see the module doc)."""

    def __init__(self, program: str = "espeak-ng", voice: str = "en-us",
                 timeout: float = 20.0) -> None:
        self.program = shutil.which(program)
        self.voice = voice
        self.timeout = timeout

    @property
    def source(self) -> str:
        """What the pronunciations come from: ``espeak-ng`` or ``spelling``."""
        return "espeak-ng" if self.program else "spelling"

    def pronounce(self, words: Iterable[str]) -> dict[str, str]:
        """Each word and its ARPAbet phones (one espeak-ng run for all of them)."""
        words = [w for w in dict.fromkeys(words) if w]
        if not words:
            return {}
        out: dict[str, str] = {}
        if self.program:
            lines = self._espeak(words)
            if len(lines) != len(words):  # espeak-ng joined or split a line: one at a time
                lines = [" ".join(self._espeak([w])) for w in words]
            out = {w: arpabet(line) for w, line in zip(words, lines)}
        return {w: (out.get(w) or spelled(w)) for w in words}

    def _espeak(self, words: list[str]) -> list[str]:
        """espeak-ng's phoneme lines for ``words``, one input line each ([] on failure)."""
        text = "\n".join(w.replace("'", "") for w in words)
        try:
            done = subprocess.run([str(self.program), "-v", self.voice, "-q", "-x", "--sep=_"],
                                  input=text, capture_output=True, text=True,
                                  timeout=self.timeout, check=True)
        except (subprocess.SubprocessError, OSError):
            return []
        return [line for line in done.stdout.splitlines() if line.strip()]
