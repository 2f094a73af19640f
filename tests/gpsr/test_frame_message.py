"""The wire Frame of taig_interfaces_py: null frames, the key set and the answer rule."""
from __future__ import annotations

import pytest

from taig_interfaces_py import Frame, WireError, decode, encode


def test_null_frame_round_trips():
    frame = Frame(frame=None, raw="hello there")
    assert decode(encode(frame), Frame) == frame
    assert '"frame":null' in encode(frame)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"frame": None, "parameters": {"object": "apple"}}, "a null frame has no parameters"),
    ({"frame": None, "incomplete": True, "missing": ("object",)}, "a null frame has no"),
    ({"frame": "retrieveobj", "parameters": {"colour": "red"}}, "unknown parameter names"),
    ({"frame": "retrieveobj", "incomplete": True, "missing": ("size",)}, "unknown parameter"),
    ({"frame": "retrieveobj", "parameters": {"answer": "x"}}, "unknown parameter names"),
    ({"frame": "retrieveobj", "parameters": {"object": "a"}, "incomplete": True,
      "unexpected": {"object": "b"}}, "cannot be both"),
    ({"frame": "retrieveobj", "incomplete": True, "missing": ("object", "object")}, "twice"),
])
def test_frame_rules(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Frame(**kwargs)


def test_answer_is_for_the_question_frame_only():
    Frame(frame="question", parameters={"question": "Why?", "answer": "Because."})
    text = encode(Frame(frame="question", parameters={"question": "Why?", "answer": "B."}))
    with pytest.raises(WireError, match="unknown parameter names"):
        decode(text.replace('"question","raw"', '"name","raw"'), Frame)
