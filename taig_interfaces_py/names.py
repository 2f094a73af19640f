"""Every topic and service of the TAIG nodes, with its ROS type, payload and QoS preset.

Names are relative, so a node's namespace applies: a primitive server started in ``/pepper``
serves ``/pepper/library/call``. The QoS presets are plain data here (this package does not need
ROS to import); :meth:`QosPreset.to_profile` builds the ``rclpy`` profile when rclpy is present.

QoS choices:

* descriptions are **latched** (reliable, transient-local, keep-last 1): a late joiner gets the
  current value at once; their writer asserts its liveliness (automatic, 2 s lease), so a client
  learns within the lease that a server was killed instead of waiting for DDS to forget it;
* the executor status is latched with a short history (keep-last 20): a late joiner still gets
  the current status at once, and a reader that is slow for a moment does not lose the status
  that ends its run under the ones that follow it;
* requests, results, events and dialogue are **reliable** and volatile, keep-last with a deep
  queue; run requests, their answers and the dialogue keep 1,000, so a burst of 1,000 is held
  (each run request is answered, accepted or refused, on ``executor/run_answer``). Publisher and subscriber use the same keep-last preset on purpose — a KEEP_ALL
  publisher matched to a KEEP_LAST subscriber can jam under load.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from .messages import (
    EventBatch,
    ExecutionEvent,
    ExecutorStatus,
    Frame,
    Heard,
    LibraryDescription,
    MemorySnapshot,
    Message,
    PrimitiveCall,
    PrimitiveResult,
    RunAnswer,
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
    liveliness_lease: float = 0.0
    """Seconds within which a writer asserts it is alive (automatic liveliness); 0 for none."""

    def to_profile(self) -> Any:
        """The equivalent ``rclpy.qos.QoSProfile`` (imports rclpy)."""
        from rclpy.duration import Duration
        from rclpy.qos import (
            DurabilityPolicy,
            HistoryPolicy,
            LivelinessPolicy,
            QoSProfile,
            ReliabilityPolicy,
        )

        extra: dict[str, Any] = {}
        if self.liveliness_lease > 0:
            extra = {"liveliness": LivelinessPolicy.AUTOMATIC,
                     "liveliness_lease_duration": Duration(seconds=self.liveliness_lease)}
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=self.depth,
            reliability=(ReliabilityPolicy.RELIABLE if self.reliability == "reliable"
                         else ReliabilityPolicy.BEST_EFFORT),
            durability=(DurabilityPolicy.TRANSIENT_LOCAL if self.durability == "transient_local"
                        else DurabilityPolicy.VOLATILE),
            **extra,
        )


LATCHED = QosPreset("latched", "reliable", "transient_local", 1)
"""Current-value topics: a late subscriber receives the last message."""
LATCHED_HISTORY = QosPreset("latched_history", "reliable", "transient_local", 20)
"""Current-value topics whose every change matters: the newest of the last 20 is current."""
RELIABLE = QosPreset("reliable", "reliable", "volatile", 100)
"""Requests, answers, events and dialogue: nothing dropped while the queue has room."""
BURST = QosPreset("burst", "reliable", "volatile", 1000)
"""Run requests, their answers and dialogue: a burst of 1,000 is held, in order."""
DESCRIBED = QosPreset("described", "reliable", "transient_local", 1, liveliness_lease=2.0)
"""Library descriptions: latched, and the writer's liveliness is watched (2 s lease)."""


@dataclass(frozen=True)
class Endpoint:
    """A topic or service: relative ``name``, ROS ``ros_type``, JSON ``payload`` type, QoS."""

    name: str
    kind: Literal["topic", "service"]
    ros_type: str
    qos: QosPreset | None
    payload: type[Message] | tuple[type[Message], ...] | None
    """The message type(s) the topic carries (decode with it; several: read with ``unbatch``)."""
    description: str

    def resolve(self, namespace: str) -> str:
        """The absolute name under ``namespace`` (``/pepper`` + ``library/call``); an absolute
        name (``/clock``) is itself."""
        if self.name.startswith("/"):
            return self.name
        ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
        return f"{ns}/{self.name}"


STRING = "std_msgs/msg/String"

# --- primitive server (one per robot, in the robot's namespace) ---------------------------------
LIBRARY_DESCRIPTION = Endpoint(
    "library/description", "topic", STRING, DESCRIBED, LibraryDescription,
    "the served library's primitives (latched, liveliness-watched; republished when the server "
    "starts)")
LIBRARY_CALL = Endpoint(
    "library/call", "topic", STRING, RELIABLE, PrimitiveCall,
    "primitive calls to the server, and cancels of running calls (op 'cancel')")
LIBRARY_RESULT = Endpoint(
    "library/result", "topic", STRING, RELIABLE, PrimitiveResult,
    "results of primitive calls, matched to calls by request_id; a call with reply_to is "
    "answered on the caller's own library/result/<reply_to> (reply_topic)")
LIBRARY_MATCH = Endpoint(
    "library/match", "topic", STRING, RELIABLE, TextMatchRequest,
    "text-matching requests (match / parse_args / describe) for function-based primitives")
LIBRARY_MATCH_RESULT = Endpoint(
    "library/match_result", "topic", STRING, RELIABLE, TextMatchResult,
    "answers to text-matching requests, matched by request_id; per caller as library/result")


def reply_topic(endpoint: Endpoint, namespace: str, reply_to: str) -> str:
    """A caller's own answer topic: ``endpoint`` (``library/result`` or ``library/match_result``)
    under the server's ``namespace``, then the caller's name ``reply_to`` (a request's field):
    ``/pepper`` + ``library/result`` + ``fleet/executor`` is ``/pepper/library/result/fleet/executor``.
    Only the caller subscribes to it, so it wakes for its own answers only."""
    return f"{endpoint.resolve(namespace)}/{reply_to}"

MEMORY_SNAPSHOT = Endpoint(
    "memory/snapshot", "topic", STRING, LATCHED, MemorySnapshot,
    "a summary of the served memory's public attributes (latched; throttled, sent while "
    "someone listens and the memory changed)")

# --- executor ----------------------------------------------------------------------------------
EXECUTOR_RUN = Endpoint(
    "executor/run", "topic", STRING, BURST, RunRequest,
    "run a graph: a plain graph name, or a run_request envelope")
EXECUTOR_RUN_ANSWER = Endpoint(
    "executor/run_answer", "topic", STRING, BURST, RunAnswer,
    "one answer per run request, accepted or refused with its reason, by request_id")
EXECUTOR_HALT = Endpoint(
    "executor/halt", "service", "std_srvs/srv/Trigger", None, None,
    "halt the whole run: the running primitive's cancel token fires (on its server too)")
EXECUTOR_HALT_SUBTASK = Endpoint(
    "executor/halt_subtask", "service", "std_srvs/srv/Trigger", None, None,
    "halt only the innermost running nested graph (run_ig); its parent goes on (thesis 4.2.3)")
EXECUTOR_STATUS = Endpoint(
    "executor/status", "topic", STRING, LATCHED_HISTORY, ExecutorStatus,
    "executor state, current graph and node, last outcome (latched, last 20)")
EXECUTOR_EVENTS = Endpoint(
    "executor/events", "topic", STRING, RELIABLE, (ExecutionEvent, EventBatch),
    "one execution event per step; events that queued up are sent as one event batch "
    "(read both with unbatch)")

# --- dialogue (plain text, not envelopes) --------------------------------------------------------
DIALOGUE_UTTERANCE = Endpoint(
    "dialogue/utterance", "topic", STRING, BURST, None,
    "what a person (or a speech front end) said, as plain text")
DIALOGUE_REPLY = Endpoint(
    "dialogue/reply", "topic", STRING, BURST, None,
    "what the interactive manager answers, as plain text")

DIALOGUE_TEACHING = Endpoint(
    "dialogue/teaching", "topic", STRING, LATCHED, None,
    "the graph the interactive manager is being taught, as graph YAML, as it grows (latched; "
    "empty text when it is not teaching)")

# --- speech understanding (GPSR, thesis section 4.2.2) -------------------------------------------
SPEECH_TEXT = Endpoint(
    "speech/text", "topic", STRING, BURST, None,
    "heard sentences, as plain text (the frame parser's input)")
SPEECH_FRAMESET = Endpoint(
    "speech/frameset", "topic", STRING, LATCHED, None,
    "the frameset the frame parser matches, as plain text (gpsr, yesno, names, questions; "
    "latched)")
SPEECH_FRAME = Endpoint(
    "speech/frame", "topic", STRING, BURST, Frame,
    "parsed spoken commands (GPSR frames; frame null when the text matched nothing)")

# --- voice in (issue 22): microphone audio and what the recogniser heard --------------------------
AUDIO_IN = Endpoint(
    "audio/in", "topic", "std_msgs/msg/UInt8MultiArray", RELIABLE, None,
    "the robot's microphone: chunks of 16 kHz mono S16LE audio as raw bytes (the bytes of "
    "audio_common_msgs/AudioData, which common_interfaces lacks), in order, any length that is a "
    "whole number of samples")
SPEECH_SPEAKING = Endpoint(
    "speech/speaking", "topic", "std_msgs/msg/Bool", LATCHED, None,
    "true while the robot's loudspeaker plays its own speech, false when it has ended "
    "(latched); the recogniser does not listen meanwhile")
SPEECH_HEARD = Endpoint(
    "speech/heard", "topic", STRING, BURST, Heard,
    "each decoded utterance with its confidence and grammar; its text also goes to speech/text "
    "and dialogue/utterance when confident or confirmed")

ENDPOINTS: tuple[Endpoint, ...] = (
    LIBRARY_DESCRIPTION, LIBRARY_CALL, LIBRARY_RESULT, LIBRARY_MATCH, LIBRARY_MATCH_RESULT,
    MEMORY_SNAPSHOT,
    EXECUTOR_RUN, EXECUTOR_RUN_ANSWER, EXECUTOR_HALT, EXECUTOR_HALT_SUBTASK, EXECUTOR_STATUS,
    EXECUTOR_EVENTS,
    DIALOGUE_UTTERANCE, DIALOGUE_REPLY, DIALOGUE_TEACHING,
    SPEECH_TEXT, SPEECH_FRAMESET, SPEECH_FRAME,
    AUDIO_IN, SPEECH_SPEAKING, SPEECH_HEARD,
)
"""Every endpoint, for documentation and checks."""
