"""The ROS image encodings the simulated cameras and screens use, and conversion to and from RGB.

Every camera image is stored in one format inside the robots (RGB ``uint8``, see
:mod:`sim_robots.world.vision`); each camera publishes in its own encoding on the wire. The table
:data:`ENCODINGS` is the one place that knows how many bytes a pixel has and where its red,
green and blue are.
"""
from __future__ import annotations

import numpy as np

ENCODINGS: dict[str, tuple[int, tuple[int, int, int]]] = {
    "rgb8": (3, (0, 1, 2)),
    "bgr8": (3, (2, 1, 0)),
    "rgba8": (4, (0, 1, 2)),
    "bgra8": (4, (2, 1, 0)),
}
"""encoding -> (bytes per pixel, the byte indices of R, G and B in a pixel)."""


class EncodingError(ValueError):
    """An unsupported encoding, or image data that does not fit its size and encoding."""


def channels(encoding: str) -> int:
    """Bytes per pixel of ``encoding``; :class:`EncodingError` when it is not supported."""
    try:
        return ENCODINGS[encoding][0]
    except KeyError:
        raise EncodingError(f"unsupported image encoding {encoding!r} "
                            f"({', '.join(ENCODINGS)})") from None


def to_rgb(data: bytes | np.ndarray, width: int, height: int, encoding: str,
           step: int | None = None) -> np.ndarray:
    """Raw image bytes in ``encoding`` (rows of ``step`` bytes) as an RGB ``uint8`` array of
    shape (height, width, 3)."""
    n = channels(encoding)
    order = ENCODINGS[encoding][1]
    step = step or width * n
    buf = (np.asarray(data, dtype=np.uint8).reshape(-1) if isinstance(data, np.ndarray)
           else np.frombuffer(data, dtype=np.uint8))
    if step < width * n or buf.size < step * height:
        raise EncodingError(f"image data too short for {width}x{height} {encoding} "
                            f"(step {step}, {buf.size} bytes)")
    pixels = buf[: step * height].reshape(height, step)[:, : width * n].reshape(height, width, n)
    if n == 3 and order == (0, 1, 2):
        return np.ascontiguousarray(pixels)
    return np.ascontiguousarray(pixels[:, :, list(order)])


def from_rgb(rgb: np.ndarray, encoding: str) -> tuple[bytes, int]:
    """An RGB (or RGBA, whose alpha is kept) ``uint8`` image as ``encoding`` bytes; returns
    (data, step). A missing alpha channel is opaque."""
    n = channels(encoding)
    order = list(ENCODINGS[encoding][1])
    height, width = rgb.shape[:2]
    if rgb.shape[2] == 3 and n == 3 and order == [0, 1, 2]:
        return np.ascontiguousarray(rgb).tobytes(), width * 3
    out = np.empty((height, width, n), dtype=np.uint8)
    out[:, :, :3] = rgb[:, :, order]
    if n == 4:
        out[:, :, 3] = rgb[:, :, 3] if rgb.shape[2] == 4 else 255
    return out.tobytes(), width * n
