"""Keyframed gestures: interpolation, validation, and the talking gesture's shape."""
from __future__ import annotations

import pytest

from sim_robots.robots.gestures import (
    MAX_SPEECH_S,
    MIN_SPEECH_S,
    Gesture,
    GesturePlayer,
    speech_gesture,
)

REST = {"RShoulderPitch": 1.3, "LShoulderPitch": 1.3}


def test_poses_interpolate_between_keyframes_and_hold_at_the_ends():
    g = Gesture("nod", ((0.0, {"a": 0.0}), (1.0, {"a": 1.0}), (3.0, {"a": -1.0})))
    assert g.duration == 3.0
    assert g.pose_at(-1) == {"a": 0.0}
    assert g.pose_at(0.25) == {"a": 0.25}
    assert g.pose_at(2.0) == {"a": 0.0}
    assert g.pose_at(10) == {"a": -1.0}


@pytest.mark.parametrize("frames, message", [
    ((), "no keyframes"),
    (((1.0, {"a": 0}), (0.5, {"a": 1})), "must rise"),
    (((0.0, {"a": 0}), (1.0, {"b": 1})), "expected"),
])
def test_malformed_gestures_are_refused(frames, message):
    with pytest.raises(ValueError, match=message):
        Gesture("bad", frames)


def test_talking_raises_the_right_arm_and_ends_at_rest_lasting_about_the_sentence():
    short = speech_gesture("Hi.", REST)
    long = speech_gesture(" ".join(["word"] * 12), REST)
    endless = speech_gesture(" ".join(["word"] * 500), REST)
    assert short.duration == MIN_SPEECH_S and endless.duration == MAX_SPEECH_S
    assert MIN_SPEECH_S < long.duration < MAX_SPEECH_S
    for g in (short, long):
        start, end = g.keyframes[0][1], g.keyframes[-1][1]
        assert start == end and start["RShoulderPitch"] == 1.3 and start["RWristYaw"] == 0.0
        middle = g.pose_at(g.duration / 2)
        assert middle["RShoulderPitch"] < 0.8 < middle["LShoulderPitch"]
    wrist = {round(pose["RWristYaw"], 3) for _, pose in long.keyframes}
    assert len(wrist) >= 3  # the forearm beats both ways


def test_the_player_plays_one_gesture_to_its_end_then_idles():
    player = GesturePlayer()
    assert player.targets(0.0) is None
    g = speech_gesture("Hello there.", REST)
    player.play(g, now=10.0)
    assert player.playing and player.targets(10.0 + g.duration / 2)["RShoulderPitch"] < 0.8
    assert player.targets(10.0 + g.duration + 1)["RShoulderPitch"] == 1.3  # the rest pose, once
    assert not player.playing and player.targets(20.0) is None


def test_pointing_reaches_the_pose_holds_it_and_returns_to_rest():
    from sim_robots.robots.gestures import POINT_HOLD_S, POINT_REACH_S, point_gesture

    pose = {"RShoulderPitch": 0.3, "RElbowRoll": 0.5}
    g = point_gesture(pose, REST)
    assert g.pose_at(0) == {"RShoulderPitch": 1.3, "RElbowRoll": 0.0}
    assert g.pose_at(POINT_REACH_S) == pytest.approx(pose)
    assert g.pose_at(POINT_REACH_S + POINT_HOLD_S) == pytest.approx(pose)
    assert g.pose_at(g.duration) == g.pose_at(0)
