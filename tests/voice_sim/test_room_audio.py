"""The simulated people's voices and the room's noise (issue 22, item 4): the SNR is what was
asked, the noise is seeded, two voices differ, the robot's own voice is louder at its
microphone, and the stream is cut into whole S16LE chunks."""
from __future__ import annotations

import numpy as np
import pytest

from sim_robots.world import room_audio, voices
from sim_robots.world.room_audio import RoomMicrophone, RoomNoise, mix, snr_of
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE

needs_flite = pytest.mark.skipif(not voices.flite_available(),
                                 reason="flite is not installed (make system-deps)")
SENTENCE = "bring me the apple from the kitchen table"


def _tone(seconds: float = 1.5, hz: float = 220.0) -> np.ndarray:
    """A stand-in for speech when flite is not needed: a normalised tone."""
    t = np.arange(int(seconds * AUDIO_SAMPLE_RATE)) / AUDIO_SAMPLE_RATE
    return voices.normalise(np.sin(2 * np.pi * hz * t).astype(np.float32))


def _noise_part(clip: np.ndarray, speech: np.ndarray, lead: float = 0.3) -> np.ndarray:
    start = int(lead * AUDIO_SAMPLE_RATE)
    padded = np.zeros_like(clip, dtype=np.float64)
    padded[start:start + len(speech)] = speech
    return clip - padded


@pytest.mark.parametrize("snr", [0.0, 10.0, 25.0])
def test_mix_has_the_snr_asked_for(snr):
    speech = _tone()
    clip = mix(speech, snr, seed=3)
    assert snr_of(speech, _noise_part(clip, speech)) == pytest.approx(snr, abs=0.05)


def test_clean_mix_is_the_speech_in_silence():
    speech = _tone()
    clip = mix(speech, None, lead=0.3, tail=0.5)
    assert len(clip) == len(speech) + int(0.8 * AUDIO_SAMPLE_RATE)
    assert not _noise_part(clip, speech).any()


def test_noise_is_seeded_and_independent_of_block_sizes():
    whole = RoomNoise(seed=5).block(24000)
    cut = RoomNoise(seed=5)
    pieces = np.concatenate([cut.block(n) for n in (1000, 7000, 16000)])
    assert np.array_equal(whole, pieces)
    assert not np.allclose(whole, RoomNoise(seed=6).block(24000))
    assert np.sqrt(np.mean(RoomNoise(seed=1).block(5 * AUDIO_SAMPLE_RATE) ** 2)) == \
        pytest.approx(1.0, abs=0.1)


def test_noise_is_coloured_and_has_babble():
    """Pink: more power below 500 Hz than in 4-8 kHz; the babble's syllables and talk spurts
    make its level vary over time (100 ms windows) more than steady pink noise's does."""
    noise = RoomNoise(seed=2).block(8 * AUDIO_SAMPLE_RATE)
    spectrum = np.abs(np.fft.rfft(noise)) ** 2
    freqs = np.fft.rfftfreq(len(noise), 1 / AUDIO_SAMPLE_RATE)
    low = spectrum[(freqs > 50) & (freqs < 500)].mean()
    high = spectrum[(freqs > 4000) & (freqs < 8000)].mean()
    assert low > 10 * high

    def variation(x: np.ndarray) -> float:
        n = len(x) // 1600
        level = np.sqrt((x[:n * 1600].reshape(n, 1600) ** 2).mean(axis=1))
        return float(level.std() / level.mean())

    pink = RoomNoise(seed=2, babble_share=0.0).block(8 * AUDIO_SAMPLE_RATE)
    babble = RoomNoise(seed=2, babble_share=1.0).block(8 * AUDIO_SAMPLE_RATE)
    assert variation(babble) > 1.3 * variation(pink)


def test_microphone_stream_mixes_at_the_snr_and_queues_people():
    mic = RoomMicrophone(snr_db=10.0, seed=4)
    speech = _tone(1.0)
    first = mic.say(speech)
    second = mic.say(speech, gap=0.25)
    assert first == (0, len(speech))
    assert second[0] == len(speech) + int(0.25 * AUDIO_SAMPLE_RATE)  # one after another
    assert mic.busy
    stream = np.concatenate(list(mic.chunks(3.0, chunk=0.05)))
    assert len(stream) == 3 * AUDIO_SAMPLE_RATE and not mic.busy
    noise = stream[second[1]:]
    assert snr_of(speech, noise) == pytest.approx(10.0, abs=1.0)
    alone = RoomMicrophone(snr_db=10.0, seed=4)
    assert np.array_equal(np.concatenate(list(alone.chunks(3.0)))[second[1]:], noise)


def test_a_person_lets_the_robot_finish_before_speaking():
    mic = RoomMicrophone(snr_db=None)
    robot = mic.robot_says(_tone(1.0))
    start, _ = mic.say(_tone(0.5))
    assert start == robot[1] + int(room_audio.AFTER_ROBOT_S * AUDIO_SAMPLE_RATE)


def test_the_robot_says_one_sentence_after_another():
    mic = RoomMicrophone(snr_db=None)
    first = mic.robot_says(_tone(1.0))
    second = mic.robot_says(_tone(0.5))
    assert second[0] == first[1]


def test_robot_voice_is_louder_at_its_own_microphone():
    mic = RoomMicrophone(snr_db=None)
    speech = _tone(0.5)
    mic.robot_says(speech)
    heard = mic.read(len(speech))
    gain = 20 * np.log10(voices.speech_rms(heard) / voices.speech_rms(speech))
    assert gain == pytest.approx(room_audio.OWN_VOICE_GAIN_DB, abs=0.1)


def test_s16le_round_trip_and_clipping():
    samples = np.array([0.0, 0.5, -0.5, 1.5, -1.5], dtype=np.float32)
    data = voices.to_s16le(samples)
    assert len(data) == 2 * len(samples)
    back = voices.from_s16le(data)
    assert back[1] == pytest.approx(0.5, abs=1e-4) and back[3] < 1.0 and back[4] == -1.0


@needs_flite
def test_flite_voices_are_16k_normalised_and_differ():
    slt = voices.PersonVoice("slt").speak(SENTENCE)
    rms = voices.PersonVoice("rms").speak(SENTENCE)
    for samples in (slt, rms):
        assert 1.0 < len(samples) / AUDIO_SAMPLE_RATE < 5.0
        assert 20 * np.log10(voices.speech_rms(samples)) == pytest.approx(voices.SPEECH_DBFS,
                                                                          abs=0.01)
    # a female and a male voice: their pitch (zero crossings of the band-limited signal) and
    # their spectra differ
    spectra = [np.abs(np.fft.rfft(s[:16000])) for s in (slt, rms)]
    centroid = [float((np.arange(len(x)) * x).sum() / x.sum()) for x in spectra]
    assert abs(centroid[0] - centroid[1]) > 0.05 * max(centroid)
    assert np.array_equal(slt, voices.PersonVoice("slt").speak(SENTENCE))  # deterministic
    assert not np.array_equal(voices.PersonVoice("slt", stretch=1.2).speak(SENTENCE)[:len(slt)],
                              slt)


@needs_flite
def test_people_have_other_voices_than_the_robot():
    assert len({v.voice for v in voices.PEOPLE_VOICES.values()}) >= 3
    assert voices.person_voice("operator") != voices.person_voice("person")
    with pytest.raises(ValueError):
        voices.person_voice("nobody")


@pytest.mark.skipif(not voices.espeak_available(), reason="espeak-ng is not installed")
def test_robot_speech_is_resampled_to_16k():
    samples = voices.robot_speech("Please give me a task")
    assert samples.dtype == np.float32 and 0.5 < len(samples) / AUDIO_SAMPLE_RATE < 4.0
