"""Taxi (thesis section 6.1) through gymnasium, and the 19 human-defined conditions of Figure 6.3.

The thesis used OpenAI Gym's ``Taxi-v2``. Gymnasium 1.x registers only ``Taxi-v4`` (its
``Taxi-v3`` is gone); v4 has the same map, the same 500 states and 6 actions, the same rewards
(-1 a step, +20 for a correct drop-off, -10 for an illegal pick-up or drop-off) and is
deterministic with its default ``is_rainy=False, fickle_passenger=False``. :data:`TAXI_ENV_ID`
is the id used (``Taxi-v4``, or ``Taxi-v3`` on an older gymnasium that still has it).

States are gymnasium's integers ``((row * 5 + col) * 5 + passenger) * 4 + destination`` with
passenger 0-3 = waiting at R, G, Y, B and 4 = in the taxi; rows grow downwards ("above" means a
smaller row). Actions: 0 south, 1 north, 2 east, 3 west, 4 pick-up, 5 drop-off.

Condition definitions (the thesis names them but does not define them; these are the readings
used here). "The passenger's position" is its waiting location, or the taxi's cell when it is in
the taxi (so no "passenger is above/below/left/right" condition holds then); "Taxi is at passenger
location" holds only for a waiting passenger. An *obstacle between* the taxi and a target is a wall segment (``|`` in the map)
between the taxi's column and the target's column in any row from the taxi's row to the target's
row — so states 283 and 183, which the thesis says share every condition, do. The *immediate
left / right* obstacles are the wall characters beside the taxi's cell, the map border included.
With these, the 500 states fall into 360 distinct condition profiles (the thesis reports 370 with
its own, unpublished, definitions).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "TAXI_ACTIONS",
    "TAXI_CONDITIONS",
    "TAXI_ENV_ID",
    "TAXI_LOCATIONS",
    "TAXI_MAP",
    "TaxiCondition",
    "TaxiTables",
    "make_taxi",
    "taxi_condition_profile",
    "taxi_decode",
    "taxi_encode",
    "taxi_feature_matrix",
    "taxi_tables",
]

TAXI_MAP = (
    "+---------+",
    "|R: | : :G|",
    "| : | : : |",
    "| : : : : |",
    "| | : | : |",
    "|Y| : |B: |",
    "+---------+",
)
TAXI_LOCATIONS = ((0, 0), (0, 4), (4, 0), (4, 3))  # R, G, Y, B as (row, col)
TAXI_ACTIONS = ("south", "north", "east", "west", "pickup", "dropoff")
N_STATES = 500
N_ACTIONS = 6


def _taxi_env_id() -> str:
    try:
        from gymnasium.envs.registration import registry
    except ImportError:  # pragma: no cover - gymnasium is part of the learn extra
        return "Taxi-v4"
    for env_id in ("Taxi-v4", "Taxi-v3"):
        if env_id in registry:
            return env_id
    raise RuntimeError("this gymnasium has neither Taxi-v4 nor Taxi-v3 registered")


TAXI_ENV_ID = _taxi_env_id()


def make_taxi(**kwargs):
    """``gymnasium.make(TAXI_ENV_ID, **kwargs)``."""
    import gymnasium as gym

    return gym.make(TAXI_ENV_ID, **kwargs)


def taxi_encode(row: int, col: int, passenger: int, destination: int) -> int:
    """Gymnasium's state number of (taxi row, taxi col, passenger index, destination index)."""
    return ((row * 5 + col) * 5 + passenger) * 4 + destination


def taxi_decode(state: int) -> tuple[int, int, int, int]:
    """(taxi row, taxi col, passenger index, destination index) of a state number."""
    if not 0 <= int(state) < N_STATES:
        raise ValueError(f"taxi state must be in 0..{N_STATES - 1}, got {state}")
    s = int(state)
    return s // 100, (s // 20) % 5, (s // 4) % 5, s % 4


def _wall_left(row: int, col: int) -> bool:
    return TAXI_MAP[row + 1][2 * col] == "|"


def _wall_right(row: int, col: int) -> bool:
    return TAXI_MAP[row + 1][2 * col + 2] == "|"


def _wall_between(row: int, col: int, target_row: int, target_col: int) -> bool:
    lo, hi = sorted((col, target_col))
    for r in range(min(row, target_row), max(row, target_row) + 1):
        for c in range(lo, hi):
            if TAXI_MAP[r + 1][2 * c + 2] == "|":
                return True
    return False


def _passenger_pos(row: int, col: int, passenger: int) -> tuple[int, int]:
    return (row, col) if passenger == 4 else TAXI_LOCATIONS[passenger]


@dataclass(frozen=True)
class TaxiCondition:
    """A named boolean condition on a decoded Taxi state ``fn(row, col, passenger, dest)``."""

    name: str
    fn: Callable[[int, int, int, int], bool]

    def __call__(self, state: int) -> bool:
        return bool(self.fn(*taxi_decode(state)))


def _dest(d: int) -> tuple[int, int]:
    return TAXI_LOCATIONS[d]


TAXI_CONDITIONS: tuple[TaxiCondition, ...] = (
    TaxiCondition("Taxi is at goal location", lambda r, c, p, d: (r, c) == _dest(d)),
    TaxiCondition("Destination is above the taxi", lambda r, c, p, d: _dest(d)[0] < r),
    TaxiCondition("Destination is right of the taxi", lambda r, c, p, d: _dest(d)[1] > c),
    TaxiCondition("Destination is below the taxi", lambda r, c, p, d: _dest(d)[0] > r),
    TaxiCondition("Destination is left of the taxi", lambda r, c, p, d: _dest(d)[1] < c),
    TaxiCondition(
        "There is an obstacle between taxi and destination",
        lambda r, c, p, d: _wall_between(r, c, *_dest(d)),
    ),
    TaxiCondition(
        "Taxi is at passenger location", lambda r, c, p, d: p < 4 and (r, c) == TAXI_LOCATIONS[p]
    ),
    TaxiCondition("Passenger is in taxi", lambda r, c, p, d: p == 4),
    TaxiCondition("Passenger is below taxi", lambda r, c, p, d: _passenger_pos(r, c, p)[0] > r),
    TaxiCondition("Passenger is above taxi", lambda r, c, p, d: _passenger_pos(r, c, p)[0] < r),
    TaxiCondition("Passenger is right of taxi", lambda r, c, p, d: _passenger_pos(r, c, p)[1] > c),
    TaxiCondition("Passenger is left of taxi", lambda r, c, p, d: _passenger_pos(r, c, p)[1] < c),
    TaxiCondition("Taxi is on right edge of environment", lambda r, c, p, d: c == 4),
    TaxiCondition("Taxi is on left edge of environment", lambda r, c, p, d: c == 0),
    TaxiCondition("Taxi is on bottom edge of environment", lambda r, c, p, d: r == 4),
    TaxiCondition("Taxi is on top edge of environment", lambda r, c, p, d: r == 0),
    TaxiCondition(
        "There is an obstacle between taxi and passenger",
        lambda r, c, p, d: _wall_between(r, c, *_passenger_pos(r, c, p)),
    ),
    TaxiCondition("There is an obstacle on taxi's immediate left", lambda r, c, p, d: _wall_left(r, c)),
    TaxiCondition(
        "There is an obstacle on taxi's immediate right", lambda r, c, p, d: _wall_right(r, c)
    ),
)


def taxi_condition_profile(state: int) -> np.ndarray:
    """The 19 conditions of Figure 6.3 evaluated on one state (bool vector)."""
    decoded = taxi_decode(state)
    return np.array([bool(cond.fn(*decoded)) for cond in TAXI_CONDITIONS], dtype=bool)


def taxi_feature_matrix(conditions=TAXI_CONDITIONS) -> np.ndarray:
    """``bool[500, n_conditions]``: every state evaluated on every condition (Algorithm 2, f)."""
    out = np.zeros((N_STATES, len(conditions)), dtype=bool)
    for s in range(N_STATES):
        decoded = taxi_decode(s)
        for i, cond in enumerate(conditions):
            out[s, i] = bool(cond.fn(*decoded))
    return out


@dataclass(frozen=True)
class TaxiTables:
    """Gymnasium Taxi's deterministic transition model as arrays, for fast tabular learning.

    ``next_state[s, a]``, ``reward[s, a]``, ``terminated[s, a]``, and ``initial[s]`` the start
    distribution (uniform over the 300 states with the passenger waiting away from its
    destination).
    """

    next_state: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray
    initial: np.ndarray
    env_id: str


def taxi_tables(env=None) -> TaxiTables:
    """Read the transition model out of a gymnasium Taxi (made with defaults when ``env`` is None).

    Raises ``ValueError`` when the environment is stochastic (``is_rainy``), since the tables
    hold one outcome per state and action.
    """
    own = env is None
    if own:
        env = make_taxi()
    try:
        raw = env.unwrapped
        if getattr(raw, "fickle_passenger", False):
            raise ValueError("taxi_tables needs fickle_passenger=False (the thesis's Taxi)")
        nxt = np.zeros((N_STATES, N_ACTIONS), dtype=np.int64)
        rew = np.zeros((N_STATES, N_ACTIONS), dtype=np.float64)
        term = np.zeros((N_STATES, N_ACTIONS), dtype=np.bool_)
        for s in range(N_STATES):
            for a in range(N_ACTIONS):
                outcomes = raw.P[s][a]
                if len(outcomes) != 1:
                    raise ValueError("taxi_tables needs a deterministic Taxi (is_rainy=False)")
                _, s2, r, t = outcomes[0]
                nxt[s, a] = s2
                rew[s, a] = r
                term[s, a] = t
        initial = np.asarray(raw.initial_state_distrib, dtype=np.float64).copy()
        return TaxiTables(nxt, rew, term, initial, env.spec.id if env.spec else TAXI_ENV_ID)
    finally:
        if own:
            env.close()
