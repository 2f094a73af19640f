"""Plain-text topics (``std_msgs/String``) read and written whole, and text that ROS would cut.

A ROS string is a C string: rclpy ends the text at its first NUL, both when it publishes and
when it converts a received message, so ``"bring me\\0 an apple"`` would be heard as
``"bring me"``. :func:`text_subscription` reads the message's CDR bytes itself and keeps every
character, so a node where text enters (the frame parser, the dialogue) sees the NUL and can
refuse the sentence; :func:`text_problem` says why a text cannot be sent or heard as it is.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any


def text_problem(text: str) -> str | None:
    """Why ``text`` cannot travel as a ROS string unchanged, or None: a NUL (ROS would cut the
    text there) or a lone surrogate (not encodable as UTF-8)."""
    nul = text.find("\0")
    if nul >= 0:
        return (f"it holds a NUL character at position {nul} (a ROS string would end there: "
                f"only {text[:nul]!r} would be heard)")[:300]
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        return (f"it is not valid Unicode text: character {exc.start} is a lone surrogate "
                f"U+{ord(text[exc.start]):04X}")
    return None


def string_from_cdr(data: bytes, errors: str = "replace") -> str:
    """The text of a serialized ``std_msgs/String``, every character kept (NULs too); bytes
    that are not UTF-8 become U+FFFD, as rclpy does (``errors="strict"``: a
    :class:`UnicodeDecodeError`). :class:`ValueError` when ``data`` is not a serialized
    string."""
    if len(data) < 8 or data[0] != 0:
        raise ValueError("not a CDR-serialized std_msgs/String")
    order = "little" if data[1] & 1 else "big"  # encapsulation kind: odd is little-endian
    size = int.from_bytes(data[4:8], order)
    body = data[8:8 + size]
    if len(body) != size:
        raise ValueError("the string's length does not match the message")
    if body.endswith(b"\0"):  # the terminator CDR writes
        body = body[:-1]
    return body.decode("utf-8", errors)


def text_subscription(node: Any, topic: str, callback: Callable[[str], None], qos: Any,
                      **options: Any) -> Any:
    """A subscription to the ``std_msgs/String`` topic ``topic`` handing ``callback`` the whole
    text of each message (see the module doc); ``options`` go to ``create_subscription``."""
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String

    def on_message(data: bytes) -> None:
        try:
            text = string_from_cdr(data)
        except ValueError:  # an encoding this reader does not know: rclpy's own reading
            text = deserialize_message(data, String).data
        callback(text)

    return node.create_subscription(String, topic, on_message, qos, raw=True, **options)
