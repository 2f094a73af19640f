"""Seeing the cards: the common image format, board calibration and card recognition.

Everything here works on camera images only. A frame is stored in one format whatever the
robot's camera produced (RGB ``uint8``, with the camera's intrinsics); brightness and white
balance are normalised against the table the cards lie on, so the same code reads the board
from the Pepper-like robot's 320x240 rgb8 camera, the Baxter-like robot's 640x480 bgr8 one
and the TIAGo-like robot's 400x300 rgba8 one, under changing light.

Recognition has two steps, as a person playing would do it: when the game starts and every
card lies face down, :func:`calibrate_board` finds the card slots in the image (bright card
backs on the grey table) and numbers them row by row, far row first, left to right; during the
game :func:`read_board` classifies each slot as face down, face up with a colour, or empty.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from sim_robots.world.image_encoding import to_rgb  # noqa: F401 - re-exported beside the readers

FACE_DOWN, FACE_UP, EMPTY = "face_down", "face_up", "empty"


class VisionError(RuntimeError):
    """The image does not show what the caller expects (e.g. no board in view)."""


@dataclass(frozen=True)
class CameraCalibration:
    """Pinhole intrinsics of the camera that took a frame (pixels)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    frame_id: str = ""

    @classmethod
    def from_k(cls, width: int, height: int, k: list[float] | tuple[float, ...],
               frame_id: str = "") -> CameraCalibration:
        """From a row-major 3x3 ``K`` as carried by sensor_msgs/CameraInfo."""
        if len(k) != 9:
            raise VisionError(f"K must have 9 entries, got {len(k)}")
        return cls(int(width), int(height), float(k[0]), float(k[4]), float(k[2]), float(k[5]),
                   frame_id)


@dataclass(frozen=True)
class CameraFrame:
    """A camera image in the common format: ``rgb`` is (height, width, 3) ``uint8``."""

    rgb: np.ndarray
    stamp: float
    calibration: CameraCalibration | None = None

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return (self.rgb.shape[1], self.rgb.shape[0])


def normalise(rgb: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Scale each channel so that ``reference`` (an RGB triple, e.g. the table's median
    colour) becomes 1.0: brightness and white balance are normalised together."""
    ref = np.maximum(np.asarray(reference, dtype=np.float32), 1.0)
    return rgb.astype(np.float32) / ref


def _saturation(img: np.ndarray) -> np.ndarray:
    mx = img.max(axis=2)
    mn = img.min(axis=2)
    return (mx - mn) / np.maximum(mx, 1e-6)


def _hue_vector(rgb: np.ndarray) -> np.ndarray:
    """Unit vectors of colour direction in the chromaticity plane (hue, brightness-free)."""
    rgb = np.asarray(rgb, dtype=np.float32)
    chroma = rgb / np.maximum(rgb.sum(axis=-1, keepdims=True), 1e-6) - 1.0 / 3.0
    return chroma / np.maximum(np.linalg.norm(chroma, axis=-1, keepdims=True), 1e-6)


@dataclass(frozen=True)
class Slot:
    """One card slot as the camera sees it: its number, centre and pixel mask."""

    number: int
    centre: tuple[float, float]
    mask: np.ndarray
    box: tuple[slice, slice] = (slice(None), slice(None))

    def pixels(self, image: np.ndarray) -> np.ndarray:
        """The slot's pixels of ``image`` (N x channels)."""
        return image[self.box][self.mask]


@dataclass(frozen=True)
class BoardCalibration:
    """Where the card slots and the bare table (flat pixel indices) are in this camera's
    image."""

    slots: tuple[Slot, ...]
    table_pixels: np.ndarray
    image_size: tuple[int, int]

    @property
    def n_slots(self) -> int:
        """How many card slots were found."""
        return len(self.slots)


@dataclass(frozen=True)
class SlotReading:
    """What a slot shows: ``state`` is face_down, face_up or empty; ``colour`` when face up."""

    number: int
    state: str
    colour: str | None = None
    confidence: float = 1.0


def _find_card_backs(rgb: np.ndarray) -> list[np.ndarray]:
    """Masks of face-down cards: a very dark mark with a bright, unsaturated ring around it.

    Working from the dark marks outwards keeps broad highlights and shadows on the table from
    merging cards or passing for them."""
    img = rgb.astype(np.float32)
    lum = img.mean(axis=2)
    sat = _saturation(img)
    height, width = lum.shape
    median = float(np.median(lum))
    dark = ndimage.binary_opening(lum < max(0.3 * median, 8.0), iterations=1)
    labels, count = ndimage.label(dark)
    if count == 0:
        return []
    min_area = max(4.0, 2e-5 * width * height)
    cards = []
    for index, box in enumerate(ndimage.find_objects(labels), start=1):
        mark = labels[box] == index
        if mark.sum() < min_area:
            continue
        h = box[0].stop - box[0].start
        w = box[1].stop - box[1].start
        pad_y, pad_x = int(h * 0.9) + 2, int(w * 0.9) + 2
        y0, y1 = max(0, box[0].start - pad_y), min(height, box[0].stop + pad_y)
        x0, x1 = max(0, box[1].start - pad_x), min(width, box[1].stop + pad_x)
        win_lum = lum[y0:y1, x0:x1]
        win_mark = labels[y0:y1, x0:x1] == index
        ring_level = float(np.percentile(win_lum[~win_mark], 90))
        table_level = float(np.percentile(win_lum[~win_mark], 10))
        if ring_level < 1.4 * table_level + 10.0:
            continue
        bright = ((win_lum > table_level + 0.4 * (ring_level - table_level))
                  & (sat[y0:y1, x0:x1] < 0.3)) | win_mark
        bright = ndimage.binary_opening(bright, iterations=1) | win_mark
        blobs, _ = ndimage.label(bright)
        owner = np.bincount(blobs[win_mark].ravel()).argmax()
        card = ndimage.binary_fill_holes(blobs == owner) if owner else win_mark
        ring = card & ~win_mark
        card_area, mark_area = float(card.sum()), float(win_mark.sum())
        if not 0.08 <= mark_area / card_area <= 0.4:
            continue  # a card's mark covers about a fifth of its back
        cy, cx = ndimage.center_of_mass(card)
        my, mx = ndimage.center_of_mass(win_mark)
        if math.hypot(cy - my, cx - mx) > 0.25 * math.sqrt(card_area):
            continue  # ... and sits in its middle
        around = ndimage.binary_dilation(win_mark, iterations=2) & ~win_mark
        if (around & ~card).sum() > 0.2 * around.sum():
            continue  # ... with white (nearly) all around it
        if ring.sum() < 1.5 * win_mark.sum():
            continue
        full = np.zeros((height, width), dtype=bool)
        full[y0:y1, x0:x1] = card
        if full[0].any() or full[-1].any() or full[:, 0].any() or full[:, -1].any():
            continue  # cut by the image border: not a whole card
        cards.append(full)
    return cards


def calibrate_board(frame: CameraFrame, expected: int | None = None) -> BoardCalibration:
    """Find the card slots in an image of the board with every card face down.

    Card backs are white with a black mark in the middle, on a grey table. Returns the slots
    numbered row by row (far row first, each row left to right). Raises :class:`VisionError`
    when no card is visible or, given ``expected``, when a different number of cards is.
    """
    rgb = frame.rgb
    height, width = rgb.shape[:2]
    kept = _find_card_backs(rgb)
    if not kept:
        raise VisionError("no face-down card is visible")
    if len(kept) > 1:
        areas = np.array([blob.sum() for blob in kept], dtype=float)
        typical = float(np.median(areas))
        kept = [blob for blob, area in zip(kept, areas) if 0.25 * typical <= area <= 4 * typical]
    if expected is not None and len(kept) != expected:
        raise VisionError(f"saw {len(kept)} face-down cards, expected {expected}")
    centres = [ndimage.center_of_mass(blob) for blob in kept]  # (row, col)
    heights = [np.ptp(np.nonzero(blob)[0]) + 1 for blob in kept]
    order = sorted(range(len(kept)), key=lambda i: centres[i][0])
    rows: list[list[int]] = [[order[0]]]
    for prev, cur in zip(order, order[1:]):
        if centres[cur][0] - centres[prev][0] > 0.5 * float(np.median(heights)):
            rows.append([])
        rows[-1].append(cur)
    numbered = [i for row in rows for i in sorted(row, key=lambda i: centres[i][1])]
    slots = []
    union = np.zeros((height, width), dtype=bool)
    for number, index in enumerate(numbered, start=1):
        blob = kept[index]
        union |= blob
        core = ndimage.binary_erosion(blob, iterations=max(1, int(heights[index] * 0.08)))
        if core.sum() < 6:
            core = blob
        cy, cx = centres[index]
        box = ndimage.find_objects(core.astype(np.uint8))[0]
        slots.append(Slot(number, (float(cx), float(cy)), core[box], box))
    grow = max(2, int(np.median(heights) * 0.5))
    around = ndimage.binary_dilation(union, iterations=grow)
    table = around & ~ndimage.binary_dilation(union, iterations=max(1, grow // 3))
    if table.sum() < 20:
        raise VisionError("the table around the cards is not visible")
    return BoardCalibration(tuple(slots), np.flatnonzero(table), (width, height))


def table_reference(rgb: np.ndarray, calibration: BoardCalibration) -> np.ndarray:
    """The table's median colour in this image, the reference for :func:`normalise`.

    Pixels that are clearly not table (bright card edges, saturated colours) are ignored."""
    pixels = rgb.reshape(-1, rgb.shape[2])[calibration.table_pixels].astype(np.float32)
    sat = _saturation(pixels[None])[0]
    keep = pixels[sat < 0.3]
    if keep.shape[0] < 10:
        keep = pixels
    return np.median(keep, axis=0)


class BoardReader:
    """Reads slot states from frames, given a calibration and the deck's palette.

    ``palette`` maps colour names to RGB (0..1); only hue is used, so brightness does not
    matter. A frame with the same pixels as the last one read (a camera watching a still
    board sends many) gets the same readings without classifying again.
    """

    def __init__(self, calibration: BoardCalibration, palette: dict[str, tuple]) -> None:
        if not palette:
            raise VisionError("the palette is empty")
        self.calibration = calibration
        self.names = list(palette)
        self._hues = _hue_vector(np.array([palette[n] for n in self.names], dtype=np.float32))
        self._last: tuple[bytes, list[SlotReading]] | None = None

    def read(self, frame: CameraFrame) -> list[SlotReading]:
        """Classify every slot in ``frame`` (which must match the calibration's size)."""
        if frame.size != self.calibration.image_size:
            raise VisionError(f"frame is {frame.size[0]}x{frame.size[1]} but the board was "
                              f"calibrated at {self.calibration.image_size[0]}x"
                              f"{self.calibration.image_size[1]}")
        digest = hashlib.blake2b(np.ascontiguousarray(frame.rgb).data, digest_size=16).digest()
        if self._last is not None and self._last[0] == digest:
            return list(self._last[1])
        reference = table_reference(frame.rgb, self.calibration)
        out = []
        for slot in self.calibration.slots:
            raw = slot.pixels(frame.rgb)
            out.append(self._read_slot(slot, normalise(raw, reference), raw.max(axis=1) >= 250))
        self._last = (digest, out)
        return list(out)

    def _read_slot(self, slot: Slot, pixels: np.ndarray, clipped: np.ndarray) -> SlotReading:
        sat = _saturation(pixels[None])[0]
        value = pixels.max(axis=1)
        coloured = (sat > 0.35) & (value > 0.25)
        white = (value > 1.3) & (sat < 0.3)
        dark = value < 0.35
        n = float(len(pixels))
        frac_colour, frac_white = coloured.sum() / n, white.sum() / n
        if frac_colour > 0.5:
            # An over-exposed channel shifts the hue (orange clips towards yellow): judge the
            # colour on unclipped pixels when there are enough of them.
            usable = coloured & ~clipped
            chosen = usable if usable.sum() >= 0.2 * coloured.sum() else coloured
            hue = _hue_vector(np.median(pixels[chosen], axis=0))
            scores = self._hues @ hue
            best = int(np.argmax(scores))
            return SlotReading(slot.number, FACE_UP, self.names[best], float(scores[best]))
        if frac_white > 0.15 and dark.sum() / n > 0.04:
            return SlotReading(slot.number, FACE_DOWN, None, float(frac_white))
        return SlotReading(slot.number, EMPTY, None, float(1.0 - frac_white - frac_colour))


def detect_colour_blob(frame: CameraFrame, rgb: tuple[float, float, float],
                       min_fraction: float = 0.004) -> tuple[float, float] | None:
    """Centre (x, y) of the largest blob of the given hue, or None when none is big enough.

    Used to decide "a human is visible" from the camera image (their shirt's colour)."""
    img = frame.rgb.astype(np.float32)
    sat = _saturation(img)
    hue = _hue_vector(img)
    target = _hue_vector(np.asarray(rgb, dtype=np.float32))
    mask = (sat > 0.45) & (img.max(axis=2) > 40) & ((hue @ target) > 0.95)
    labels, count = ndimage.label(mask)
    if count == 0:
        return None
    areas = ndimage.sum_labels(mask, labels, index=np.arange(1, count + 1))
    best = int(np.argmax(areas))
    if areas[best] < min_fraction * mask.size:
        return None
    cy, cx = ndimage.center_of_mass(labels == best + 1)
    return (float(cx), float(cy))
