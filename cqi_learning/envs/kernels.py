"""Numba kernels holding the dynamics of every cqi_learning environment.

There is exactly one implementation of each environment's dynamics: the ``@njit`` functions in
this module. The gymnasium classes (:mod:`cqi_learning.envs.robot_navigation`,
:mod:`cqi_learning.envs.vehicle_intersection`) are thin wrappers that call them, and fast
training loops call them directly from their own ``@njit`` code. All state lives in plain numpy
arrays owned by the caller; the kernels never allocate in ``step``.

Random numbers
--------------
Kernels draw from an explicit generator state, a ``uint64[1]`` array made by
:func:`rng_new` (Python) or re-seeded in place by :func:`rng_seed` (njit). The generator is
SplitMix64 (Steele, Lea & Flood 2014): the state is a counter advanced by a fixed odd constant and
each output is a bijective mix of the counter. It is *not* numba's global ``np.random``, so two
environments never share a stream and the result does not depend on which thread runs.

Seeding contract: ``rng_new(s)`` gives the same stream as a gymnasium environment after
``env.reset(seed=s)`` — the environment's kernel generator *is* ``rng_new(s)``, and a later
``env.reset()`` without a seed keeps drawing from it (the next episode of the same stream). So::

    rng = rng_new(7); state = robot_nav_new_state(); robot_nav_reset(state, rng, False)

followed by the same actions reproduces, bit for bit, the observations and rewards of
``gymnasium.make("RobotNavigationA-v0").reset(seed=7)`` followed by the same actions. When
``reset()`` is first called without any seed, the environment seeds its kernel generator with an
integer drawn from ``self.np_random`` (itself seeded by gymnasium).

- ``rng_new(seed: int) -> uint64[1]``                 Python; seed is any int (taken mod 2**64).
- ``rng_seed(rng, seed: int) -> None``                njit; re-seed in place.
- ``rng_random(rng) -> float``                        njit; uniform in [0, 1), 53-bit resolution.
- ``rng_integers(rng, low: int, high: int) -> int``   njit; uniform in [low, high) (high > low).

Robot Navigation (thesis section 7.1)
-------------------------------------
A 10 x 10 field (``RN_SIDE``), goal at (9, 9) reached when the distance is < 1
(``RN_GOAL_RADIUS``), a hole of radius 2 (``RN_HOLE_RADIUS``) at (4.5, 4.5) or, with
``random_hole``, uniform in [3, 6)^2. The start is uniform in [0, 2)^2, redrawn while inside the
hole. Actions: 0 = unit step straight toward the goal; 1 = unit step perpendicular to the
agent-goal line, to the *right* (the goal direction rotated 90 degrees clockwise, in a y-up frame
as seen facing the goal); 2 = to the *left* (rotated counter-clockwise). After the move: inside
the hole (distance < 2) or outside the field (x or y < 0 or > 10) gives reward -100 and
termination; else within the goal radius gives 0 and termination; else -1.

State array ``float64[RN_STATE_SIZE]``: ``[agent_x, agent_y, hole_x, hole_y, steps]``
(indices ``RN_X, RN_Y, RN_HX, RN_HY, RN_STEPS``; ``steps`` counts steps since reset, so a caller
can truncate at its own limit).

- ``robot_nav_new_state() -> float64[5]``                          njit (callable from Python).
- ``robot_nav_reset(state, rng, random_hole: bool) -> None``       njit; draws hole and start.
- ``robot_nav_step(state, action: int) -> (reward: float, terminated: bool)``  njit; no RNG.
- ``robot_nav_obs_a(state, out: float64[4]) -> None``              njit; state A.
- ``robot_nav_obs_b(state, out: float64[5]) -> None``              njit; state B.
- ``robot_nav_bounds_a() / robot_nav_bounds_b() -> (low, high)``   Python; the declared bounds.

State A = ``[angle to goal, distance to goal, angle to hole, distance to hole]``. An angle is
``atan2(dy, dx)`` of the vector from the agent to the target: radians, counter-clockwise from the
+x axis, in [-pi, pi] (0 = target straight along +x, pi/2 = along +y). Bounds: angles
[-pi, pi], distances [0, 10*sqrt(2)] (a position one step outside the field is still within).
State B = ``[agent_x, agent_y, hole_x, hole_y, past]``, ``past`` = 1.0 when the agent is closer
to the goal than the hole centre is, else 0.0. Bounds: positions [0, 10], past [0, 1]. On the
terminating step after leaving the field the agent coordinates in state B are clipped to [0, 10]
(the state array keeps the true position).

Vehicle Intersection (thesis section 7.2, Appendix C)
-----------------------------------------------------
Settings are packed by :func:`vi_make_params` (Python, validates every setting and raises
``ValueError`` naming the bad one) into a ``float64`` parameter vector; the state is an
``int64`` vector made by :func:`vi_new_state`. See
:mod:`cqi_learning.envs.vehicle_intersection` for the rules in prose.

- ``vi_make_params(**settings) -> float64[...]``    Python; keyword names and defaults as in
  Appendix C.8, except ``vehicle_colors`` (rendering only, taken by the gymnasium class).
- ``vi_new_state(params) -> int64[...]``            njit.
- ``vi_reset(state, params, rng) -> None``          njit.
- ``vi_step(state, params, rng, action: int) -> (reward: float, terminated: bool)``  njit.
- ``vi_obs(state, params, out: float64[4 + 4*V]) -> None``  njit.
- ``vi_obs_size(params) -> int``, ``vi_n_actions(params) -> int``  njit.
- ``vi_bounds(params) -> (low, high)``              Python; the declared observation bounds.

Observation: ``[light L, light U, light R, light D]`` (1 green, 0 red) followed by ``V`` vehicle
slots ``[approach 0-3 (L, U, R, D), front position 0..road_length+1, remaining length,
turn signal (-1 left, 0 straight, 1 right)]``, vehicles sorted by front position (then approach),
empty slots all zero.

Invalid actions raise ``ValueError`` inside the kernels (one comparison per step).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cqi_learning.envs.vi_action_sets import resolve_action_set

__all__ = [
    "RN_GOAL_RADIUS",
    "RN_GOAL_X",
    "RN_GOAL_Y",
    "RN_HOLE_RADIUS",
    "RN_HX",
    "RN_HY",
    "RN_N_ACTIONS",
    "RN_OBS_A_SIZE",
    "RN_OBS_B_SIZE",
    "RN_SIDE",
    "RN_STATE_SIZE",
    "RN_STEPS",
    "RN_X",
    "RN_Y",
    "TURN_LEFT",
    "TURN_RIGHT",
    "TURN_STRAIGHT",
    "VEH_FIELDS",
    "VEH_LANE",
    "VEH_LEN",
    "VEH_POS",
    "VEH_TURN",
    "VEH_TYPE",
    "VI_INTERSECTION",
    "VI_N_ACTIONS",
    "VP_ACTION_SET",
    "VP_COLLISION_PENALTY",
    "VP_LIGHTS_INIT",
    "VP_MAX_LENGTH",
    "VP_MAX_VEHICLES",
    "VP_N_TYPES",
    "VP_P_LEFT",
    "VP_P_RIGHT",
    "VP_P_STRAIGHT",
    "VP_ROAD_LENGTH",
    "VP_SPAWN_MAX",
    "VP_SPAWN_MIN",
    "VP_SPEED",
    "VP_TO_SPAWN",
    "VP_TYPES",
    "VP_TYPE_FIELDS",
    "VP_USE_TURNS",
    "VP_WAITING_PENALTY",
    "VS_COLLISION",
    "VS_EXITED",
    "VS_LIGHTS",
    "VS_N",
    "VS_REMAINING",
    "VS_STEPS",
    "VS_TIMER",
    "VS_TURNING",
    "VS_VEH",
    "VS_WAITING",
    "rng_integers",
    "rng_new",
    "rng_random",
    "rng_seed",
    "robot_nav_bounds_a",
    "robot_nav_bounds_b",
    "robot_nav_new_state",
    "robot_nav_obs_a",
    "robot_nav_obs_b",
    "robot_nav_reset",
    "robot_nav_step",
    "vi_bounds",
    "vi_make_params",
    "vi_n_actions",
    "vi_new_state",
    "vi_obs",
    "vi_obs_size",
    "vi_reset",
    "vi_step",
]

# --------------------------------------------------------------------------------------------
# Random numbers: SplitMix64 on an explicit uint64[1] state.
# --------------------------------------------------------------------------------------------
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_INV_2_53 = 1.0 / 9007199254740992.0


def rng_new(seed: int) -> np.ndarray:
    """A new generator state seeded with ``seed`` (any Python int; taken modulo 2**64)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int, got {type(seed).__name__}")
    return np.array([int(seed) % (1 << 64)], dtype=np.uint64)


@njit(cache=True)
def rng_seed(rng, seed):
    """Re-seed ``rng`` in place (``seed`` a non-negative int)."""
    rng[0] = np.uint64(seed)


@njit(cache=True, inline="always")
def _next_u64(rng):
    z = rng[0] + _GOLDEN
    rng[0] = z
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    return z ^ (z >> _S31)


@njit(cache=True)
def rng_random(rng):
    """Uniform float in [0, 1)."""
    return float(_next_u64(rng) >> _S11) * _INV_2_53


@njit(cache=True)
def rng_integers(rng, low, high):
    """Uniform int in [low, high); requires high > low."""
    return low + int(math.floor(rng_random(rng) * (high - low)))


# --------------------------------------------------------------------------------------------
# Robot Navigation
# --------------------------------------------------------------------------------------------
RN_SIDE = 10.0
RN_GOAL_X = 9.0
RN_GOAL_Y = 9.0
RN_GOAL_RADIUS = 1.0
RN_HOLE_RADIUS = 2.0
RN_HOLE_FIXED = 4.5
RN_HOLE_RANDOM_LOW = 3.0
RN_HOLE_RANDOM_SPAN = 3.0
RN_START_SPAN = 2.0
RN_MAX_DIST = RN_SIDE * math.sqrt(2.0)

RN_X = 0
RN_Y = 1
RN_HX = 2
RN_HY = 3
RN_STEPS = 4
RN_STATE_SIZE = 5
RN_OBS_A_SIZE = 4
RN_OBS_B_SIZE = 5
RN_N_ACTIONS = 3


@njit(cache=True)
def robot_nav_new_state():
    """A zeroed Robot Navigation state array (call :func:`robot_nav_reset` before stepping)."""
    return np.zeros(RN_STATE_SIZE, dtype=np.float64)


@njit(cache=True)
def robot_nav_reset(state, rng, random_hole):
    """Start a new episode in ``state``: place the hole, then draw a start outside it."""
    if random_hole:
        state[RN_HX] = RN_HOLE_RANDOM_LOW + rng_random(rng) * RN_HOLE_RANDOM_SPAN
        state[RN_HY] = RN_HOLE_RANDOM_LOW + rng_random(rng) * RN_HOLE_RANDOM_SPAN
    else:
        state[RN_HX] = RN_HOLE_FIXED
        state[RN_HY] = RN_HOLE_FIXED
    while True:
        x = rng_random(rng) * RN_START_SPAN
        y = rng_random(rng) * RN_START_SPAN
        if math.hypot(x - state[RN_HX], y - state[RN_HY]) >= RN_HOLE_RADIUS:
            break
    state[RN_X] = x
    state[RN_Y] = y
    state[RN_STEPS] = 0.0


@njit(cache=True)
def robot_nav_step(state, action):
    """Apply ``action`` (0 toward goal, 1 right, 2 left); return ``(reward, terminated)``."""
    dx = RN_GOAL_X - state[RN_X]
    dy = RN_GOAL_Y - state[RN_Y]
    n = math.hypot(dx, dy)
    ux = dx / n
    uy = dy / n
    if action == 0:
        state[RN_X] += ux
        state[RN_Y] += uy
    elif action == 1:
        state[RN_X] += uy
        state[RN_Y] -= ux
    elif action == 2:
        state[RN_X] -= uy
        state[RN_Y] += ux
    else:
        raise ValueError("robot navigation action must be 0, 1 or 2")
    state[RN_STEPS] += 1.0
    x = state[RN_X]
    y = state[RN_Y]
    if (
        math.hypot(x - state[RN_HX], y - state[RN_HY]) < RN_HOLE_RADIUS
        or x < 0.0
        or y < 0.0
        or x > RN_SIDE
        or y > RN_SIDE
    ):
        return -100.0, True
    if math.hypot(x - RN_GOAL_X, y - RN_GOAL_Y) < RN_GOAL_RADIUS:
        return 0.0, True
    return -1.0, False


@njit(cache=True)
def robot_nav_obs_a(state, out):
    """Write state A ``[angle to goal, distance to goal, angle to hole, distance to hole]``."""
    gx = RN_GOAL_X - state[RN_X]
    gy = RN_GOAL_Y - state[RN_Y]
    hx = state[RN_HX] - state[RN_X]
    hy = state[RN_HY] - state[RN_Y]
    out[0] = math.atan2(gy, gx)
    out[1] = math.hypot(gx, gy)
    out[2] = math.atan2(hy, hx)
    out[3] = math.hypot(hx, hy)


@njit(cache=True)
def robot_nav_obs_b(state, out):
    """Write state B ``[agent x, agent y, hole x, hole y, past]`` (positions clipped to the field)."""
    x = state[RN_X]
    y = state[RN_Y]
    out[0] = min(max(x, 0.0), RN_SIDE)
    out[1] = min(max(y, 0.0), RN_SIDE)
    out[2] = state[RN_HX]
    out[3] = state[RN_HY]
    d_agent = math.hypot(x - RN_GOAL_X, y - RN_GOAL_Y)
    d_hole = math.hypot(state[RN_HX] - RN_GOAL_X, state[RN_HY] - RN_GOAL_Y)
    out[4] = 1.0 if d_agent < d_hole else 0.0


def robot_nav_bounds_a() -> tuple[np.ndarray, np.ndarray]:
    """Declared (low, high) bounds of state A."""
    low = np.array([-math.pi, 0.0, -math.pi, 0.0])
    high = np.array([math.pi, RN_MAX_DIST, math.pi, RN_MAX_DIST])
    return low, high


def robot_nav_bounds_b() -> tuple[np.ndarray, np.ndarray]:
    """Declared (low, high) bounds of state B."""
    low = np.zeros(RN_OBS_B_SIZE)
    high = np.array([RN_SIDE, RN_SIDE, RN_SIDE, RN_SIDE, 1.0])
    return low, high


# --------------------------------------------------------------------------------------------
# Vehicle Intersection
# --------------------------------------------------------------------------------------------
# Parameter vector (float64) indices.
VP_ACTION_SET = 0
VP_ROAD_LENGTH = 1
VP_USE_TURNS = 2
VP_P_LEFT = 3
VP_P_STRAIGHT = 4
VP_P_RIGHT = 5
VP_MAX_VEHICLES = 6
VP_SPEED = 7
VP_SPAWN_MIN = 8
VP_SPAWN_MAX = 9
VP_TO_SPAWN = 10
VP_LIGHTS_INIT = 11  # 4 entries
VP_WAITING_PENALTY = 15
VP_COLLISION_PENALTY = 16
VP_N_TYPES = 17
VP_MAX_LENGTH = 18
VP_TYPES = 20  # then (length min, length max, probability) per vehicle type
VP_TYPE_FIELDS = 3

# State vector (int64) indices.
VS_LIGHTS = 0  # 4 entries: L, U, R, D
VS_TIMER = 4  # steps until the next spawn attempt
VS_REMAINING = 5  # vehicles still to spawn this episode
VS_N = 6  # vehicles on the map
VS_COLLISION = 7
VS_STEPS = 8
VS_EXITED = 9  # vehicles that left the intersection safely this episode
VS_TURNING = 10  # 4 entries: 1 + vehicle type of a left turn in progress from that approach, else 0
VS_WAITING = 14  # vehicles that waited during the last step
VS_FREE = 16  # 4 scratch entries (first free position behind the last vehicle of each lane)
VS_GRID = 20  # 4 scratch entries (occupancy of the 2 x 2 intersection cells)
VS_VEH = 24  # vehicle rows start here
VEH_FIELDS = 5  # lane, front position, remaining length, turn signal, vehicle type
VEH_LANE = 0
VEH_POS = 1
VEH_LEN = 2
VEH_TURN = 3
VEH_TYPE = 4

VI_INTERSECTION = 2  # intersection length (cells 1 and 0 of every approach)
VI_N_ACTIONS = (3, 5, 5, 9, 17)  # by action-set id

TURN_LEFT = -1
TURN_STRAIGHT = 0
TURN_RIGHT = 1

_FAR = -(1 << 40)


def vi_make_params(
    action_set="ToggleRoad",
    road_length: int = 14,
    use_turn_signals: bool = True,
    turn_signal_dist=(0.33, 0.34, 0.33),
    max_vehicles_on_map: int = 8,
    vehicle_types=None,
    vehicle_dist=(0.4, 0.35, 0.25),
    vehicle_speed: int = 1,
    spawn_interval=(2, 7),
    vehicles_to_spawn_per_episode: int = 10,
    lights_init=(1, 1, 1, 1),
    waiting_penalty: float = -1.0,
    collision_penalty: float = -1000.0,
) -> np.ndarray:
    """Validate the Vehicle Intersection settings and pack them for the kernels.

    Defaults are Appendix C.8's. ``vehicle_types`` maps a name to ``(length min, length max)``
    (default car (4, 4), van (6, 6), truck (8, 12)); ``action_set`` is an
    :class:`~cqi_learning.envs.vi_action_sets.ActionSet`, its class or its name.
    """
    aset = resolve_action_set(action_set)
    if vehicle_types is None:
        vehicle_types = {"car": (4, 4), "van": (6, 6), "truck": (8, 12)}
    types = list(dict(vehicle_types).items())
    if not types:
        raise ValueError("vehicle_types must name at least one vehicle type")
    for name, bounds in types:
        if len(bounds) != 2 or int(bounds[0]) != bounds[0] or int(bounds[1]) != bounds[1]:
            raise ValueError(f"vehicle_types[{name!r}] must be (length min, length max) integers")
        if not 1 <= bounds[0] <= bounds[1]:
            raise ValueError(
                f"vehicle_types[{name!r}]: need 1 <= length min <= length max, got {bounds}"
            )
    max_len = max(int(b[1]) for _, b in types)
    _check_int("road_length", road_length, 1)
    if road_length <= max_len:
        raise ValueError(
            f"road_length ({road_length}) must be longer than the longest vehicle ({max_len})"
        )
    dist = _check_dist("vehicle_dist", vehicle_dist, len(types))
    tdist = _check_dist("turn_signal_dist", turn_signal_dist, 3)
    _check_int("max_vehicles_on_map", max_vehicles_on_map, 1)
    _check_int("vehicle_speed", vehicle_speed, 1)
    if len(spawn_interval) != 2:
        raise ValueError("spawn_interval must be (minimum, maximum)")
    _check_int("spawn_interval minimum", spawn_interval[0], 1)
    _check_int("spawn_interval maximum", spawn_interval[1], int(spawn_interval[0]))
    _check_int("vehicles_to_spawn_per_episode", vehicles_to_spawn_per_episode, 1)
    if len(lights_init) != 4 or any(v not in (0, 1, True, False) for v in lights_init):
        raise ValueError(f"lights_init must be 4 values of 0 (red) or 1 (green), got {lights_init}")
    for name, value in (("waiting_penalty", waiting_penalty), ("collision_penalty", collision_penalty)):
        if not math.isfinite(float(value)):
            raise ValueError(f"{name} must be a finite number, got {value}")

    p = np.zeros(VP_TYPES + VP_TYPE_FIELDS * len(types), dtype=np.float64)
    p[VP_ACTION_SET] = aset.set_id
    p[VP_ROAD_LENGTH] = road_length
    p[VP_USE_TURNS] = 1.0 if use_turn_signals else 0.0
    p[VP_P_LEFT : VP_P_RIGHT + 1] = tdist
    p[VP_MAX_VEHICLES] = max_vehicles_on_map
    p[VP_SPEED] = vehicle_speed
    p[VP_SPAWN_MIN] = spawn_interval[0]
    p[VP_SPAWN_MAX] = spawn_interval[1]
    p[VP_TO_SPAWN] = vehicles_to_spawn_per_episode
    p[VP_LIGHTS_INIT : VP_LIGHTS_INIT + 4] = [1 if v else 0 for v in lights_init]
    p[VP_WAITING_PENALTY] = waiting_penalty
    p[VP_COLLISION_PENALTY] = collision_penalty
    p[VP_N_TYPES] = len(types)
    p[VP_MAX_LENGTH] = max_len
    for i, (_, (lo, hi)) in enumerate(types):
        b = VP_TYPES + VP_TYPE_FIELDS * i
        p[b] = lo
        p[b + 1] = hi
        p[b + 2] = dist[i]
    return p


def _check_int(name: str, value, minimum: int) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")


def _check_dist(name: str, values, size: int) -> np.ndarray:
    arr = np.asarray(values, dtype=np.float64)
    if arr.shape != (size,):
        raise ValueError(f"{name} must have {size} probabilities, got {values!r}")
    if (arr < 0).any() or not math.isclose(float(arr.sum()), 1.0, abs_tol=1e-9):
        raise ValueError(f"{name} must be non-negative and sum to 1, got {values!r}")
    return arr


def vi_bounds(params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Declared (low, high) bounds of the observation for these parameters."""
    v = int(params[VP_MAX_VEHICLES])
    road = int(params[VP_ROAD_LENGTH])
    low = np.array([0.0] * 4 + [0.0, 0.0, 0.0, -1.0] * v)
    high = np.array([1.0] * 4 + [3.0, road + VI_INTERSECTION - 1.0, params[VP_MAX_LENGTH], 1.0] * v)
    return low, high


@njit(cache=True)
def vi_obs_size(params):
    """Length of the observation: 4 + 4 * max_vehicles_on_map."""
    return 4 + 4 * int(params[VP_MAX_VEHICLES])


@njit(cache=True)
def vi_n_actions(params):
    """Number of actions of the configured action set."""
    sid = int(params[VP_ACTION_SET])
    if sid == 0:
        return 3
    if sid == 1 or sid == 2:
        return 5
    if sid == 3:
        return 9
    return 17


@njit(cache=True)
def vi_new_state(params):
    """A zeroed state vector for these parameters (call :func:`vi_reset` before stepping)."""
    return np.zeros(VS_VEH + VEH_FIELDS * int(params[VP_MAX_VEHICLES]), dtype=np.int64)


@njit(cache=True)
def vi_reset(state, params, rng):
    """Start a new episode: initial lights, no vehicles, first spawn timer drawn."""
    state[:] = 0
    for i in range(4):
        state[VS_LIGHTS + i] = int(params[VP_LIGHTS_INIT + i])
    state[VS_TIMER] = rng_integers(rng, int(params[VP_SPAWN_MIN]), int(params[VP_SPAWN_MAX]) + 1)
    state[VS_REMAINING] = int(params[VP_TO_SPAWN])


@njit(cache=True, inline="always")
def _cell(lane, q):
    # Intersection cell (row * 2 + col; row 0 = north, col 0 = west) holding position q (0 or 1)
    # of an approach: eastbound (from the left) drives in the south row, southbound in the west
    # column, westbound in the north row, northbound in the east column; q = 1 is entered first.
    if lane == 0:
        return 3 - q
    if lane == 1:
        return 2 - 2 * q
    if lane == 2:
        return q
    return 2 * q + 1


@njit(cache=True)
def _vi_sort(state, n):
    # Insertion sort of the vehicle rows by (front position, lane).
    for i in range(1, n):
        j = i
        while j > 0:
            a = VS_VEH + VEH_FIELDS * (j - 1)
            b = a + VEH_FIELDS
            ka = state[a + VEH_POS] * 4 + state[a + VEH_LANE]
            kb = state[b + VEH_POS] * 4 + state[b + VEH_LANE]
            if ka <= kb:
                break
            for f in range(VEH_FIELDS):
                t = state[a + f]
                state[a + f] = state[b + f]
                state[b + f] = t
            j -= 1


@njit(cache=True)
def _vi_apply_action(state, set_id, action):
    if action == 0:
        return
    if set_id == 0:  # ToggleRoad
        if action == 1:
            state[VS_LIGHTS + 1] ^= 1
            state[VS_LIGHTS + 3] ^= 1
        else:
            state[VS_LIGHTS + 0] ^= 1
            state[VS_LIGHTS + 2] ^= 1
    elif set_id == 1:  # SetByRoad
        value = 1 if action == 1 or action == 3 else 0
        if action <= 2:
            state[VS_LIGHTS + 1] = value
            state[VS_LIGHTS + 3] = value
        else:
            state[VS_LIGHTS + 0] = value
            state[VS_LIGHTS + 2] = value
    elif set_id == 2:  # ToggleLight
        state[VS_LIGHTS + action - 1] ^= 1
    elif set_id == 3:  # SetByLight
        state[VS_LIGHTS + (action - 1) // 2] = 1 if (action - 1) % 2 == 0 else 0
    else:  # SetExplicitly
        k = action - 1
        for i in range(4):
            state[VS_LIGHTS + i] = (k >> (3 - i)) & 1


@njit(cache=True)
def _vi_spawn(state, params, rng):
    road = int(params[VP_ROAD_LENGTH])
    spawn_pos = road + VI_INTERSECTION - 1
    n = state[VS_N]
    if not (state[VS_TIMER] <= 0 and state[VS_REMAINING] > 0 and n < int(params[VP_MAX_VEHICLES])):
        state[VS_TIMER] -= 1
        return
    # A lane is open when the spawn cell is free (every vehicle in it ends before it).
    open0 = True
    open1 = True
    open2 = True
    open3 = True
    for i in range(n):
        b = VS_VEH + VEH_FIELDS * i
        if state[b + VEH_POS] + state[b + VEH_LEN] > spawn_pos:
            lane = state[b + VEH_LANE]
            if lane == 0:
                open0 = False
            elif lane == 1:
                open1 = False
            elif lane == 2:
                open2 = False
            else:
                open3 = False
    n_open = int(open0) + int(open1) + int(open2) + int(open3)
    if n_open == 0:
        return
    k = rng_integers(rng, 0, n_open)
    lane = -1
    for cand in range(4):
        is_open = (open0, open1, open2, open3)[cand]
        if is_open:
            if k == 0:
                lane = cand
                break
            k -= 1
    n_types = int(params[VP_N_TYPES])
    u = rng_random(rng)
    vtype = n_types - 1
    acc = 0.0
    for t in range(n_types):
        acc += params[VP_TYPES + VP_TYPE_FIELDS * t + 2]
        if u < acc:
            vtype = t
            break
    tb = VP_TYPES + VP_TYPE_FIELDS * vtype
    length = rng_integers(rng, int(params[tb]), int(params[tb + 1]) + 1)
    turn = TURN_STRAIGHT
    if params[VP_USE_TURNS] > 0.5:
        u = rng_random(rng)
        if u < params[VP_P_LEFT]:
            turn = TURN_LEFT
        elif u < params[VP_P_LEFT] + params[VP_P_STRAIGHT]:
            turn = TURN_STRAIGHT
        else:
            turn = TURN_RIGHT
    b = VS_VEH + VEH_FIELDS * n
    state[b + VEH_LANE] = lane
    state[b + VEH_POS] = spawn_pos
    state[b + VEH_LEN] = length
    state[b + VEH_TURN] = turn
    state[b + VEH_TYPE] = vtype
    state[VS_N] = n + 1
    _vi_sort(state, n + 1)
    state[VS_REMAINING] -= 1
    state[VS_TIMER] = rng_integers(rng, int(params[VP_SPAWN_MIN]), int(params[VP_SPAWN_MAX]) + 1)


@njit(cache=True)
def vi_step(state, params, rng, action):
    """Advance one time step: vehicles move, collisions are checked, a vehicle may spawn, then
    the lights change according to ``action``. Returns ``(reward, terminated)``."""
    set_id = int(params[VP_ACTION_SET])
    if action < 0 or action >= vi_n_actions(params):
        raise ValueError("vehicle intersection action out of range for the action set")
    speed = int(params[VP_SPEED])
    n = state[VS_N]
    for lane in range(4):
        state[VS_TURNING + lane] = 0
        state[VS_FREE + lane] = _FAR
        state[VS_GRID + lane] = 0

    # 1. Vehicles move, nearest to the intersection exit first, so that the vehicle ahead in the
    #    same lane has already moved when its follower does.
    waiting = 0
    for i in range(n):
        b = VS_VEH + VEH_FIELDS * i
        lane = state[b + VEH_LANE]
        pos = state[b + VEH_POS]
        length = state[b + VEH_LEN]
        turn = state[b + VEH_TURN]
        desired = pos - speed
        new = desired
        if pos >= VI_INTERSECTION and state[VS_LIGHTS + lane] == 0 and new < VI_INTERSECTION:
            new = VI_INTERSECTION  # red light: stop at the line
        if new < state[VS_FREE + lane]:
            new = state[VS_FREE + lane]  # blocked by the vehicle ahead
        if new > desired:
            waiting += 1
        if turn == TURN_RIGHT:
            if new < 1:  # turns out of the first intersection cell
                length += new - 1
                new = 1
        elif new < 0:  # passes the last intersection cell
            if turn == TURN_LEFT:
                state[VS_TURNING + lane] = state[b + VEH_TYPE] + 1
            length += new
            new = 0
        state[b + VEH_POS] = new
        state[b + VEH_LEN] = length
        state[VS_FREE + lane] = new + length if length > 0 else _FAR

    # Remove vehicles that have left, keep the rest sorted.
    kept = 0
    for i in range(n):
        b = VS_VEH + VEH_FIELDS * i
        if state[b + VEH_LEN] > 0:
            if kept != i:
                d = VS_VEH + VEH_FIELDS * kept
                for f in range(VEH_FIELDS):
                    state[d + f] = state[b + f]
            kept += 1
        else:
            state[VS_EXITED] += 1
    for i in range(kept, n):
        b = VS_VEH + VEH_FIELDS * i
        for f in range(VEH_FIELDS):
            state[b + f] = 0
    n = kept
    state[VS_N] = n
    _vi_sort(state, n)

    # 2. Collisions: two vehicles in one intersection cell. A left turn in progress also
    #    occupies the cell where it crosses the opposite approach's lane.
    for i in range(n):
        b = VS_VEH + VEH_FIELDS * i
        pos = state[b + VEH_POS]
        if pos < VI_INTERSECTION:
            last = pos + state[b + VEH_LEN] - 1
            if last > 1:
                last = 1
            for q in range(pos, last + 1):
                state[VS_GRID + _cell(state[b + VEH_LANE], q)] += 1
    for lane in range(4):
        if state[VS_TURNING + lane]:
            state[VS_GRID + _cell((lane + 2) % 4, 1)] += 1
    collision = False
    for c in range(4):
        if state[VS_GRID + c] > 1:
            collision = True
    state[VS_COLLISION] = 1 if collision else 0

    # 3. Spawning, 4. lights change.
    _vi_spawn(state, params, rng)
    _vi_apply_action(state, set_id, action)
    state[VS_STEPS] += 1
    state[VS_WAITING] = waiting

    reward = waiting * params[VP_WAITING_PENALTY]
    if collision:
        reward += params[VP_COLLISION_PENALTY]
    done = collision or (state[VS_REMAINING] <= 0 and state[VS_N] == 0)
    return reward, done


@njit(cache=True)
def vi_obs(state, params, out):
    """Write the observation ``[lights L, U, R, D] + V x [lane, position, length, turn]``."""
    for i in range(4):
        out[i] = state[VS_LIGHTS + i]
    n = state[VS_N]
    v = int(params[VP_MAX_VEHICLES])
    for i in range(v):
        o = 4 + 4 * i
        if i < n:
            b = VS_VEH + VEH_FIELDS * i
            out[o] = state[b + VEH_LANE]
            out[o + 1] = state[b + VEH_POS]
            out[o + 2] = state[b + VEH_LEN]
            out[o + 3] = state[b + VEH_TURN]
        else:
            out[o] = 0.0
            out[o + 1] = 0.0
            out[o + 2] = 0.0
            out[o + 3] = 0.0
