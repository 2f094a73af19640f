"""Vehicle Intersection (thesis section 7.2, Appendix C) as a gymnasium environment.

The dynamics are the numba kernels of :mod:`cqi_learning.envs.kernels` (``vi_*``); this class
adds the gymnasium API, validation of the settings, an optional step limit and rendering.
Registered on ``import cqi_learning`` as ``VehicleIntersection-v0``.

The rules, exactly as the kernels implement them
------------------------------------------------
*Geometry.* Four approaches, numbered 0-3 = Left, Upper, Right, Lower (the side a vehicle comes
from), each a lane of ``road_length`` cells followed by the two intersection cells. A vehicle's
position is the cell of its front: ``road_length + 1`` where it spawns, 2 the stop line, 1 the
first intersection cell and 0 the second. Its body covers ``position .. position + length - 1``
(it may reach past the edge of the map right after spawning). Vehicles drive on the right:
vehicles from the left use the south row of the 2 x 2 intersection, from above the west column,
from the right the north row, from below the east column.

*Step order.* (1) Vehicles move; (2) collisions are checked; (3) a vehicle may spawn; (4) the
lights change according to the action. A light switched to green therefore lets vehicles move
on the next step, the one-step delay of section 7.2.

*Movement.* Vehicles move ``vehicle_speed`` cells per step, processed from the intersection
outwards so the vehicle ahead has moved first. A vehicle not yet in the intersection (position
>= 2) does not pass a red stop line, and no vehicle moves into the vehicle ahead of it in its
lane. A vehicle that moves less than ``vehicle_speed`` cells because of either rule is
*waiting*: the step's reward gets ``waiting_penalty`` for it (so a vehicle stuck behind a waiting
one pays too). Once in the intersection a vehicle keeps going whatever the light. A vehicle going
straight leaves past cell 0, shrinking as it exits; one turning right leaves from cell 1 (its
front stays at 1 while it shrinks); one turning left crosses both cells and then turns, shrinking
at cell 0. A vehicle is removed when nothing of it remains.

*Collisions.* After moving, every intersection cell under some vehicle body is occupied. A left
turn in progress (the step in which part of a left-turning vehicle moves on past cell 0) also
occupies the cell where it crosses the opposite approach's lane, which is that approach's cell 1.
Two vehicles in one cell is a collision: ``collision_penalty`` is added to the step's reward and
the episode terminates. (A left turn thus conflicts with oncoming traffic entering the
intersection, and with anything still filling that cell.) The step's reward is the sum of the
waiting penalties and, on a collision, the collision penalty.

*Spawning.* ``spawn_interval`` is an inclusive (min, max) range of the steps between spawns; the
first timer is drawn at reset. When the timer has run out, vehicles remain to be spawned and fewer
than ``max_vehicles_on_map`` are on the map, a vehicle spawns on a uniformly chosen approach whose
spawn cell is free (if none is free it retries next step, with the timer held); its type follows
``vehicle_dist``, its length is uniform in the type's inclusive range and its turn signal follows
``turn_signal_dist`` in the documented order (left, straight, right) when ``use_turn_signals``.

*Termination.* A collision, or all ``vehicles_to_spawn_per_episode`` vehicles spawned and gone.
``max_steps`` (not in the thesis; default ``None``) truncates.

*Observation.* ``4 + 4 * max_vehicles_on_map`` floats: the lights (L, U, R, D; 1 green, 0 red),
then per vehicle ``[approach, position, remaining length, turn signal (-1 left, 0 straight,
1 right)]``, sorted by position then approach, empty slots zero. Declared bounds: position
``0 .. road_length + 1``, length ``0 .. longest vehicle``.

Differences from the reference implementation (github.com/AMR-/gym_vehicle_intersection), all
deliberate: ``SetExplicitly`` has its 17 actions (the reference declares 9 and maps two actions
to the same lights); ``turn_signal_dist`` is read in the documented order (left, straight,
right) and ``spawn_interval`` defaults to the documented (2, 7); a vehicle that closes up to the
one ahead at full speed is not counted as waiting; vehicles already inside the intersection under
a red light are checked for collisions too; a red light holds vehicles at the line whatever
``vehicle_speed`` is.

Smaller differences from the reference, kept because neither the thesis nor Appendix C decides
them (what each does to the Table 7.1 figures, and what the reference's own rules give:
docs/decisions/vehicle-intersection-rules.md):

* ties in position: the reference orders the vehicle slots by position only, with one bubble
  pass per step that keeps the earlier order on a tie; here a tie goes to the lower approach
  number.
* spawning: the reference also closes a lane while a vehicle of it still covers the cell in
  front of the spawn cell; here only the spawn cell must be free.
* left turns: the reference lets a left turn conflict with every vehicle of the opposite
  approach that moves in or into the intersection that step; here it conflicts with whatever
  fills the opposite approach's cell 1.
* the reference checks the vehicle ahead, and counts a vehicle as waiting, only under a red
  light; at ``vehicle_speed`` 1 that is the same, since a vehicle on green never has a vehicle
  ahead that moves less than one cell.

The observation itself is the reference's: the same slot layout, zeros in empty slots (an
empty slot reads as length 0) and the same declared bounds (position ``0 .. road_length + 1``,
which is where vehicles spawn; Appendix C.3 says "0 to R+2").
"""
from __future__ import annotations

from collections import OrderedDict
from typing import Any

import numpy as np
from gymnasium import spaces

from cqi_learning.envs import kernels as k
from cqi_learning.envs.kernel_env import KernelEnv
from cqi_learning.envs.vi_action_sets import ActionSet, resolve_action_set

__all__ = ["DEFAULT_VEHICLE_COLORS", "DEFAULT_VEHICLE_TYPES", "VehicleIntersectionEnv"]

DEFAULT_VEHICLE_TYPES = OrderedDict([("car", (4, 4)), ("van", (6, 6)), ("truck", (8, 12))])
DEFAULT_VEHICLE_COLORS = OrderedDict([("car", "yellow"), ("van", "magenta"), ("truck", "cyan")])

# Colour name -> (ANSI foreground code, RGB) for rendering.
COLORS = {
    "gray": (30, (128, 128, 128)),
    "red": (31, (220, 40, 40)),
    "green": (32, (40, 200, 40)),
    "yellow": (33, (240, 220, 40)),
    "blue": (34, (60, 90, 230)),
    "magenta": (35, (220, 60, 220)),
    "cyan": (36, (40, 220, 220)),
    "white": (37, (245, 245, 245)),
    "crimson": (38, (160, 20, 60)),
}

# Front character by approach and turn signal (-1 left, 0 straight, 1 right).
_FRONT = (("^", ">", "v"), (">", "v", "<"), ("v", "<", "^"), ("<", "^", ">"))
# Character of a left turn in progress, by approach (the direction it turns to).
_TURN_CHAR = ("^", ">", "v", "<")
_BODY = ("=", "H", "=", "H")


class VehicleIntersectionEnv(KernelEnv):
    """Control four traffic lights so vehicles cross a four-way intersection without collisions.

    Every keyword of the thesis's Appendix C.8 is accepted with its documented default:
    ``action_set`` (an :class:`~cqi_learning.envs.vi_action_sets.ActionSet`, its class or its
    name; default ``"ToggleRoad"``; the thesis's experiments use ``"SetByLight"``),
    ``road_length`` (14), ``use_turn_signals`` (True), ``turn_signal_dist`` ((0.33, 0.34, 0.33)
    for left, straight, right), ``max_vehicles_on_map`` (8; the thesis's experiments use 2),
    ``vehicle_types`` (car 4, van 6, truck 8-12), ``vehicle_dist`` ((0.4, 0.35, 0.25)),
    ``vehicle_colors`` (yellow, magenta, cyan), ``vehicle_speed`` (1), ``spawn_interval``
    ((2, 7)), ``vehicles_to_spawn_per_episode`` (10), ``lights_init`` ((1, 1, 1, 1), all green),
    ``waiting_penalty`` (-1) and ``collision_penalty`` (-1000); plus ``max_steps`` (None) and
    ``render_mode`` (``"ansi"``, ``"human"`` or ``"rgb_array"``).
    """

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "render_fps": 4}

    def __init__(
        self,
        action_set: ActionSet | type[ActionSet] | str = "ToggleRoad",
        road_length: int = 14,
        use_turn_signals: bool = True,
        turn_signal_dist: tuple[float, float, float] = (0.33, 0.34, 0.33),
        max_vehicles_on_map: int = 8,
        vehicle_types: dict[str, tuple[int, int]] | None = None,
        vehicle_dist: tuple[float, ...] = (0.4, 0.35, 0.25),
        vehicle_colors: dict[str, str] | None = None,
        vehicle_speed: int = 1,
        spawn_interval: tuple[int, int] = (2, 7),
        vehicles_to_spawn_per_episode: int = 10,
        lights_init: tuple[int, int, int, int] = (1, 1, 1, 1),
        waiting_penalty: float = -1,
        collision_penalty: float = -1000,
        max_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        self._init_common(max_steps, render_mode)
        self.action_set = resolve_action_set(action_set)
        types = OrderedDict(DEFAULT_VEHICLE_TYPES if vehicle_types is None else vehicle_types)
        if vehicle_colors is None:
            if vehicle_types is None:
                colors = OrderedDict(DEFAULT_VEHICLE_COLORS)
            else:
                palette = ("yellow", "magenta", "cyan", "blue", "white", "gray")
                colors = OrderedDict((name, palette[i % len(palette)]) for i, name in enumerate(types))
        else:
            colors = OrderedDict(vehicle_colors)
        missing = [name for name in types if name not in colors]
        if missing:
            raise ValueError(f"vehicle_colors has no colour for vehicle type(s) {missing}")
        for name, color in colors.items():
            if color not in COLORS:
                raise ValueError(
                    f"vehicle_colors[{name!r}] = {color!r} is not a colour; use one of {sorted(COLORS)}"
                )
        self.settings: dict[str, Any] = {
            "action_set": self.action_set,
            "road_length": road_length,
            "use_turn_signals": use_turn_signals,
            "turn_signal_dist": tuple(turn_signal_dist),
            "max_vehicles_on_map": max_vehicles_on_map,
            "vehicle_types": types,
            "vehicle_dist": tuple(vehicle_dist),
            "vehicle_speed": vehicle_speed,
            "spawn_interval": tuple(spawn_interval),
            "vehicles_to_spawn_per_episode": vehicles_to_spawn_per_episode,
            "lights_init": tuple(lights_init),
            "waiting_penalty": waiting_penalty,
            "collision_penalty": collision_penalty,
        }
        self.params = k.vi_make_params(**self.settings)
        self.vehicle_colors = colors
        self._type_colors = [colors[name] for name in types]
        self.road_length = int(road_length)
        self.max_vehicles_on_map = int(max_vehicles_on_map)
        low, high = k.vi_bounds(self.params)
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Discrete(self.action_set.n)
        self._state = k.vi_new_state(self.params)

    @property
    def kernel_state(self) -> np.ndarray:
        """A copy of the kernel state vector (layout: the ``VS_*`` indices of the kernels)."""
        return self._state.copy()

    @property
    def lights(self) -> tuple[int, int, int, int]:
        """Current lights (L, U, R, D), 1 green, 0 red."""
        return tuple(int(v) for v in self._state[k.VS_LIGHTS : k.VS_LIGHTS + 4])

    def vehicles(self) -> list[dict[str, Any]]:
        """The vehicles on the map, sorted as in the observation."""
        out = []
        names = list(self.settings["vehicle_types"])
        for i in range(int(self._state[k.VS_N])):
            b = k.VS_VEH + k.VEH_FIELDS * i
            row = self._state[b : b + k.VEH_FIELDS]
            out.append(
                {
                    "approach": int(row[k.VEH_LANE]),
                    "position": int(row[k.VEH_POS]),
                    "length": int(row[k.VEH_LEN]),
                    "turn": int(row[k.VEH_TURN]),
                    "type": names[int(row[k.VEH_TYPE])],
                }
            )
        return out

    def _obs(self) -> np.ndarray:
        out = np.empty(self.observation_space.shape[0], dtype=np.float64)
        k.vi_obs(self._state, self.params, out)
        return out

    def _info(self) -> dict[str, Any]:
        s = self._state
        return {
            "steps": int(s[k.VS_STEPS]),
            "collision": bool(s[k.VS_COLLISION]),
            "waiting": int(s[k.VS_WAITING]),
            "vehicles_on_map": int(s[k.VS_N]),
            "vehicles_exited": int(s[k.VS_EXITED]),
            "vehicles_to_spawn": int(s[k.VS_REMAINING]),
        }

    def _kernel_reset(self) -> None:
        k.vi_reset(self._state, self.params, self._rng)

    def _kernel_step(self, action: int) -> tuple[float, bool]:
        return k.vi_step(self._state, self.params, self._rng, action)

    def _steps_taken(self) -> int:
        return int(self._state[k.VS_STEPS])

    def _n_actions(self) -> int:
        return self.action_set.n

    # ---------------------------------------------------------------------------------------
    # Rendering: the coloured ASCII map (``ansi`` returns it, ``human`` prints it) or an RGB frame
    # ---------------------------------------------------------------------------------------
    def _render_text(self) -> str:
        return self.render_text(color=True)

    def _layout(self) -> list[list[tuple[str, str]]]:
        """The map as rows of (character, colour name or "" or "light-red"/"light-green")."""
        road = self.road_length
        size = 2 * road + 2
        lo, hi = road, road + 1  # rows / columns of the two lanes of each road
        grid = [[(" ", "") for _ in range(size)] for _ in range(size)]
        for i in range(size):
            if i < lo - 1 or i > hi + 1:
                grid[lo - 1][i] = ("-", "")
                grid[hi + 1][i] = ("-", "")
                grid[i][lo - 1] = ("|", "")
                grid[i][hi + 1] = ("|", "")
        for r, c in ((lo - 1, lo - 1), (lo - 1, hi + 1), (hi + 1, lo - 1), (hi + 1, hi + 1)):
            grid[r][c] = ("+", "")
        lights = self.lights
        light_cells = ((hi + 1, lo - 2), (lo - 2, lo - 1), (lo - 1, hi + 2), (hi + 2, hi + 1))
        for lane, (r, c) in enumerate(light_cells):
            grid[r][c] = ("O", "light-green" if lights[lane] else "light-red")
        for v in range(int(self._state[k.VS_N])):
            b = k.VS_VEH + k.VEH_FIELDS * v
            lane, pos, length, turn, vtype = (int(x) for x in self._state[b : b + k.VEH_FIELDS])
            color = self._type_colors[vtype]
            for j in range(length):
                r, c = _map_cell(lane, pos + j, road)
                if 0 <= r < size and 0 <= c < size:
                    ch = _FRONT[lane][turn + 1] if j == 0 else _BODY[lane]
                    grid[r][c] = (ch, color)
        for lane in range(4):
            flag = int(self._state[k.VS_TURNING + lane])
            if flag:
                r, c = _map_cell((lane + 2) % 4, 1, road)
                grid[r][c] = (_TURN_CHAR[lane], self._type_colors[flag - 1])
        return grid

    def render_text(self, color: bool = True) -> str:
        """The map as text, with ANSI colours when ``color`` (Figure 7.2 style)."""
        lines = []
        for row in self._layout():
            parts = []
            for ch, col in row:
                if color and col:
                    if col.startswith("light-"):
                        code = "42" if col == "light-green" else "41"
                        parts.append(f"\x1b[1;{code}m{ch}\x1b[0m")
                    else:
                        parts.append(f"\x1b[{COLORS[col][0]}m{ch}\x1b[0m")
                else:
                    parts.append(ch)
            lines.append("".join(parts).rstrip() if not color else "".join(parts))
        s = self._state
        lines.append(
            f"step {int(s[k.VS_STEPS])}  on map {int(s[k.VS_N])}  exited {int(s[k.VS_EXITED])}"
            f"  to spawn {int(s[k.VS_REMAINING])}" + ("  COLLISION" if s[k.VS_COLLISION] else "")
        )
        return "\n".join(lines) + "\n"

    def _render_rgb(self, cell: int = 8) -> np.ndarray:
        road = self.road_length
        size = 2 * road + 2
        img = np.empty((size * cell, size * cell, 3), dtype=np.uint8)
        img[:] = (34, 100, 34)
        lo, hi = road, road + 1
        img[lo * cell : (hi + 1) * cell, :] = (60, 60, 60)
        img[:, lo * cell : (hi + 1) * cell] = (60, 60, 60)
        for r, row in enumerate(self._layout()):
            for c, (ch, col) in enumerate(row):
                if ch == " ":
                    continue
                y, x = r * cell, c * cell
                if col == "light-green":
                    rgb = (0, 255, 0)
                elif col == "light-red":
                    rgb = (255, 0, 0)
                elif col:
                    rgb = COLORS[col][1]
                else:
                    rgb = (200, 200, 200)
                img[y : y + cell, x : x + cell] = rgb
                if ch in "<>^v":  # vehicle front or turn: mark the side it points to
                    m = max(1, cell // 4)
                    side = {"^": (slice(y, y + m), slice(x, x + cell)),
                            "v": (slice(y + cell - m, y + cell), slice(x, x + cell)),
                            "<": (slice(y, y + cell), slice(x, x + m)),
                            ">": (slice(y, y + cell), slice(x + cell - m, x + cell))}[ch]
                    img[side] = (0, 0, 0)
        return img


def _map_cell(lane: int, q: int, road: int) -> tuple[int, int]:
    """Map (row, column) of position ``q`` of an approach on the rendered map."""
    lo, hi = road, road + 1
    if lane == 0:
        return hi, hi - q
    if lane == 1:
        return hi - q, lo
    if lane == 2:
        return lo, lo + q
    return lo + q, hi
