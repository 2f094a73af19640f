"""The voice path in the inspector and the recording (issue 22, item 5): the transcript shows
what the recogniser heard with its confidence, and a run's MCAP file holds each utterance's
audio beside its Heard."""
from __future__ import annotations

import time

import pytest

from taig_interfaces_py import ExecutionEvent, ExecutorStatus, Heard, encode, names
from taig_ros.tools.inspector.state import InspectorState, Item


def test_the_transcript_shows_what_was_heard_with_its_confidence():
    state = InspectorState("/ns", "/ns")
    update = state.apply(Item("heard", Heard(text="bring me the apple", confidence=0.8312,
                                             grammar="gpsr", utterance_id="u3"), 5.0))
    line = update["line"]
    assert update["type"] == "dialogue"
    assert line == {"who": "heard", "text": "bring me the apple", "stamp": 5.0,
                    "confidence": 0.831, "grammar": "gpsr", "confirmed": False,
                    "open_vocabulary": False}
    assert state.snapshot()["transcript"][-1] == line


def test_the_page_writes_the_confidence_after_the_heard_text():
    from pathlib import Path

    static = Path(__file__).resolve().parents[2] / "taig_ros" / "tools" / "inspector" / "static"
    script = (static / "app.js").read_text(encoding="utf-8")
    assert "line.confidence.toFixed(2)" in script and "note.textContent" in script
    assert "li.heard::before" in (static / "style.css").read_text(encoding="utf-8")


def _cdr(message):
    from rclpy.serialization import serialize_message

    return serialize_message(message)


def test_a_run_file_holds_each_utterance_with_its_audio(tmp_path, ros_context):
    pytest.importorskip("mcap")
    from rclpy.node import Node
    from std_msgs.msg import MultiArrayDimension, String, UInt8MultiArray

    from taig_ros.nodes.recorder import AUDIO, HEARD_AUDIO, MICROPHONE_UTTERANCE, RunRecorder
    from taig_ros.tools.recording.utterances import heard_utterances, write_wavs

    node = Node("heard_recorder", context=ros_context)
    recorder = RunRecorder(node, tmp_path, executor_ns="/ex", robot_ns="/robot", linger=0.05)
    try:
        now = time.time() + 1
        status = "/ex/" + names.EXECUTOR_STATUS.name

        def record_status(**kw):
            recorder.record(status, names.STRING, _cdr(String(data=encode(ExecutorStatus(
                stamp=now, **kw)))))

        record_status(state="running", run_id="r1", graph="g", seq=1)
        audio = bytes(range(256)) * 25  # 3200 samples: 0.2 s
        heard = Heard(text="yes", confidence=0.9, grammar="yesno", utterance_id="u1",
                      start=1.0, duration=0.2)
        label = UInt8MultiArray(data=audio)
        label.layout.dim.append(MultiArrayDimension(label="u1", size=len(audio), stride=1))
        recorder.record("/robot/" + HEARD_AUDIO, AUDIO, _cdr(label))
        recorder.record("/robot/" + names.SPEECH_HEARD.name, names.STRING,
                        _cdr(String(data=encode(heard))))
        room = UInt8MultiArray(data=bytes(640))
        room.layout.dim.append(MultiArrayDimension(label='{"text": "no"}', size=320, stride=2))
        recorder.record("/robot/" + MICROPHONE_UTTERANCE, AUDIO, _cdr(room))
        recorder.record("/robot/" + names.SPEECH_HEARD.name, names.STRING,
                        _cdr(String(data=encode(Heard(text="", confidence=0.0,
                                                      utterance_id="u2")))))
        recorder.record("/robot/" + names.SPEECH_HEARD.name, names.STRING,
                        _cdr(String(data=encode(Heard(text="x", confidence=0.1,
                                                      utterance_id="u3")))))
        recorder.record("/ex/" + names.EXECUTOR_EVENTS.name, names.STRING, _cdr(String(
            data=encode(ExecutionEvent(run_id="r1", seq=1, kind="graph_finished", graph="g",
                                       depth=0, stamp=now)))))
        record_status(state="idle", last_run_id="r1", last_graph="g", last_outcome="completed",
                      seq=2)
        path = recorder.wait_for_file("r1", 20.0)
        assert path is not None and path.is_file()
        found = heard_utterances(path)
        assert [u.heard for u in found][0] == heard
        assert found[0].audio == audio and found[0].seconds == pytest.approx(0.2)
        assert found[0].source == "recogniser"
        # no audio of the recogniser's own: the room microphone's cut that came before it
        assert (found[1].heard.utterance_id, found[1].source) == ("u2", "microphone")
        assert found[1].audio == bytes(640) and found[1].said == '{"text": "no"}'
        assert (found[2].audio, found[2].source) == (b"", "")  # each cut goes to one Heard
        wavs = write_wavs(path, tmp_path / "wav")
        assert [w.name for w in wavs] == ["001_u1.wav", "002_u2.wav"]
        # the replayed page shows the heard lines too
        from taig_ros.tools.inspector.replay_server import read_items

        _times, items, _ns = read_items(path)
        assert [i.payload.text for i in items if i.kind == "heard"] == ["yes", "", "x"]
    finally:
        recorder.close()
        node.destroy_node()
