"""The room's stream is what the recogniser hears (issue 22, item 4): a person's utterance in
the microphone's chunks comes out of the recogniser's voice activity detector and decoder, the
room noise alone gives nothing."""
from __future__ import annotations

import pytest

from sim_robots.world import voices
from sim_robots.world.room_audio import RoomMicrophone

pytest.importorskip("pocketsphinx")
pytestmark = pytest.mark.skipif(not voices.flite_available(),
                                reason="flite is not installed (make system-deps)")
SENTENCES = ["bring me the apple from the kitchen table", "find jennifer and escort her to the "
             "bathroom", "yes", "no"]


@pytest.fixture(scope="module")
def recognizer():
    from taig_ros.voice import Recognizer, SpeechGrammar

    return Recognizer({"commands": SpeechGrammar.from_phrases("commands", SENTENCES)})


def _feed(recognizer, mic, seconds):
    heard = []
    for chunk in mic.chunks(seconds, chunk=0.05):
        heard += recognizer.feed(voices.to_s16le(chunk))
    return heard


@pytest.mark.parametrize("snr", [None, 20.0])
def test_a_person_in_the_room_is_heard_and_the_room_alone_is_not(recognizer, snr):
    recognizer.reset()
    mic = RoomMicrophone(snr, seed=2)
    assert _feed(recognizer, mic, 1.5) == []  # the room's noise: nothing
    mic.say(voices.PersonVoice("slt").speak(SENTENCES[0]))
    heard = _feed(recognizer, mic, 4.5) + recognizer.flush()
    assert [h.text for h in heard] == [SENTENCES[0]]
