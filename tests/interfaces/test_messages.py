"""Message invariants (checked however a message is made) and the names module."""
from __future__ import annotations

import pytest

from taig_interfaces_py import (
    ENDPOINTS,
    LATCHED,
    RELIABLE,
    ExecutorStatus,
    Frame,
    LibraryDescription,
    ParameterSpec,
    PrimitiveCall,
    PrimitiveDescription,
    PrimitiveResult,
    RunRequest,
    TextMatchResult,
    names,
    new_request_id,
)


def test_frame_incomplete_iff_missing_or_unexpected():
    Frame(frame="deliverobjfrom", parameters={"name": "Charlie"})
    Frame(frame="x", incomplete=True, missing=("room",))
    Frame(frame="x", incomplete=True, unexpected={"room": "pasta"})
    with pytest.raises(ValueError, match="incomplete frame must list"):
        Frame(frame="x", incomplete=True)
    with pytest.raises(ValueError, match="complete frame has no missing"):
        Frame(frame="x", missing=("room",))
    with pytest.raises(ValueError, match="complete frame has no missing"):
        Frame(frame="x", unexpected={"room": "pasta"})
    with pytest.raises(ValueError, match="frame must be non-empty"):
        Frame(frame=" ")
    with pytest.raises(ValueError, match="map strings to strings"):
        Frame(frame="x", parameters={"n": 3})


def test_run_request_needs_exactly_one_graph_source():
    with pytest.raises(ValueError, match="exactly one"):
        RunRequest(request_id="r")
    with pytest.raises(ValueError, match="exactly one"):
        RunRequest(request_id="r", graph="a", graph_text="nodes: []")
    with pytest.raises(ValueError, match="non-empty"):
        RunRequest(request_id="r", graph="  ")


def test_results_carry_errors_exactly_when_failed():
    with pytest.raises(ValueError, match="must carry an error"):
        PrimitiveResult(request_id="r", ok=False)
    with pytest.raises(ValueError, match="carries no error"):
        PrimitiveResult(request_id="r", ok=True, error="x")
    with pytest.raises(ValueError, match="must carry an error"):
        TextMatchResult(request_id="r", ok=False)
    with pytest.raises(ValueError, match="not a JSON value"):
        PrimitiveResult(request_id="r", ok=True, value=object())


def test_call_args_are_json_and_frozen():
    call = PrimitiveCall(request_id="r", pid="say", args=["a", 1], deadline=1.0)
    assert call.args == ("a", 1)
    with pytest.raises(ValueError, match="not a JSON value"):
        PrimitiveCall(request_id="r", pid="say", args=[{1, 2}], deadline=1.0)
    with pytest.raises(ValueError, match="pid must be non-empty"):
        PrimitiveCall(request_id="r", pid="", deadline=1.0)


def test_status_invariants():
    with pytest.raises(ValueError, match="needs a run_id"):
        ExecutorStatus(state="running", seq=1)
    with pytest.raises(ValueError, match="must carry last_error"):
        ExecutorStatus(state="idle", seq=1, last_outcome="failed")


def test_parameter_spec():
    spec = ParameterSpec(1, None)
    assert spec.accepts(1) and spec.accepts(50) and not spec.accepts(0)
    assert ParameterSpec(0, 2).accepts(2) and not ParameterSpec(0, 2).accepts(3)
    with pytest.raises(ValueError, match="max_args must be >= min_args"):
        ParameterSpec(2, 1)


def test_description_lookup_and_pattern_flags():
    desc = LibraryDescription(
        library="L", server="/s", instance_id="i",
        primitives=(PrimitiveDescription(pid="a", kind="action", name="A"),),
    )
    assert desc.get("a").name == "A" and desc.get("b") is None
    with pytest.raises(ValueError, match="has_match must be true"):
        PrimitiveDescription(pid="a", kind="action", name="A", match_pattern="x")


def test_request_ids_are_unique():
    ids = {new_request_id("p-") for _ in range(1000)}
    assert len(ids) == 1000 and all(i.startswith("p-") for i in ids)


def test_endpoints_are_relative_and_unique():
    seen = set()
    for ep in ENDPOINTS:
        assert not ep.name.startswith("/"), ep.name
        assert ep.name not in seen
        seen.add(ep.name)
        if ep.kind == "topic":
            assert ep.qos is not None
    described = names.LIBRARY_DESCRIPTION.qos
    assert described.durability == LATCHED.durability and described.depth == LATCHED.depth
    assert described.liveliness_lease > 0  # a killed server is noticed within the lease
    assert names.EXECUTOR_STATUS.qos.durability == "transient_local"
    assert names.EXECUTOR_EVENTS.qos is RELIABLE
    for burst in (names.EXECUTOR_RUN, names.EXECUTOR_RUN_ANSWER, names.DIALOGUE_UTTERANCE,
                  names.DIALOGUE_REPLY):
        assert burst.qos.reliability == "reliable" and burst.qos.depth >= 1000, burst
    assert names.LIBRARY_CALL.resolve("/pepper") == "/pepper/library/call"
    assert names.LIBRARY_CALL.resolve("pepper/") == "/pepper/library/call"
    assert names.LIBRARY_CALL.resolve("") == "/library/call"
    assert names.EXECUTOR_HALT.ros_type == "std_srvs/srv/Trigger"


def test_qos_presets_build_rclpy_profiles():
    from rclpy import qos
    profile = LATCHED.to_profile()
    assert profile.durability == qos.DurabilityPolicy.TRANSIENT_LOCAL
    assert profile.history == qos.HistoryPolicy.KEEP_LAST and profile.depth == 1
    profile = RELIABLE.to_profile()
    assert profile.reliability == qos.ReliabilityPolicy.RELIABLE
    assert profile.durability == qos.DurabilityPolicy.VOLATILE


def test_heard_round_trips_and_refuses_bad_confidence():
    from taig_interfaces_py import Heard, wire
    heard = Heard(text="go to the kitchen", confidence=0.42, grammar="gpsr", utterance_id="u1",
                  start=1.5, duration=2.0)
    assert wire.decode(wire.encode(heard), Heard) == heard
    for bad in (-0.1, 1.5, "high"):
        with pytest.raises(ValueError, match="confidence must be a number in"):
            Heard(text="yes", confidence=bad)
    with pytest.raises(ValueError, match="grammar must name"):
        Heard(text="yes", confidence=0.9, grammar=" ")
    assert names.AUDIO_IN.resolve("/tiago") == "/tiago/audio/in"
    assert names.SPEECH_HEARD.payload is Heard
