"""Wire encoding of every message: round trips, and strict rejection with reasons."""
from __future__ import annotations

import json
import re

import pytest

from taig_interfaces_py import (
    MESSAGE_TYPES,
    WIRE_VERSION,
    DetectedObject,
    DetectedPerson,
    Detections,
    EventBatch,
    ExecutionEvent,
    ExecutorStatus,
    Frame,
    Heard,
    HouseObject,
    HousePerson,
    HouseTruth,
    LibraryDescription,
    MemorySnapshot,
    ParameterSpec,
    PrimitiveCall,
    PrimitiveDescription,
    PrimitiveResult,
    RunAnswer,
    RunRequest,
    TextMatchRequest,
    TextMatchResult,
    WireError,
    deadline_in,
    decode,
    encode,
    new_request_id,
    peek_type,
)


def _samples():
    rid = new_request_id("t-")
    return [
        LibraryDescription(
            library="PepperLibrary",
            server="/pepper/primitive_server",
            instance_id="abc123",
            run_ig_name="run_ig",
            memory="PepperMemory",
            primitives=(
                PrimitiveDescription(
                    pid="rotate", kind="action", name="Rotate", description="Rotate in place.",
                    parameters=ParameterSpec(2, 2, ("direction", "radians")),
                    match_pattern=r"rotate (right|left) [0-9.]+ radians?", match_flags=re.I,
                    argparse_pattern=r"rotate (right|left) ([0-9.]+) radians?",
                    argparse_flags=re.I, parsed_description="rotate %s radians %s",
                    has_match=True, has_argparse=True, has_parsed_description=True,
                ),
                PrimitiveDescription(pid="person_found", kind="condition", name="Person found",
                                     has_match=True),
                PrimitiveDescription(pid="run_ig", kind="action", name="Run Graph",
                                     parameters=ParameterSpec(0, 1), runs_graph=True),
            ),
        ),
        PrimitiveCall(request_id=rid, pid="say", args=("hello", 3, 1.5, None, True),
                      deadline=deadline_in(2.0)),
        PrimitiveCall(request_id=rid, pid="", op="get_queued_ig", deadline=deadline_in(1.0)),
        PrimitiveResult(request_id=rid, ok=True, value={"x": [1, 2.5, "y"]}, pid="say",
                        server_instance="abc", duration=0.001),
        PrimitiveResult(request_id=rid, ok=False, error="ZeroDivisionError: division by zero"),
        TextMatchRequest(request_id=rid, op="match", pid="rotate", text="rotate left 1 radian",
                         deadline=deadline_in(1.0)),
        TextMatchRequest(request_id=rid, op="describe", pid="rotate", args=("left", "1"),
                         deadline=deadline_in(1.0)),
        TextMatchResult(request_id=rid, ok=True, matched=True),
        TextMatchResult(request_id=rid, ok=True, args=("left", "1")),
        TextMatchResult(request_id=rid, ok=False, error="no such primitive"),
        RunRequest(request_id=rid, graph="spin_search", source="/interactive_manager"),
        RunRequest(request_id=rid, graph_text="name: x\nnodes: []\n"),
        RunAnswer(request_id=rid, accepted=False, graph="spin_search",
                  reason="busy: graph 'x' is running (halt it first)"),
        ExecutionEvent(run_id=rid, seq=3, kind="node_finished", graph="g", depth=1,
                       node_index=4, node_type="WHILE", pid="counter_less", args=(3,),
                       result=True, message="", robot="/pepper"),
        EventBatch([ExecutionEvent(run_id=rid, seq=4, kind="node_started", graph="g"),
                    ExecutionEvent(run_id=rid, seq=5, kind="node_finished", graph="g")]),
        ExecutorStatus(state="idle", seq=0),
        ExecutorStatus(state="running", seq=7, robot="/pepper", library="PepperLibrary",
                       graph="g", run_id=rid, node_index=2, pid="say",
                       last_run_id="old", last_graph="h", last_outcome="failed",
                       last_error="boom", last_steps=12),
        Frame(frame="findobjcatextreme", raw="find the largest apple in the bedroom",
              parameters={"obj_property": "largest", "object": "apple", "room": "bedroom"}),
        Frame(frame="findobjcatextreme", raw="find the largest apple in the bed",
              parameters={"obj_property": "largest", "object": "apple"}, incomplete=True,
              unexpected={"room": "bed"}),
        Heard(text="go to the kitchen", confidence=0.62, grammar="gpsr", utterance_id="u3",
              start=4.25, duration=1.5),
        MemorySnapshot(server="/pepper/primitive_server", memory="PepperMemory", seq=2,
                       values={"counter": 3, "image": "ndarray float32 (480, 640, 3)"},
                       truncated=True),
        Detections(stamp=1.5, pose=(0.0, 1.0, 3.1),
                   objects=(DetectedObject("coke", "drinks", (1, 2, 0.8), (0.1, 0.1, 0.2), 0.3),),
                   people=(DetectedPerson("alex", "female", "sitting", None, "red", (2, 2, 1)),)),
        HouseTruth(seq=1, stamp=2.0, robot_pose=(0, 0, 0), robot_room=None, start_room="hall",
                   rooms={"sofa": "living room"},
                   objects=(HouseObject("coke", "drinks", "sofa", "living room", (1, 1, 0.5),
                                        (0.1, 0.1, 0.2), 0.3),),
                   people=(HousePerson("Alex", "sofa", "living room", (1, 1, 0), "female",
                                       "sitting", None, "red"),)),
    ]


@pytest.mark.parametrize("message", _samples(), ids=lambda m: type(m).__name__)
def test_round_trip_is_identity(message):
    text = encode(message)
    envelope = json.loads(text)
    assert envelope["taig"] == WIRE_VERSION
    assert envelope["type"] == message.TYPE
    assert decode(text) == message
    assert decode(text, type(message)) == message
    assert peek_type(text) == message.TYPE


def test_every_message_type_has_a_sample():
    assert {type(m) for m in _samples()} == set(MESSAGE_TYPES)


def test_type_names_are_unique():
    names = [cls.TYPE for cls in MESSAGE_TYPES]
    assert len(names) == len(set(names))


GOOD_CALL = json.loads(encode(PrimitiveCall(request_id="r1", pid="say", args=("hi",),
                                            deadline=1e9 + 1)))


def _with(**changes):
    data = json.loads(json.dumps(GOOD_CALL))
    for key, value in changes.items():
        if key.startswith("body_"):
            name = key[5:]
            if value is KeyError:
                del data["body"][name]
            else:
                data["body"][name] = value
        elif value is KeyError:
            del data[key]
        else:
            data[key] = value
    return json.dumps(data)


@pytest.mark.parametrize(
    "text, reason",
    [
        ("", "empty message"),
        ("   ", "empty message"),
        ("say hello", "not JSON"),
        ("{\"taig\": 1, ", "not JSON"),
        ("[1, 2]", "not an envelope"),
        ("{\"taig\": 1, \"type\": \"primitive_call\"}", "missing body"),
        (_with(extra=1), "unknown extra"),
        (_with(taig=2), "unsupported wire version 2"),
        (_with(taig="1"), "version must be an integer"),
        (_with(taig=True), "version must be an integer"),
        (_with(type="launch_missiles"), "unknown message type 'launch_missiles'"),
        (_with(type=7), "unknown message type 7"),
        (_with(body=[]), "must be an object"),
        (_with(body_request_id=KeyError), "request_id: is required"),
        (_with(body_pid=5), "pid: must be a string, got integer"),
        (_with(body_deadline="soon"), "deadline: must be a number, got string"),
        (_with(body_deadline=True), "deadline: must be a number, got boolean"),
        (_with(body_deadline=-1), "deadline must be a positive"),
        (_with(body_args="hi"), "args: must be an array"),
        (_with(body_op="format_disk"), "op: must be one of"),
        (_with(body_color="red"), "unknown field(s) color"),
        (_with(body_request_id="has spaces!"), "request_id must be"),
        ("{\"taig\": 1, \"type\": \"primitive_call\", \"body\": {\"x\": NaN}}", "NaN is not valid"),
        ("[" * 100000 + "]" * 100000, "not JSON"),
    ],
)
def test_garbage_is_rejected_with_a_reason(text, reason):
    with pytest.raises(WireError) as info:
        decode(text)
    assert reason in info.value.reason


def test_bytes_and_non_text_inputs():
    call = _samples()[1]
    assert decode(encode(call).encode("utf-8")) == call
    with pytest.raises(WireError, match="not UTF-8"):
        decode(b"\xff\xfe\x00")
    with pytest.raises(WireError, match="expected text"):
        decode(42)
    with pytest.raises(WireError, match="exceeds"):
        decode("x" * (5 * 1024 * 1024))


def test_expected_type_is_enforced():
    text = encode(RunRequest(request_id="r", graph="g"))
    with pytest.raises(WireError, match="unexpected message type 'run_request'"):
        decode(text, PrimitiveCall)
    assert decode(text, (PrimitiveCall, RunRequest)).graph == "g"


def test_nested_fields_are_checked_with_their_path():
    lib = json.loads(encode(_samples()[0]))
    lib["body"]["primitives"][0]["parameters"]["min_args"] = "two"
    with pytest.raises(WireError, match=r"primitives\[0\]\.parameters\.min_args: must be an integer"):
        decode(json.dumps(lib))
    lib = json.loads(encode(_samples()[0]))
    lib["body"]["primitives"][1]["kind"] = "reflex"
    with pytest.raises(WireError, match=r"primitives\[1\]\.kind: must be one of"):
        decode(json.dumps(lib))
    lib = json.loads(encode(_samples()[0]))
    lib["body"]["primitives"][0]["match_pattern"] = "rotate ("
    with pytest.raises(WireError, match="not a valid regex"):
        decode(json.dumps(lib))
    lib = json.loads(encode(_samples()[0]))
    lib["body"]["primitives"][1]["pid"] = "rotate"
    with pytest.raises(WireError, match="duplicate primitive id 'rotate'"):
        decode(json.dumps(lib))


def test_json_values_are_bounded_in_depth():
    value = []
    for _ in range(40):
        value = [value]
    body = json.loads(encode(PrimitiveResult(request_id="r", ok=True)))
    body["body"]["value"] = value
    with pytest.raises(WireError, match="nested deeper"):
        decode(json.dumps(body))


def test_ints_are_accepted_as_floats_but_not_the_reverse():
    data = json.loads(encode(ExecutorStatus(state="idle", seq=1)))
    data["body"]["stamp"] = 5
    assert decode(json.dumps(data)).stamp == 5.0
    data["body"]["seq"] = 1.5
    with pytest.raises(WireError, match="seq: must be an integer, got number"):
        decode(json.dumps(data))


def test_defaults_may_be_omitted():
    text = json.dumps({"taig": 1, "type": "executor_status", "body": {"state": "idle", "seq": 0}})
    status = decode(text)
    assert status.state == "idle" and status.last_outcome is None


def test_encode_rejects_non_messages():
    with pytest.raises(TypeError):
        encode(ParameterSpec())  # nested schema, not a top-level message
