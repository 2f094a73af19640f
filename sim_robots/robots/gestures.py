"""Arm gestures as keyframed joint targets, played by a robot's simulation node.

The Pepper-like robot gestures while it talks, as a real Pepper's animated speech does: the
right arm comes up, the forearm beats once per word or so, and both arms go back to rest when the
sentence ends. It also points: :func:`point_gesture` moves the arm to a pointing pose (which the
simulation solves from an image point, :meth:`sim_robots.world.world.SimRobot.point_at_pixel`), holds
it, and returns to rest. A :class:`Gesture` is pure data (no simulator), so it can be checked on its own;
:class:`GesturePlayer` turns one into joint targets as time passes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

SECONDS_PER_WORD = 0.35
"""About how long Pepper takes to say one word (espeak-ng's default rate is ~175 words/min)."""
MIN_SPEECH_S, MAX_SPEECH_S = 1.2, 6.0

Pose = dict[str, float]


@dataclass(frozen=True)
class Gesture:
    """Joint targets at times (seconds from the start), linearly interpolated between keyframes.

    Every keyframe names the same joints; the last keyframe is where the gesture ends.
    """

    name: str
    keyframes: tuple[tuple[float, Pose], ...]

    def __post_init__(self) -> None:
        if not self.keyframes:
            raise ValueError(f"gesture {self.name!r} has no keyframes")
        times = [t for t, _ in self.keyframes]
        if times != sorted(times) or times[0] < 0:
            raise ValueError(f"gesture {self.name!r}: keyframe times must rise from 0, got {times}")
        joints = set(self.keyframes[0][1])
        for t, pose in self.keyframes:
            if set(pose) != joints:
                raise ValueError(f"gesture {self.name!r}: keyframe at {t} s names "
                                 f"{sorted(pose)}, expected {sorted(joints)}")

    @property
    def duration(self) -> float:
        """Seconds from the first keyframe to the last."""
        return self.keyframes[-1][0]

    def pose_at(self, t: float) -> Pose:
        """The joint targets ``t`` seconds into the gesture (held at the ends)."""
        frames = self.keyframes
        if t <= frames[0][0]:
            return dict(frames[0][1])
        for (t0, p0), (t1, p1) in zip(frames, frames[1:]):
            if t <= t1:
                w = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
                return {j: p0[j] + w * (p1[j] - p0[j]) for j in p0}
        return dict(frames[-1][1])


def speech_gesture(text: str, rest: Pose) -> Gesture:
    """The Pepper-like robot's talking gesture for ``text``, starting and ending at ``rest``.

    ``rest`` gives the arm joints' resting positions (missing joints rest at 0). The gesture
    lasts about as long as the sentence takes to say (``SECONDS_PER_WORD`` a word, within
    ``MIN_SPEECH_S`` .. ``MAX_SPEECH_S``).
    """
    words = max(1, len(text.split()))
    duration = min(MAX_SPEECH_S, max(MIN_SPEECH_S, words * SECONDS_PER_WORD))
    joints = ("RShoulderPitch", "RElbowRoll", "RWristYaw", "LShoulderPitch")
    base = {j: float(rest.get(j, 0.0)) for j in joints}
    raised = dict(base, RShoulderPitch=0.45, RElbowRoll=0.9, LShoulderPitch=1.0)
    frames: list[tuple[float, Pose]] = [(0.0, base), (0.4, dict(raised))]
    beats = max(1, int((duration - 0.8) / 0.4))
    for i in range(beats):
        swing = 0.45 * (1 if i % 2 == 0 else -1)
        frames.append((0.4 + (i + 1) * (duration - 0.8) / beats,
                       dict(raised, RWristYaw=base["RWristYaw"] + swing,
                            RElbowRoll=raised["RElbowRoll"] - 0.25 * math.fabs(swing))))
    frames.append((duration, base))
    return Gesture("talk", tuple(frames))


POINT_REACH_S, POINT_HOLD_S = 0.6, 2.0


def point_gesture(pose: Pose, rest: Pose) -> Gesture:
    """Move the joints of ``pose`` there from ``rest`` (missing joints rest at 0), hold, return."""
    base = {j: float(rest.get(j, 0.0)) for j in pose}
    target = {j: float(v) for j, v in pose.items()}
    reach, hold = POINT_REACH_S, POINT_REACH_S + POINT_HOLD_S
    return Gesture("point", ((0.0, base), (reach, target), (hold, dict(target)),
                             (hold + POINT_REACH_S, dict(base))))


class GesturePlayer:
    """Plays one gesture at a time on a clock the caller passes in (a new one replaces it)."""

    def __init__(self) -> None:
        self._gesture: Gesture | None = None
        self._start = 0.0

    @property
    def playing(self) -> bool:
        """Whether a gesture is under way."""
        return self._gesture is not None

    def play(self, gesture: Gesture, now: float) -> None:
        """Start ``gesture`` at time ``now`` (seconds)."""
        self._gesture, self._start = gesture, now

    def targets(self, now: float) -> Pose | None:
        """The joint targets at ``now``; the final pose once, then None when idle."""
        if self._gesture is None:
            return None
        gesture, elapsed = self._gesture, now - self._start
        if elapsed >= gesture.duration:
            self._gesture = None
        return gesture.pose_at(elapsed)
