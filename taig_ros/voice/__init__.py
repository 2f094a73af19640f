"""Voice in: the speech recogniser's engine, free of ROS (docs/voice.md).

Voice activity detection (:mod:`.vad`), grammars as data (:mod:`.grammar`), offline
pronunciations (:mod:`.pronounce`) and the pocketsphinx recogniser (:mod:`.recognizer`).
pocketsphinx, webrtcvad and soxr are imported when first used; without them
:class:`VoiceUnavailable` names the ``voice`` extra. The node around it is
:mod:`taig_ros.nodes.speech_recognizer`.
"""
from .errors import VoiceUnavailable
from .grammar import (
    OPEN,
    GrammarContext,
    GrammarError,
    SpeechGrammar,
    load_provider,
    load_providers,
    phrase_expansion,
    words_of,
)
from .pronounce import Pronouncer
from .recognizer import Recognizer, as_samples

__all__ = [
    "OPEN", "GrammarContext", "GrammarError", "Pronouncer", "Recognizer", "SpeechGrammar",
    "VoiceUnavailable", "as_samples", "load_provider", "load_providers", "phrase_expansion",
    "words_of",
]
