"""Environment descriptions for the numba training loops: bounds, sizes, names, settings."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..envs import kernels as _k
from ..envs.gym_adapter import check_env_name, make_gym_spec
from ..envs.vi_action_sets import resolve_action_set
from .dispatch import ENV_RN_A, ENV_RN_B, ENV_VI

#: Thesis settings per environment (§7.5.1): training steps, γ and the ε-decay length ``d``.
ENV_DEFAULTS = {
    "RobotNavigationA-v0": {"steps": 3_000_000, "gamma": 0.8, "eps_decay_steps": 400_000},
    "RobotNavigationB-v0": {"steps": 2_000_000, "gamma": 0.8, "eps_decay_steps": 300_000},
    "VehicleIntersection-v0": {"steps": 1_000_000, "gamma": 0.9, "eps_decay_steps": 200_000},
}
#: Environment settings of the thesis's experiments (§7.2: SetByLight, V = 2); explicit settings
#: given to :func:`make_env_spec` override these.
ENV_EXPERIMENT_SETTINGS = {
    "RobotNavigationA-v0": {},
    "RobotNavigationB-v0": {},
    "VehicleIntersection-v0": {"action_set": "SetByLight", "max_vehicles_on_map": 2},
}
ENV_ALIASES = {
    "rn-a": "RobotNavigationA-v0",
    "rna": "RobotNavigationA-v0",
    "robotnavigationa": "RobotNavigationA-v0",
    "rn-b": "RobotNavigationB-v0",
    "rnb": "RobotNavigationB-v0",
    "robotnavigationb": "RobotNavigationB-v0",
    "vi": "VehicleIntersection-v0",
    "vehicleintersection": "VehicleIntersection-v0",
}
#: Defaults for every other gymnasium task (``ε`` decays over the first fifth of the steps).
GYM_DEFAULTS = {"steps": 200_000, "gamma": 0.99}
RN_ACTION_NAMES = ["move_toward_goal", "move_perpendicular_right", "move_perpendicular_left"]


def canonical_env_name(name: str) -> str:
    """Gymnasium id for an environment name or alias (``rn-a``, ``rn-b``, ``vi``)."""
    if name in ENV_DEFAULTS:
        return name
    key = name.lower().replace("_", "-")
    key = key[:-3] if key.endswith("-v0") else key
    if key in ENV_ALIASES:
        return ENV_ALIASES[key]
    if key.replace("-", "") in ENV_ALIASES:
        return ENV_ALIASES[key.replace("-", "")]
    raise ValueError(f"unknown environment {name!r}; known: {sorted(ENV_DEFAULTS)} "
                     f"or aliases {sorted(ENV_ALIASES)}")


def is_builtin_env(name: str) -> bool:
    """True for the numba-kernel environments (and their aliases), which train on the fast path."""
    try:
        canonical_env_name(name)
    except ValueError:
        return False
    return True


def env_defaults(name: str, steps: int | None = None) -> tuple[str, dict]:
    """``(canonical name, {steps, gamma, eps_decay_steps})`` for a built-in environment or any
    gymnasium task (checked to resolve: a registered id or ``module:Attr``)."""
    if is_builtin_env(name):
        name = canonical_env_name(name)
        return name, dict(ENV_DEFAULTS[name])
    check_env_name(name)
    n = GYM_DEFAULTS["steps"] if steps is None else steps
    return name, {**GYM_DEFAULTS, "eps_decay_steps": max(1, int(n) // 5)}


# --------------------------------------------------------------------------------------------
# Environment description
# --------------------------------------------------------------------------------------------


@dataclass
class EnvSpec:
    """What the numba loops need to know about one configured environment."""

    name: str
    kind: int
    obs_size: int
    n_actions: int
    low: np.ndarray
    high: np.ndarray
    eparams: np.ndarray
    feature_names: list[str]
    action_names: list[str]
    settings: dict = field(default_factory=dict)
    #: The observation holds only integers (Vehicle Intersection; its reference implementation
    #: declares the space with ``dtype=int``). Only the reference-bug emulation uses it.
    integer_obs: bool = False

    def new_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Fresh ``(fstate, istate)`` arrays for the dispatch kernels."""
        if self.kind == ENV_VI:
            return np.zeros(1), _k.vi_new_state(self.eparams)
        return _k.robot_nav_new_state(), np.zeros(1, dtype=np.int64)

    def make_gym(self, **extra):
        """The gymnasium environment with the same settings."""
        import gymnasium as gym  # deferred: optional (the learn extra)

        return gym.make(self.name, **{**self.settings, **extra})


def make_env_spec(name: str, **settings):
    """Describe an environment (``RobotNavigationA-v0``, ``RobotNavigationB-v0``,
    ``VehicleIntersection-v0`` or an alias) with its settings for the numba loops; any other
    gymnasium task gets a :class:`~cqi_learning.envs.gym_adapter.GymEnvSpec`."""
    if not is_builtin_env(name):
        return make_gym_spec(name, **settings)
    name = canonical_env_name(name)
    settings = {**ENV_EXPERIMENT_SETTINGS[name], **settings}
    if name in ("RobotNavigationA-v0", "RobotNavigationB-v0"):
        unknown = set(settings) - {"random_hole"}
        if unknown:
            raise ValueError(f"unknown Robot Navigation setting(s) for training: {sorted(unknown)}")
        random_hole = bool(settings.get("random_hole", False))
        is_a = name == "RobotNavigationA-v0"
        low, high = _k.robot_nav_bounds_a() if is_a else _k.robot_nav_bounds_b()
        names = (["angle_to_goal", "distance_to_goal", "angle_to_hole", "distance_to_hole"] if is_a
                 else ["agent_x", "agent_y", "hole_x", "hole_y", "past"])
        return EnvSpec(name, ENV_RN_A if is_a else ENV_RN_B, len(low), _k.RN_N_ACTIONS,
                       np.asarray(low, float), np.asarray(high, float),
                       np.array([1.0 if random_hole else 0.0]), names, list(RN_ACTION_NAMES),
                       dict(settings))
    params = _k.vi_make_params(**settings)
    low, high = _k.vi_bounds(params)
    v = (len(low) - 4) // 4
    names = ["light_left", "light_up", "light_right", "light_down"]
    for i in range(v):
        names += [f"v{i}_approach", f"v{i}_position", f"v{i}_length", f"v{i}_turn"]
    action_set = resolve_action_set(settings.get("action_set", "ToggleRoad"))
    return EnvSpec(name, ENV_VI, len(low), int(_k.vi_n_actions(params)), np.asarray(low, float),
                   np.asarray(high, float), params, names, list(action_set.action_names()),
                   dict(settings), integer_obs=True)


