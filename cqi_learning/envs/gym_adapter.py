"""Any gymnasium task as a tree learner's environment: resolution, features, bounds, vector stepping.

A task is named by a registered gymnasium id (``CartPole-v1``) or by ``module:Attr`` for the
user's own class or factory (``my_pkg.envs:GridEnv``). Its observation space must be a ``Box``,
``Discrete`` or ``MultiDiscrete`` space (flattened to one float vector; a ``Discrete`` space is
one integer feature) and its action space ``Discrete``; anything else is refused with the reason.

Bounds. The CQI family places its candidate thresholds inside each leaf's box, so it needs a
finite box for the root. It comes from the observation space. A dimension whose bound is
infinite or at least :data:`UNBOUNDED` in magnitude (spaces often use float32's largest value for
"no bound") counts as unbounded, and its bounds become the range observed during a warm-up of
``warmup_steps`` uniformly random steps, widened by :data:`WARMUP_MARGIN` of that range on each
side. Observations outside the root box are still handled: they fall into the outermost leaves;
the box only decides where thresholds can be placed.

Design: the environments are stepped through ``gymnasium.vector.SyncVectorEnv`` with
``SAME_STEP`` autoreset (the final observation of an episode arrives in ``info["final_obs"]``,
so no step is spent on a reset), not ``AsyncVectorEnv``: with the small classic-control tasks
its inter-process traffic costs more than a step, and it needs spare cores.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from taig_core.errors import TaigError
from taig_core.loading import import_object

#: A bound at least this large in magnitude means "unbounded" (float32's max is ~3.4e38).
UNBOUNDED = 1e30
#: Share of the observed range added on each side of a warm-up bound.
WARMUP_MARGIN = 0.1
#: Random steps of the warm-up that sets the bounds of unbounded dimensions.
DEFAULT_WARMUP_STEPS = 10_000

#: Readable names of the observation features and actions of well-known tasks (gymnasium's docs);
#: any other task's features are ``x0``, ``x1``, ...
KNOWN_NAMES = {
    "CartPole": (["cart_position", "cart_velocity", "pole_angle", "pole_angular_velocity"],
                 ["push_left", "push_right"]),
    "MountainCar": (["position", "velocity"], ["accelerate_left", "no_acceleration",
                                               "accelerate_right"]),
    "Acrobot": (["cos_theta1", "sin_theta1", "cos_theta2", "sin_theta2", "theta1_velocity",
                 "theta2_velocity"], ["torque_minus_1", "torque_0", "torque_plus_1"]),
    "LunarLander": (["x", "y", "x_velocity", "y_velocity", "angle", "angular_velocity",
                     "left_leg_contact", "right_leg_contact"],
                    ["noop", "fire_left_engine", "fire_main_engine", "fire_right_engine"]),
    # our three-stage Robot Navigation variant (cqi_learning.envs.key_door)
    "RobotNavigationKeyDoor": (["agent_x", "agent_y", "has_key", "door_open"],
                               ["move_toward_key", "move_toward_door", "move_toward_goal"]),
}


def _factory(name: str) -> tuple[Callable[..., object], bool]:
    """``(f, registered)``: ``f(**settings)`` makes the environment of a registered id or of
    ``module:Attr``; ``registered`` says whether ``f`` is ``gymnasium.make`` (which takes
    ``max_episode_steps``). ``module:EnvId`` for an id that the module registers also works."""
    import gymnasium as gym  # deferred: optional (the learn extra)

    if name in gym.registry:
        return (lambda **settings: gym.make(name, **settings)), True
    if ":" not in name:
        raise ValueError(f"unknown environment {name!r}: not a built-in environment, not a "
                         f"registered gymnasium id, and not 'module:Attr' for your own class")
    try:
        obj = import_object(name)
    except TaigError as exc:
        attr = name.partition(":")[2]
        if attr in gym.registry:  # the module registered it on import
            return (lambda **settings: gym.make(attr, **settings)), True
        raise ValueError(f"environment {name!r}: {exc}") from None
    if not callable(obj):
        raise ValueError(f"environment {name!r} is not a class or factory")
    return obj, False


def check_env_name(name: str) -> None:
    """Raise ``ValueError`` with the reason unless ``name`` resolves (without making the env)."""
    _factory(name)


def _space_features(space, what: str) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(low, high, integer)`` of a supported observation space, flattened."""
    from gymnasium import spaces

    if isinstance(space, spaces.Box):
        low = np.asarray(space.low, dtype=np.float64).reshape(-1)
        high = np.asarray(space.high, dtype=np.float64).reshape(-1)
        return low, high, bool(np.issubdtype(space.dtype, np.integer))
    if isinstance(space, spaces.Discrete):
        return (np.array([float(space.start)]), np.array([float(space.start + space.n - 1)]),
                True)
    if isinstance(space, spaces.MultiDiscrete):
        start = np.asarray(getattr(space, "start", np.zeros_like(space.nvec)), dtype=np.float64)
        nvec = np.asarray(space.nvec, dtype=np.float64)
        return start.reshape(-1), (start + nvec - 1).reshape(-1), True
    raise ValueError(f"{what}: observation space {space} is not supported; the tree learners "
                     f"take Box, Discrete or MultiDiscrete observations (wrap others, e.g. "
                     f"gymnasium.wrappers.FlattenObservation)")


@dataclass
class GymEnvSpec:
    """What the tree learners need to know about one gymnasium task (duck-types ``EnvSpec``)."""

    name: str
    obs_size: int
    n_actions: int
    low: np.ndarray
    high: np.ndarray
    feature_names: list[str]
    action_names: list[str]
    settings: dict = field(default_factory=dict)
    integer_obs: bool = False
    #: The first action's value (``Discrete(n, start=s)`` takes ``s .. s+n-1``).
    action_start: int = 0

    @property
    def unbounded(self) -> np.ndarray:
        """Mask of the dimensions with no usable bound in the space."""
        return ~(np.isfinite(self.low) & np.isfinite(self.high)
                 & (np.abs(self.low) < UNBOUNDED) & (np.abs(self.high) < UNBOUNDED))

    def make_gym(self, **extra):
        """A fresh environment with this spec's settings."""
        return _factory(self.name)[0](**{**self.settings, **extra})

    def make_limited(self, max_episode_steps: int = 0):
        """A fresh environment, its episodes cut at ``max_episode_steps`` if that is > 0."""
        if max_episode_steps <= 0:
            return self.make_gym()
        make, registered = _factory(self.name)
        if registered:
            return make(**self.settings, max_episode_steps=int(max_episode_steps))
        from gymnasium.wrappers import TimeLimit

        return TimeLimit(make(**self.settings), int(max_episode_steps))

    def make_vector(self, num_envs: int, max_episode_steps: int = 0):
        """A ``SyncVectorEnv`` of ``num_envs`` copies with ``SAME_STEP`` autoreset."""
        from gymnasium.vector import AutoresetMode, SyncVectorEnv

        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        fns = [lambda: self.make_limited(max_episode_steps)] * int(num_envs)
        return SyncVectorEnv(fns, autoreset_mode=AutoresetMode.SAME_STEP)

    def features(self, obs, n: int) -> np.ndarray:
        """A batch of observations as an ``(n, obs_size)`` float64 array."""
        return np.ascontiguousarray(np.asarray(obs, dtype=np.float64).reshape(n, self.obs_size))

    def warmup_bounds(self, steps: int = DEFAULT_WARMUP_STEPS, seed: int = 0,
                      num_envs: int = 8) -> tuple[np.ndarray, np.ndarray]:
        """Root bounds: the space's, with unbounded dimensions set from a random warm-up."""
        low, high = self.low.copy(), self.high.copy()
        mask = self.unbounded
        if not mask.any():
            return low, high
        if int(steps) < 1:
            raise ValueError(f"{self.name}: dimension(s) {self._names(mask)} are unbounded, so a "
                             f"warm-up of at least one step is needed, got warmup_steps={steps}")
        venv = self.make_vector(num_envs)
        try:
            obs, _ = venv.reset(seed=seed)
            venv.action_space.seed(seed)
            seen = self.features(obs, num_envs)
            lo, hi = seen.min(axis=0), seen.max(axis=0)
            for _ in range(max(1, -(-int(steps) // num_envs))):
                obs, _, _, _, info = venv.step(venv.action_space.sample())
                batch = [self.features(obs, num_envs)]
                if "final_obs" in info:
                    done = np.flatnonzero(info.get("_final_obs", []))
                    batch += [self.features(info["final_obs"][i], 1) for i in done]
                for b in batch:
                    lo, hi = np.minimum(lo, b.min(axis=0)), np.maximum(hi, b.max(axis=0))
        finally:
            venv.close()
        span = np.where(hi > lo, hi - lo, 1.0)
        low[mask] = (lo - WARMUP_MARGIN * span)[mask]
        high[mask] = (hi + WARMUP_MARGIN * span)[mask]
        return low, high

    def _names(self, mask) -> list[str]:
        return [self.feature_names[i] for i in np.flatnonzero(mask)]


def make_gym_spec(name: str, **settings) -> GymEnvSpec:
    """Describe a gymnasium task (``CartPole-v1``, any registered id, or ``module:Attr``)."""
    from gymnasium import spaces

    env = _factory(name)[0](**settings)
    if not (hasattr(env, "observation_space") and hasattr(env, "action_space")
            and hasattr(env, "step") and hasattr(env, "reset")):
        raise ValueError(f"environment {name!r}: made a {type(env).__name__}, not a gymnasium "
                         f"environment (no observation_space/action_space/reset/step)")
    try:
        if not isinstance(env.action_space, spaces.Discrete):
            raise ValueError(f"{name}: action space {env.action_space} is not supported; the "
                             f"tree learners choose among Discrete actions")
        low, high, integer = _space_features(env.observation_space, name)
        n_actions = int(env.action_space.n)
        start = int(env.action_space.start)
    finally:
        env.close()
    family = name.rpartition(":")[2].split("-v")[0]
    feats, acts = KNOWN_NAMES.get(family, (None, None))
    if feats is None or len(feats) != low.size:
        feats = [f"x{i}" for i in range(low.size)]
    if acts is None or len(acts) != n_actions:
        acts = [f"action_{start + i}" for i in range(n_actions)]
    return GymEnvSpec(name, int(low.size), n_actions, low, high, feats, acts, dict(settings),
                      integer, start)


def rollouts(spec: GymEnvSpec, act: Callable[[np.ndarray], int], *, episodes: int | None = None,
             steps: int | None = None, seed: int = 0, max_episode_steps: int = 0,
             record: bool = False):
    """Run ``act`` (features -> 0-based action) for ``episodes`` episodes or ``steps`` steps.

    The first episode is reset with ``seed``, the later ones continue the environment's stream,
    so a seed gives the same episodes to every policy. Returns ``(returns, lengths,
    partial_return, partial_length, states)``: complete episodes only, the episode cut off by a
    step budget, and (with ``record``) the ``(k, obs_size)`` observations acted on.
    """
    if (episodes is None) == (steps is None):
        raise ValueError("give exactly one of episodes and steps")
    budget = episodes if episodes is not None else steps
    if int(budget) < 1:
        raise ValueError(f"{'episodes' if episodes is not None else 'steps'} must be >= 1, "
                         f"got {budget}")
    env = spec.make_limited(max_episode_steps)
    rets, lens, states = [], [], []
    total, ret, length = 0, 0.0, 0
    try:
        obs, _ = env.reset(seed=seed)
        while True:
            x = spec.features(obs, 1)[0]
            if record:
                states.append(x)
            obs, r, term, trunc, _ = env.step(int(act(x)) + spec.action_start)
            ret += float(r)
            length += 1
            total += 1
            if term or trunc:
                rets.append(ret)
                lens.append(length)
                ret, length = 0.0, 0
                if episodes is not None and len(rets) >= episodes:
                    break
                obs, _ = env.reset()
            if steps is not None and total >= steps:
                break
    finally:
        env.close()
    recorded = np.array(states).reshape(-1, spec.obs_size) if record else None
    return np.array(rets), np.array(lens, dtype=np.int64), ret, length, recorded
