"""taig_interfaces_py: what crosses a process boundary between TAIG nodes.

Typed message schemas (:mod:`.messages`), their versioned JSON wire encoding carried in
``std_msgs/String`` (:mod:`.wire`), and the names and QoS presets of every topic and service
(:mod:`.names`). Nothing here needs ROS to import; nothing here has behaviour beyond encoding,
decoding and validation.
"""
from .messages import (
    MAX_BATCH_EVENTS,
    MESSAGE_TYPES,
    EventBatch,
    ExecutionEvent,
    ExecutorStatus,
    Frame,
    LibraryDescription,
    MemorySnapshot,
    Message,
    ParameterSpec,
    PrimitiveCall,
    PrimitiveDescription,
    PrimitiveResult,
    RunAnswer,
    RunRequest,
    TextMatchRequest,
    TextMatchResult,
    deadline_in,
    new_request_id,
)
from .names import (
    BURST,
    DESCRIBED,
    ENDPOINTS,
    LATCHED,
    LATCHED_HISTORY,
    RELIABLE,
    Endpoint,
    QosPreset,
)
from .schema import SchemaError
from .wire import WIRE_VERSION, WireError, decode, encode, peek_type, unbatch

__all__ = [
    "BURST",
    "DESCRIBED",
    "ENDPOINTS",
    "LATCHED",
    "LATCHED_HISTORY",
    "MAX_BATCH_EVENTS",
    "MESSAGE_TYPES",
    "RELIABLE",
    "WIRE_VERSION",
    "Endpoint",
    "EventBatch",
    "ExecutionEvent",
    "ExecutorStatus",
    "Frame",
    "LibraryDescription",
    "MemorySnapshot",
    "Message",
    "ParameterSpec",
    "PrimitiveCall",
    "PrimitiveDescription",
    "PrimitiveResult",
    "QosPreset",
    "RunAnswer",
    "RunRequest",
    "SchemaError",
    "TextMatchRequest",
    "TextMatchResult",
    "WireError",
    "deadline_in",
    "decode",
    "encode",
    "new_request_id",
    "peek_type",
    "unbatch",
]
