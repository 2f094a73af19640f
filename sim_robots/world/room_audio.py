"""What a robot's microphone picks up in the simulated room: speech over seeded room noise.

The noise model (:class:`RoomNoise`), stationary and the same for the same seed:

- **coloured noise**: white Gaussian noise through a pink (1/f, -3 dB per octave) IIR filter
  (J. O. Smith's four-pole approximation), the hum and hiss of a room and its ventilation;
- **low babble**: :data:`TALKERS` distant talkers, each white noise band-limited to the speech
  band (2nd-order Butterworth, 200-3400 Hz) and amplitude-modulated by a syllabic envelope
  (rectified noise low-passed at 4 Hz, gated by ~2 s talk spurts), together
  :data:`BABBLE_SHARE` of the noise power (the rest is the pink noise).

Its level follows from the signal-to-noise ratio asked for: speech is at
:data:`~sim_robots.world.voices.SPEECH_DBFS` of active speech (the voices normalise it), so
noise of RMS ``SPEECH_DBFS - snr_db`` dB full scale gives that SNR, S being the RMS over the
active-speech frames (:func:`~sim_robots.world.voices.speech_rms`) and N the RMS of the noise.
``snr_db=None`` is a clean room (no noise at all).

:func:`mix` makes one utterance in noise offline (the benchmark's way, the SNR exact over the
clip); :class:`RoomMicrophone` is the stream a microphone node publishes: continuous noise, and
speech added when someone speaks (people one after another; the robot's own voice, louder by
:data:`OWN_VOICE_GAIN_DB` as its loudspeaker is close to its microphone, whenever it speaks).
"""
from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from sim_robots.world.voices import SPEECH_DBFS, speech_rms
from taig_interfaces_py.messages import AUDIO_SAMPLE_RATE

TALKERS = 4
"""Distant talkers in the babble."""
BABBLE_SHARE = 0.25
"""The babble's share of the noise power (-4.8 dB below the total; the pink noise has 0.75)."""
AFTER_ROBOT_S = 1.5
"""Seconds a person waits after the robot's own speech ends before speaking (people do not
talk over the robot; its recogniser does not listen while it speaks, and a little after)."""
OWN_VOICE_GAIN_DB = 6.0
"""How much louder the robot's own speech is at its microphone than a person's."""
_PINK_B = np.array([0.049922035, -0.095993537, 0.050612699, -0.004408786])
_PINK_A = np.array([1.0, -2.494956002, 2.017265875, -0.522189400])


def _speech_band() -> tuple[np.ndarray, np.ndarray]:
    from scipy.signal import butter  # deferred: start-up time

    return butter(2, [200.0, 3400.0], btype="bandpass", fs=AUDIO_SAMPLE_RATE)


def _envelope_lowpass() -> tuple[np.ndarray, np.ndarray]:
    from scipy.signal import butter  # deferred: start-up time

    return butter(2, 4.0, btype="lowpass", fs=AUDIO_SAMPLE_RATE)


class RoomNoise:
    """Stationary room noise of unit long-term RMS (module doc), block by block: the same
    ``seed`` gives the same samples however the stream is cut into blocks."""

    def __init__(self, seed: int = 0, babble_share: float = BABBLE_SHARE,
                 talkers: int = TALKERS) -> None:
        if not 0.0 <= babble_share <= 1.0:
            raise ValueError(f"babble_share must be in [0, 1], got {babble_share}")
        self.seed, self.babble_share, self.talkers = seed, babble_share, talkers
        self._band, self._env = _speech_band(), _envelope_lowpass()
        self._reset(seed)
        # calibrate each part to unit RMS on a stretch of its own (another seed), once
        calibration = RoomNoise.__new__(RoomNoise)
        calibration.talkers, calibration._band, calibration._env = talkers, self._band, self._env
        calibration._reset(seed + 7919)
        pink, babble = calibration._parts(10 * AUDIO_SAMPLE_RATE)
        self._pink_scale = 1.0 / max(float(np.sqrt(np.mean(pink ** 2))), 1e-12)
        self._babble_scale = 1.0 / max(float(np.sqrt(np.mean(babble ** 2))), 1e-12)

    def _reset(self, seed: int) -> None:
        from scipy.signal import lfilter_zi  # deferred: start-up time

        # one generator per part, so that the samples do not depend on the block sizes
        pink, *talkers = np.random.SeedSequence(seed).spawn(1 + 3 * self.talkers)
        self._pink_rng = np.random.default_rng(pink)
        self._rngs = [tuple(np.random.default_rng(s) for s in talkers[3 * t:3 * t + 3])
                      for t in range(self.talkers)]
        self._pink_zi = np.zeros(len(_PINK_A) - 1)
        self._band_zi = [lfilter_zi(*self._band) * 0.0 for _ in range(self.talkers)]
        self._env_zi = [lfilter_zi(*self._env) * 0.0 for _ in range(self.talkers)]
        self._spurt = [(bool(self._rngs[t][2].integers(2)), 0) for t in range(self.talkers)]

    def _parts(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        from scipy.signal import lfilter  # deferred: start-up time

        pink, self._pink_zi = lfilter(_PINK_B, _PINK_A, self._pink_rng.standard_normal(n),
                                      zi=self._pink_zi)
        babble = np.zeros(n)
        for t in range(self.talkers):
            voice_rng, envelope_rng, _ = self._rngs[t]
            voiced, self._band_zi[t] = lfilter(*self._band, voice_rng.standard_normal(n),
                                               zi=self._band_zi[t])
            envelope, self._env_zi[t] = lfilter(*self._env,
                                                np.abs(envelope_rng.standard_normal(n)),
                                                zi=self._env_zi[t])
            babble += voiced * np.maximum(envelope, 0.0) * self._gate(t, n)
        return pink, babble

    def _gate(self, talker: int, n: int) -> np.ndarray:
        """Talk spurts: on for ~2 s, off for ~1 s (exponential lengths), as 0/1 per sample."""
        gate = np.empty(n)
        on, left = self._spurt[talker]
        i = 0
        while i < n:
            if left <= 0:
                on = not on
                rng = self._rngs[talker][2]
                left = int(rng.exponential(2.0 if on else 1.0) * AUDIO_SAMPLE_RATE) + 1
            take = min(left, n - i)
            gate[i:i + take] = 1.0 if on else 0.0
            i, left = i + take, left - take
        self._spurt[talker] = (on, left)
        return gate

    def block(self, n: int) -> np.ndarray:
        """The next ``n`` samples (float64, unit long-term RMS)."""
        if n <= 0:
            return np.zeros(0)
        pink, babble = self._parts(n)
        return np.sqrt(1 - self.babble_share) * pink * self._pink_scale + \
            np.sqrt(self.babble_share) * babble * self._babble_scale


def noise_rms(snr_db: float) -> float:
    """The noise RMS (full scale 1) that puts speech at ``SPEECH_DBFS`` ``snr_db`` dB above it."""
    return 10 ** ((SPEECH_DBFS - snr_db) / 20)


def mix(speech: np.ndarray, snr_db: float | None, seed: int = 0, *, lead: float = 0.3,
        tail: float = 0.7) -> np.ndarray:
    """One utterance as the microphone hears it: ``lead`` seconds of room before it and
    ``tail`` after, noise scaled so that the SNR over the clip is exactly ``snr_db``
    (None: no noise, silence around the speech). Float32, 16 kHz."""
    before, after = int(lead * AUDIO_SAMPLE_RATE), int(tail * AUDIO_SAMPLE_RATE)
    clean = np.concatenate([np.zeros(before), speech.astype(np.float64), np.zeros(after)])
    if snr_db is None:
        return clean.astype(np.float32)
    noise = RoomNoise(seed).block(len(clean))
    level = speech_rms(speech) / 10 ** (snr_db / 20)
    noise *= level / max(float(np.sqrt(np.mean(noise ** 2))), 1e-12)
    return (clean + noise).astype(np.float32)


def snr_of(speech: np.ndarray, noise: np.ndarray) -> float:
    """The SNR in dB of ``speech`` (its active frames) over ``noise`` (all of it)."""
    n = float(np.sqrt(np.mean(noise.astype(np.float64) ** 2)))
    return 20 * np.log10(speech_rms(speech) / n) if n > 0 else float("inf")


class RoomMicrophone:
    """The microphone's stream (module doc): :meth:`read` gives the next samples, room noise
    at the level of ``snr_db`` plus whatever is being said; :meth:`say` queues a person's
    utterance after the one being said, :meth:`robot_says` plays the robot's own speech at
    once."""

    def __init__(self, snr_db: float | None = 20.0, seed: int = 0) -> None:
        self.snr_db = snr_db
        self._noise = RoomNoise(seed) if snr_db is not None else None
        self._level = noise_rms(snr_db) if snr_db is not None else 0.0
        self.position = 0
        """Samples read so far."""
        self._sources: list[tuple[int, np.ndarray]] = []
        self._people_until = 0
        self._robot_until = 0

    def say(self, speech: np.ndarray, gap: float = 0.3) -> tuple[int, int]:
        """Queue a person's utterance: it starts now, or ``gap`` seconds after the person
        speaking before ends, and :data:`AFTER_ROBOT_S` after the robot's own speech ends.
        Returns its first and end sample positions in the stream."""
        start = self.position
        if self._people_until > self.position:  # someone is still speaking
            start = self._people_until + int(gap * AUDIO_SAMPLE_RATE)
        if self._robot_until > self.position:  # the robot is speaking: let it finish
            start = max(start, self._robot_until + int(AFTER_ROBOT_S * AUDIO_SAMPLE_RATE))
        self._sources.append((start, speech.astype(np.float64)))
        self._people_until = start + len(speech)
        return start, self._people_until

    def robot_says(self, speech: np.ndarray,
                   gain_db: float = OWN_VOICE_GAIN_DB) -> tuple[int, int]:
        """The robot's own speech through its loudspeaker: from now on, or after what it is
        still saying (a loudspeaker says one sentence after another)."""
        start = max(self.position, self._robot_until)
        self._sources.append((start, speech.astype(np.float64) * 10 ** (gain_db / 20)))
        self._robot_until = start + len(speech)
        return start, self._robot_until

    @property
    def busy(self) -> bool:
        """True while something queued is still to be heard."""
        return any(start + len(s) > self.position for start, s in self._sources)

    def read(self, n: int) -> np.ndarray:
        """The next ``n`` samples (float32 in [-1, 1])."""
        out = self._noise.block(n) * self._level if self._noise is not None else np.zeros(n)
        begin, end = self.position, self.position + n
        kept = []
        for start, speech in self._sources:
            stop = start + len(speech)
            if stop <= begin:
                continue
            kept.append((start, speech))
            lo, hi = max(start, begin), min(stop, end)
            if lo < hi:
                out[lo - begin:hi - begin] += speech[lo - start:hi - start]
        self._sources = kept
        self.position = end
        return np.clip(out, -1.0, 1.0).astype(np.float32)

    def chunks(self, seconds: float, chunk: float = 0.05) -> Iterator[np.ndarray]:
        """``seconds`` of stream as chunks of ``chunk`` seconds (the last one may be short)."""
        total, size = int(seconds * AUDIO_SAMPLE_RATE), max(1, int(chunk * AUDIO_SAMPLE_RATE))
        while total > 0:
            take = min(size, total)
            total -= take
            yield self.read(take)
