"""Loading the simulation's YAML configuration (``config/sim/``) into typed objects.

Every loader checks what it reads and raises :class:`SimConfigError` naming the file and the
field, so a typo in a config file fails at start-up with a clear message.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sim_robots.robots.profiles import RobotProfile, UnknownRobotError, profile
from sim_robots.world.image_encoding import ENCODINGS
from taig_core.errors import GraphFormatError
from taig_core.safe_yaml import read_yaml_file


class SimConfigError(ValueError):
    """A simulation config file is missing, unreadable or has a bad field."""


def config_dir() -> Path:
    """The directory holding ``sim/`` and ``graphs/`` configs.

    ``TAIG_CONFIG_DIR`` wins; then the source tree's ``config/``; then an installed package's
    ``share/taig_ros/config``.
    """
    env = os.environ.get("TAIG_CONFIG_DIR")
    if env:
        return Path(env)
    source = Path(__file__).resolve().parents[2] / "config"
    if source.is_dir():
        return source
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("taig_ros")) / "config"
    except Exception as exc:  # noqa: BLE001 - any failure means "not installed"
        raise SimConfigError("cannot find the config directory; set TAIG_CONFIG_DIR") from exc


def resolve_config(name_or_path: str, subdir: str = "sim") -> Path:
    """A config file from a path, or a bare name such as ``pepper`` (-> config/sim/pepper.yaml)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    return config_dir() / subdir / f"{name_or_path}.yaml"


def load_yaml(path: Path) -> dict[str, Any]:
    """Read a YAML mapping, raising :class:`SimConfigError` on any problem. The file goes through
    the graph files' safe loader (:func:`taig_core.safe_yaml.read_yaml_file`): aliases refused,
    size and nesting limited, a file that is not UTF-8 a clear error."""
    try:
        data = read_yaml_file(path)
    except GraphFormatError as exc:
        raise SimConfigError(str(exc)) from exc
    if not isinstance(data, dict):
        raise SimConfigError(f"{path}: expected a mapping at the top level")
    return data


def _get(data: dict, key: str, where: str, kind: type | tuple = object, default: Any = ...) -> Any:
    if key not in data:
        if default is ...:
            raise SimConfigError(f"{where}: missing field {key!r}")
        return default
    value = data[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or isinstance(value, bool) and kind in (int, float):
        raise SimConfigError(f"{where}: field {key!r} must be {getattr(kind, '__name__', kind)}, "
                             f"got {value!r}")
    return value


def _floats(value: Any, n: int, where: str, key: str) -> tuple[float, ...]:
    if (not isinstance(value, (list, tuple)) or len(value) != n
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise SimConfigError(f"{where}: field {key!r} must be a list of {n} numbers, got {value!r}")
    return tuple(float(v) for v in value)


@dataclass(frozen=True)
class CameraSpec:
    """A pinhole camera: resolution, vertical field of view, clip planes, ROS encoding."""

    width: int
    height: int
    vfov_deg: float
    near: float = 0.05
    far: float = 8.0
    encoding: str = "rgb8"
    rate_hz: float = 10.0
    frame_id: str = "camera_link"
    pitch_rad: float = 0.0

    def __post_init__(self) -> None:
        if self.width <= 0 or self.height <= 0:
            raise SimConfigError(f"camera resolution must be positive, got {self.width}x{self.height}")
        if not 1.0 < self.vfov_deg < 179.0:
            raise SimConfigError(f"camera vfov_deg must be in (1, 179), got {self.vfov_deg}")
        if self.encoding not in ENCODINGS:
            raise SimConfigError(f"camera encoding must be one of {', '.join(ENCODINGS)}, "
                                 f"got {self.encoding!r}")
        if self.rate_hz <= 0:
            raise SimConfigError(f"camera rate_hz must be positive, got {self.rate_hz}")

    @property
    def fy(self) -> float:
        """Focal length in pixels (square pixels, so also fx)."""
        return (self.height / 2.0) / math.tan(math.radians(self.vfov_deg) / 2.0)

    def k_matrix(self) -> list[float]:
        """Row-major 3x3 intrinsic matrix, as in sensor_msgs/CameraInfo.k."""
        f = self.fy
        return [f, 0.0, self.width / 2.0, 0.0, f, self.height / 2.0, 0.0, 0.0, 1.0]

    @classmethod
    def from_dict(cls, data: dict, where: str) -> CameraSpec:
        """Build from a config mapping."""
        return cls(
            width=_get(data, "width", where, int), height=_get(data, "height", where, int),
            vfov_deg=_get(data, "vfov_deg", where, float),
            near=_get(data, "near", where, float, 0.05), far=_get(data, "far", where, float, 8.0),
            encoding=_get(data, "encoding", where, str, "rgb8"),
            rate_hz=_get(data, "rate_hz", where, float, 10.0),
            frame_id=_get(data, "frame_id", where, str, "camera_link"),
            pitch_rad=_get(data, "pitch_rad", where, float, 0.0),
        )


@dataclass(frozen=True)
class RobotConfig:
    """One robot's configuration (``config/sim/<robot>.yaml``): the numbers of a registered
    robot profile (:mod:`sim_robots.robots.profiles`) — base pose, rest joints, camera, rates
    (physics, joint states, and odometry for a moving base)."""

    robot: str
    namespace: str
    base_pose: tuple[float, float, float]
    joints: dict[str, float]
    camera: CameraSpec
    joint_state_rate_hz: float = 20.0
    sim_rate_hz: float = 100.0
    odom_rate_hz: float = 50.0
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for key in ("joint_state_rate_hz", "sim_rate_hz", "odom_rate_hz"):
            if getattr(self, key) <= 0:
                raise SimConfigError(f"{self.robot}: {key} must be positive, "
                                     f"got {getattr(self, key)}")

    @property
    def profile(self) -> RobotProfile:
        """The profile of the robot this configures."""
        return profile(self.robot)

    @classmethod
    def load(cls, name_or_path: str) -> RobotConfig:
        """Load a registered robot's YAML by name (``pepper``, ...) or a path to one."""
        path = resolve_config(name_or_path)
        data = load_yaml(path)
        where = str(path)
        robot = _get(data, "robot", where, str)
        try:
            profile(robot)
        except UnknownRobotError as exc:
            raise SimConfigError(f"{where}: {exc}") from None
        joints = _get(data, "joints", where, dict, {})
        for name, value in joints.items():
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise SimConfigError(f"{where}: joint {name!r} must be a number, got {value!r}")
        known = {"robot", "namespace", "base_pose", "joints", "camera", "joint_state_rate_hz",
                 "sim_rate_hz", "odom_rate_hz"}
        return cls(
            robot=robot,
            namespace=_get(data, "namespace", where, str, "/" + robot),
            base_pose=_floats(_get(data, "base_pose", where, list), 3, where, "base_pose"),
            joints={str(k): float(v) for k, v in joints.items()},
            camera=CameraSpec.from_dict(_get(data, "camera", where, dict), where + ": camera"),
            joint_state_rate_hz=_get(data, "joint_state_rate_hz", where, float, 20.0),
            sim_rate_hz=_get(data, "sim_rate_hz", where, float, 100.0),
            odom_rate_hz=_get(data, "odom_rate_hz", where, float, 50.0),
            extra={k: v for k, v in data.items() if k not in known},
        )


@dataclass(frozen=True)
class DeckConfig:
    """The deck: pairs, layout and the palette of face colours."""

    n_pairs: int
    columns: int
    card_size: tuple[float, float]
    thickness: float
    gap: float
    palette: dict[str, tuple[float, float, float]]
    won_pile_offset: float = 0.3

    def __post_init__(self) -> None:
        if self.n_pairs < 1:
            raise SimConfigError(f"deck n_pairs must be at least 1, got {self.n_pairs}")
        if len(self.palette) < self.n_pairs:
            raise SimConfigError(f"deck palette has {len(self.palette)} colours; "
                                 f"{self.n_pairs} pairs need as many")
        if self.columns < 1:
            raise SimConfigError(f"deck columns must be at least 1, got {self.columns}")

    @property
    def n_cards(self) -> int:
        """Cards on the table at the start."""
        return 2 * self.n_pairs

    @property
    def rows(self) -> int:
        """Rows of the layout (the last one may be partly filled)."""
        return -(-self.n_cards // self.columns)

    def colours(self) -> list[str]:
        """The colour names in play (the first ``n_pairs`` of the palette)."""
        return list(self.palette)[: self.n_pairs]

    def with_pairs(self, n_pairs: int) -> DeckConfig:
        """A copy with another number of pairs."""
        return DeckConfig(n_pairs, self.columns, self.card_size, self.thickness, self.gap,
                          self.palette, self.won_pile_offset)


@dataclass(frozen=True)
class GameConfig:
    """The matching-game scene (config/sim/matching_game.yaml)."""

    table_size: tuple[float, float, float]
    table_rgba: tuple[float, float, float, float]
    deck: DeckConfig
    floor_rgba: tuple[float, float, float, float]
    seed: int
    human: dict[str, Any]
    abandon_after_s: float

    @classmethod
    def load(cls, name_or_path: str = "matching_game", n_pairs: int | None = None) -> GameConfig:
        """Load the game scene; ``n_pairs`` overrides the deck size."""
        path = resolve_config(name_or_path)
        data = load_yaml(path)
        where = str(path)
        table = _get(data, "table", where, dict)
        deck = _get(data, "deck", where, dict)
        dwhere = where + ": deck"
        palette_raw = _get(deck, "palette", dwhere, dict)
        palette = {str(k): _floats(v, 3, dwhere, f"palette.{k}") for k, v in palette_raw.items()}
        deck_cfg = DeckConfig(
            n_pairs=_get(deck, "n_pairs", dwhere, int),
            columns=_get(deck, "columns", dwhere, int),
            card_size=_floats(_get(deck, "card_size", dwhere, list), 2, dwhere, "card_size"),
            thickness=_get(deck, "thickness", dwhere, float),
            gap=_get(deck, "gap", dwhere, float),
            palette=palette,
            won_pile_offset=_get(deck, "won_pile_offset", dwhere, float, 0.3),
        )
        if n_pairs is not None:
            deck_cfg = deck_cfg.with_pairs(n_pairs)
        twhere = where + ": table"
        game = _get(data, "game", where, dict, {})
        return cls(
            table_size=(_get(table, "length", twhere, float), _get(table, "width", twhere, float),
                        _get(table, "height", twhere, float)),
            table_rgba=_floats(_get(table, "rgba", twhere, list), 4, twhere, "rgba"),
            deck=deck_cfg,
            floor_rgba=_floats(_get(data, "floor_rgba", where, list), 4, where, "floor_rgba"),
            seed=_get(data, "seed", where, int, 0),
            human=_get(data, "human_partner", where, dict, {}),
            abandon_after_s=_get(game, "abandon_after_s", where + ": game", float, 20.0),
        )
