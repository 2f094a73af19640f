"""Silence and noise are not utterances: the VAD (webrtcvad, an energy floor and a flatness
gate) lets none of them through, and the recogniser hears nothing; speech in between is one
utterance."""
from __future__ import annotations

import numpy as np
import pytest

from taig_ros.voice import Recognizer, SpeechGrammar
from taig_ros.voice.vad import Segmenter
from tests.voice.audio import brown_noise, hum, silence, utterance, white_noise

NOISES = {"silence": silence(3.0), "white noise": white_noise(3.0), "hum": hum(3.0),
          "rumble": brown_noise(3.0), "quiet hiss": white_noise(3.0, level=30.0)}


@pytest.fixture(scope="module")
def recognizer():
    grammar = SpeechGrammar("cmd", {"s": "go to the (kitchen | bedroom) | yes | no"})
    return Recognizer({"cmd": grammar})


@pytest.mark.parametrize("name", sorted(NOISES))
def test_silence_and_noise_open_no_utterance_and_are_not_heard(name, recognizer):
    segmenter = Segmenter()
    noise = NOISES[name]
    assert segmenter.feed(noise) + segmenter.flush() == []
    for chunk in np.array_split(noise, 30):  # the stream, as the node gets it
        assert recognizer.feed(chunk.tobytes()) == []
    assert recognizer.flush() == []
    # even decoded whole, past the VAD, noise yields no sentence
    assert recognizer.decode(noise).text == ""


def test_speech_between_silences_is_one_utterance(recognizer):
    audio = np.concatenate([silence(1.0), utterance("go to the kitchen"), white_noise(1.0),
                            silence(0.5)])
    heard, base = [], recognizer.segmenter.clock  # start counts from the recogniser's start
    for chunk in np.array_split(audio, 50):
        heard += recognizer.feed(chunk.tobytes())
    heard += recognizer.flush()
    assert [h.text for h in heard] == ["go to the kitchen"]
    assert 1.0 <= heard[0].start - base <= 2.0 and 0.8 <= heard[0].duration <= 3.0
    assert heard[0].grammar == "cmd" and not heard[0].open_vocabulary


def test_an_odd_chunk_is_refused_with_the_reason(recognizer):
    with pytest.raises(ValueError, match="not a whole number of 16-bit samples"):
        recognizer.feed(b"\x00\x01\x02")
