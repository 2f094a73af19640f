"""The recogniser: pocketsphinx constrained by generated grammars, with a confidence.

One pocketsphinx decoder (its bundled en-us acoustic model and dictionary) holds a JSGF search
per grammar, a phone loop, and (when an ``open`` grammar is given) the open en-us language
model. Each utterance is decoded with the active grammar and with the phone loop; the
confidence compares the two per frame (a sentence that the grammar explains as well as free
phones do is likely what was said; a forced fit scores far below) and is scaled down by how
much of the phone loop's speech the grammar's words cover (a fit that explains most of the
utterance as silence or noise is not a sentence). A hypothesis that is not a whole sentence of
the grammar (pocketsphinx's best partial path when no final state is reached) has no
confidence. Below ``fallback_below``, the open language model decodes the utterance again and
its result, marked ``open_vocabulary``, is taken when it is better; its confidence is that of
its text aligned as a one-sentence grammar, halved (:data:`OPEN_DISCOUNT`). Scores are pocketsphinx's
per-frame-normalised path scores (log base 1.0001 of what ``Hypothesis.score`` reports).

Words of a grammar missing from the dictionary get pronunciations from
:class:`~taig_ros.voice.pronounce.Pronouncer` before the grammars are compiled;
:attr:`Recognizer.pronunciations_added` lists them. Not thread-safe: one caller at a time
(the node decodes on one worker). Why pocketsphinx and this confidence: docs/decisions/voice.md.
"""
from __future__ import annotations

import itertools
import math
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from taig_interfaces_py import Heard

from .errors import require
from .grammar import OPEN, SpeechGrammar, words_of
from .pronounce import Pronouncer
from .vad import RATE, Segmenter

_LOG_BASE = math.log(1.0001)
_PHONES = "voice-phone-loop"
_FILLERS = ("<", "[", "+")
CONFIDENCE_SCALE = 3.0
"""Per-frame score difference (log base 1.0001, grammar minus phone loop) of one e-fold of
confidence odds: 0 gives 0.5, +3 gives 0.73, -6 gives 0.12."""
LANGUAGE_WEIGHT = 1.0
"""The grammars' and the phone loop's language weight: low, so both paths' scores are mostly
acoustic and compare fairly (pocketsphinx's default, 6.5, lets the phone loop's own language
model and insertion penalty decide the comparison: any sentence outscored free phones)."""
OPEN_DISCOUNT = 0.5
"""An open-vocabulary result's confidence is scaled by this: the open model picks words that
fit the sound, so its own alignment always fits well; scaled, it stays below the default
``confirm_below`` and the robot asks before it acts on words no grammar expected."""
_ALIGN = "voice-align"
SEARCH = {"beam": 1e-20, "wbeam": 1e-15, "pbeam": 1e-20}
"""Beams of the grammar search, narrower than pocketsphinx's defaults (1e-48, 7e-29, 1e-48):
half the decoding time on the GPSR grammar, the same 16/16 exact sentences measured
(docs/decisions/voice.md)."""


@dataclass(frozen=True)
class _Path:
    text: str
    score: float
    """Per-frame score (log base 1.0001)."""
    coverage: float
    """Share of frames inside words (not silence or filler)."""


def _sigmoid(x: float) -> float:
    return 1.0 / (1.0 + math.exp(-max(-50.0, min(50.0, x))))


def as_samples(chunk: bytes | bytearray | memoryview) -> np.ndarray:
    """S16LE bytes as an int16 array; ValueError for an odd number of bytes."""
    if len(chunk) % 2:
        raise ValueError(f"an audio chunk of {len(chunk)} bytes is not a whole number of "
                         "16-bit samples")
    return np.frombuffer(bytes(chunk), dtype="<i2").astype(np.int16, copy=False)


class Recognizer:
    """Decodes utterances and streams (docs/voice.md)."""

    def __init__(self, grammars: Mapping[str, SpeechGrammar], active: str | None = None, *,
                 vad_mode: int = 3, end_silence: float = 0.5, min_speech: float = 0.25,
                 reject_below: float = 0.05, fallback_below: float = 0.0,
                 pronouncer: Pronouncer | None = None) -> None:
        if not grammars:
            raise ValueError("a recogniser needs at least one grammar")
        self._ps = require("pocketsphinx")
        self.grammars = dict(grammars)
        self.reject_below = reject_below
        self.fallback_below = fallback_below
        self.segmenter = Segmenter(mode=vad_mode, end_silence=end_silence, min_speech=min_speech)
        self.pronouncer = pronouncer or Pronouncer()
        self._ids = itertools.count(1)
        started = time.monotonic()
        self._decoder = self._ps.Decoder(self._ps.Config(lm=None, loglevel="FATAL",
                                                         lw=LANGUAGE_WEIGHT, **SEARCH))
        model = os.path.join(self._ps.get_model_path(), "en-us")
        self._decoder.add_allphone_file(_PHONES, os.path.join(model, "en-us-phone.lm.bin"))
        self._open_decoder = None
        if any(g.open_vocabulary for g in self.grammars.values()):
            # its own decoder: the open model needs its default language weight
            self._open_decoder = self._ps.Decoder(self._ps.Config(
                lm=os.path.join(model, "en-us.lm.bin"), loglevel="FATAL"))
        self.pronunciations_added = self._add_missing_words()
        for grammar in self.grammars.values():
            if not grammar.open_vocabulary:
                self._decoder.add_jsgf_string(self._search(grammar.name), grammar.jsgf())
        self.build_seconds = time.monotonic() - started
        self.active = active or next(iter(self.grammars))
        self.set_grammar(self.active)
        self.decode_seconds = 0.0
        """Wall-clock seconds spent decoding (for the real-time factor)."""
        self.audio_seconds = 0.0
        """Seconds of audio decoded."""

    # --- set-up -------------------------------------------------------------------------------
    @staticmethod
    def _search(name: str) -> str:
        return f"grammar-{name}"

    def _add_missing_words(self) -> dict[str, str]:
        words: set[str] = set()
        for grammar in self.grammars.values():
            words |= grammar.words()
        missing = sorted(w for w in words if self._decoder.lookup_word(w) is None)
        added = self.pronouncer.pronounce(missing)
        for i, word in enumerate(missing):
            self._decoder.add_word(word, added[word], i == len(missing) - 1)
        return added

    # --- the API --------------------------------------------------------------------------------
    def set_grammar(self, name: str) -> None:
        """Make ``name`` the grammar :meth:`feed` decodes with; KeyError when unknown."""
        if name not in self.grammars:
            raise KeyError(f"no grammar {name!r} (have: {', '.join(sorted(self.grammars))})")
        self.active = name

    @property
    def real_time_factor(self) -> float:
        """Decoding time over audio time, so far (0 before any audio)."""
        return self.decode_seconds / self.audio_seconds if self.audio_seconds else 0.0

    def decode(self, samples: np.ndarray, grammar: str | None = None,
               fallback: bool = True) -> Heard:
        """One whole utterance (int16, 16 kHz mono) decoded with ``grammar`` (None: the active
        one), falling back to the open model when ``fallback`` and confidence is low."""
        name = grammar or self.active
        chosen = self.grammars[name]
        samples = np.ascontiguousarray(samples, dtype=np.int16)
        started = time.monotonic()
        phones = self._run(_PHONES, samples)
        text, confidence, used = "", 0.0, chosen
        if phones is not None and phones.coverage > 0:
            text, confidence = self._judge(chosen, self._run(self._search(name), samples), phones)
            open_model = self.grammars.get(OPEN)
            if (fallback and open_model is not None and open_model is not chosen
                    and confidence < self.fallback_below):
                open_text, open_confidence = self._open(samples, phones)
                if open_text and open_confidence > confidence:
                    text, confidence, used = open_text, open_confidence, open_model
        self.decode_seconds += time.monotonic() - started
        self.audio_seconds += len(samples) / RATE
        return Heard(text=text, confidence=round(confidence, 4) if text else 0.0,
                     grammar=used.name, open_vocabulary=used.open_vocabulary,
                     utterance_id=f"u{next(self._ids)}")

    def feed(self, chunk: bytes | bytearray | memoryview | np.ndarray,
             fallback: bool = True) -> list[Heard]:
        """Stream audio in (S16LE bytes or int16 samples); the utterances it finished, decoded
        with the active grammar, those that decode to nothing or below ``reject_below`` left
        out."""
        samples = chunk if isinstance(chunk, np.ndarray) else as_samples(chunk)
        return self._decoded(self.segmenter.feed(samples), fallback)

    def flush(self, fallback: bool = True) -> list[Heard]:
        """End an utterance still open and decode it."""
        return self._decoded(self.segmenter.flush(), fallback)

    def reset(self) -> None:
        """Drop buffered audio and any open utterance (while the robot speaks, say)."""
        self.segmenter.reset()

    # --- inside ---------------------------------------------------------------------------------
    def _decoded(self, utterances: list, fallback: bool) -> list[Heard]:
        out: list[Heard] = []
        for utterance in utterances:
            heard = self.decode(utterance.samples, fallback=fallback)
            if heard.text and heard.confidence >= self.reject_below:
                out.append(Heard(text=heard.text, confidence=heard.confidence,
                                 grammar=heard.grammar, open_vocabulary=heard.open_vocabulary,
                                 utterance_id=heard.utterance_id,
                                 start=round(utterance.start, 3),
                                 duration=round(utterance.duration, 3)))
        return out

    def _open(self, samples: np.ndarray, phones: _Path) -> tuple[str, float]:
        """The open model's text, and the confidence of that text aligned as a one-sentence
        grammar (so it is judged on the same scale as every grammar's result)."""
        decoder = self._open_decoder
        assert decoder is not None
        decoder.start_utt()
        decoder.process_raw(samples.tobytes(), full_utt=True)
        decoder.end_utt()
        hyp = decoder.hyp()
        text = " ".join(words_of(hyp.hypstr)) if hyp is not None else ""
        missing = [w for w in text.split() if self._decoder.lookup_word(w) is None]
        if not text or missing:
            return "", 0.0
        sentence = SpeechGrammar.from_phrases("align", [text])
        self._decoder.add_jsgf_string(_ALIGN, sentence.jsgf())
        aligned, confidence = self._judge(sentence, self._run(_ALIGN, samples), phones)
        return aligned, confidence * OPEN_DISCOUNT

    def _run(self, search: str, samples: np.ndarray) -> _Path | None:
        decoder = self._decoder
        decoder.activate_search(search)
        decoder.start_utt()
        decoder.process_raw(samples.tobytes(), full_utt=True)
        decoder.end_utt()
        hyp = decoder.hyp()
        frames = decoder.n_frames()
        if hyp is None or frames == 0:
            return None
        in_words = 0
        for seg in decoder.seg():
            if not seg.word.startswith(_FILLERS) and seg.word.upper() != "SIL":
                in_words += seg.end_frame - seg.start_frame + 1
        score = math.log(max(hyp.score, 1e-300)) / _LOG_BASE / frames
        return _Path(" ".join(words_of(hyp.hypstr)), score, in_words / frames)

    def _judge(self, grammar: SpeechGrammar, path: _Path | None,
               phones: _Path) -> tuple[str, float]:
        """The text of ``path`` and its confidence against the phone loop (module doc)."""
        if path is None or not path.text or not grammar.accepts(path.text):
            return "", 0.0
        acoustic = _sigmoid((path.score - phones.score) / CONFIDENCE_SCALE)
        covered = min(1.0, path.coverage / phones.coverage)
        return path.text, acoustic * covered
