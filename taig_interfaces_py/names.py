"""Every topic and service of the TAIG nodes, with its ROS type, payload and QoS preset.

Names are relative, so a node's namespace applies: a primitive server started in ``/pepper``
serves ``/pepper/library/call``. The QoS presets are plain data here (this package does not need
ROS to import); :meth:`QosPreset.to_profile` builds the ``rclpy`` profile when rclpy is present.

QoS choices:

* descriptions are **latched** (reliable, transient-local, keep-last 1): a late joiner gets the
  current value at once;
* the executor status is latched with a short history (keep-last 20): a late joiner still gets
  the current status at once, and a reader that is slow for a moment does not lose the status
  that ends its run under the ones that follow it;
* requests, results, events and dialogue are **reliable** and volatile, keep-last with a deep
  queue. Publisher and subscriber use the same keep-last preset on purpose — a KEEP_ALL
  publisher matched to a KEEP_LAST subscriber can jam under load.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from .messages import (
    ExecutionEvent,
    ExecutorStatus,
    Frame,
    LibraryDescription,
    Message,
    PrimitiveCall,
    PrimitiveResult,
    RunRequest,
    TextMatchRequest,
    TextMatchResult,
)


@dataclass(frozen=True)
class QosPreset:
    """A QoS profile as data: reliability, durability and keep-last depth."""

    name: str
    reliability: Literal["reliable", "best_effort"]
    durability: Literal["volatile", "transient_local"]
    depth: int

    def to_profile(self) -> Any:
        """The equivalent ``rclpy.qos.QoSProfile`` (imports rclpy)."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=self.depth,
            reliability=(ReliabilityPolicy.RELIABLE if self.reliability == "reliable"
                         else ReliabilityPolicy.BEST_EFFORT),
            durability=(DurabilityPolicy.TRANSIENT_LOCAL if self.durability == "transient_local"
                        else DurabilityPolicy.VOLATILE),
        )


LATCHED = QosPreset("latched", "reliable", "transient_local", 1)
"""Current-value topics: a late subscriber receives the last message."""
LATCHED_HISTORY = QosPreset("latched_history", "reliable", "transient_local", 20)
"""Current-value topics whose every change matters: the newest of the last 20 is current."""
RELIABLE = QosPreset("reliable", "reliable", "volatile", 100)
"""Requests, answers, events and dialogue: nothing dropped while the queue has room."""


@dataclass(frozen=True)
class Endpoint:
    """A topic or service: relative ``name``, ROS ``ros_type``, JSON ``payload`` type, QoS."""

    name: str
    kind: Literal["topic", "service"]
    ros_type: str
    qos: QosPreset | None
    payload: type[Message] | None
    description: str

    def resolve(self, namespace: str) -> str:
        """The absolute name under ``namespace`` (``/pepper`` + ``library/call``)."""
        ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
        return f"{ns}/{self.name}"


STRING = "std_msgs/msg/String"

# --- primitive server (one per robot, in the robot's namespace) ---------------------------------
LIBRARY_DESCRIPTION = Endpoint(
    "library/description", "topic", STRING, LATCHED, LibraryDescription,
    "the served library's primitives (latched; republished when the server starts)")
LIBRARY_CALL = Endpoint(
    "library/call", "topic", STRING, RELIABLE, PrimitiveCall,
    "primitive calls to the server")
LIBRARY_RESULT = Endpoint(
    "library/result", "topic", STRING, RELIABLE, PrimitiveResult,
    "results of primitive calls, matched to calls by request_id")
LIBRARY_MATCH = Endpoint(
    "library/match", "topic", STRING, RELIABLE, TextMatchRequest,
    "text-matching requests (match / parse_args / describe) for function-based primitives")
LIBRARY_MATCH_RESULT = Endpoint(
    "library/match_result", "topic", STRING, RELIABLE, TextMatchResult,
    "answers to text-matching requests, matched by request_id")

# --- executor ----------------------------------------------------------------------------------
EXECUTOR_RUN = Endpoint(
    "executor/run", "topic", STRING, RELIABLE, RunRequest,
    "run a graph: a plain graph name, or a run_request envelope")
EXECUTOR_HALT = Endpoint(
    "executor/halt", "service", "std_srvs/srv/Trigger", None, None,
    "halt the running graph (stops before its next node)")
EXECUTOR_STATUS = Endpoint(
    "executor/status", "topic", STRING, LATCHED_HISTORY, ExecutorStatus,
    "executor state, current graph and node, last outcome (latched, last 20)")
EXECUTOR_EVENTS = Endpoint(
    "executor/events", "topic", STRING, RELIABLE, ExecutionEvent,
    "one execution event per step")

# --- dialogue (plain text, not envelopes) --------------------------------------------------------
DIALOGUE_UTTERANCE = Endpoint(
    "dialogue/utterance", "topic", STRING, RELIABLE, None,
    "what a person (or a speech front end) said, as plain text")
DIALOGUE_REPLY = Endpoint(
    "dialogue/reply", "topic", STRING, RELIABLE, None,
    "what the interactive manager answers, as plain text")

# --- speech understanding (GPSR, thesis section 4.2.2) -------------------------------------------
SPEECH_TEXT = Endpoint(
    "speech/text", "topic", STRING, RELIABLE, None,
    "heard sentences, as plain text (the frame parser's input)")
SPEECH_FRAMESET = Endpoint(
    "speech/frameset", "topic", STRING, LATCHED, None,
    "the frameset the frame parser matches, as plain text (gpsr, yesno, names, questions; "
    "latched)")
SPEECH_FRAME = Endpoint(
    "speech/frame", "topic", STRING, RELIABLE, Frame,
    "parsed spoken commands (GPSR frames; frame null when the text matched nothing)")

ENDPOINTS: tuple[Endpoint, ...] = (
    LIBRARY_DESCRIPTION, LIBRARY_CALL, LIBRARY_RESULT, LIBRARY_MATCH, LIBRARY_MATCH_RESULT,
    EXECUTOR_RUN, EXECUTOR_HALT, EXECUTOR_STATUS, EXECUTOR_EVENTS,
    DIALOGUE_UTTERANCE, DIALOGUE_REPLY, SPEECH_TEXT, SPEECH_FRAMESET, SPEECH_FRAME,
)
"""Every endpoint, for documentation and checks."""
