"""The house simulator's parameters: declared on its node and checked before anything is built.

A value that does not fit raises :class:`ParameterError` naming the parameter, so ``gpsr_sim``
ends start-up with a clear reason (exit status 2) instead of a house built half wrong.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from sim_robots.tasks.gpsr.scenario import scenarios_dir

DEFAULTS: dict[str, Any] = {
    "arena": "", "map": "", "scenario": "", "robot": "", "time_scale": 1.0,
    "odom_rate": 20.0, "camera_rate": 5.0, "snapshot_dir": "out", "renderer": "tiny",
    "hearing_distance": 3.0, "answer_delay": 0.3, "publish_clock": True, "voice": False}
"""Every parameter's name and default (their meaning: :mod:`.node`)."""


class ParameterError(ValueError):
    """A parameter of the house simulator that does not fit (the message names it)."""


@dataclass(frozen=True)
class HouseParameters:
    """The simulator's parameters, checked (meaning and defaults: :mod:`.node`)."""

    arena: str
    map: str
    scenario: str
    robot: str
    time_scale: float
    odom_rate: float
    camera_rate: float
    snapshot_dir: str
    renderer: str
    hearing_distance: float
    answer_delay: float
    publish_clock: bool = True
    voice: bool = False
    """The people speak (on ``sim/voice/say``, through the room's microphone) instead of
    publishing their words on ``speech/text`` (issue 22)."""

    def __post_init__(self) -> None:
        if not self.scenario.strip():
            known = ", ".join(sorted(p.stem for p in scenarios_dir().glob("*.yaml")))
            raise ParameterError(f"parameter 'scenario' is required: a scenario file, or one of "
                                 f"{known} in {scenarios_dir()}")
        for name in ("time_scale", "odom_rate", "camera_rate", "hearing_distance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(f"parameter {name!r} must be a positive number, got {value}")
        if not (math.isfinite(self.answer_delay) and self.answer_delay >= 0):
            raise ParameterError(f"parameter 'answer_delay' must be >= 0, got "
                                 f"{self.answer_delay}")
        if self.renderer not in ("auto", "egl", "tiny"):
            raise ParameterError(f"parameter 'renderer' must be auto, egl or tiny, got "
                                 f"{self.renderer!r}")

    @classmethod
    def declare(cls, node: Any) -> HouseParameters:
        """Declare the parameters on ``node`` and read them (defaults: :data:`DEFAULTS`)."""
        values: dict[str, Any] = {}
        for name, default in DEFAULTS.items():
            value = node.declare_parameter(name, default).value
            if isinstance(default, bool):
                values[name] = value  # rclpy refuses a value of another type, naming it
            else:
                values[name] = float(value) if isinstance(default, float) else str(value)
        return cls(**values)
