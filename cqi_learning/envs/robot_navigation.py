"""Robot Navigation (thesis section 7.1) as a gymnasium environment, states A and B.

The dynamics are the numba kernels of :mod:`cqi_learning.envs.kernels` (``robot_nav_*``); this
class only adds the gymnasium API, an optional step limit and rendering. See the kernels module
for the rules, the action and angle conventions and the seeding contract.

Registered on ``import cqi_learning`` as ``RobotNavigationA-v0`` (``state="A"``) and
``RobotNavigationB-v0`` (``state="B"``).
"""
from __future__ import annotations

import math
import sys
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from cqi_learning.envs import kernels as k

__all__ = ["RobotNavigationEnv"]

_ACTION_NAMES = ("toward goal", "perpendicular right", "perpendicular left")


class RobotNavigationEnv(gym.Env):
    """Reach the goal at (9, 9) on a 10 x 10 field without falling into the hole.

    Args:
        state: ``"A"`` (angles and distances to goal and hole) or ``"B"`` (agent and hole
            positions plus the "past the hole" flag).
        random_hole: place the hole uniformly in [3, 6)^2 each episode instead of at (4.5, 4.5).
        max_steps: truncate an episode after this many steps (``None``, the default and the
            thesis's setting, never truncates).
        render_mode: ``"ansi"`` (returns text), ``"human"`` (prints text) or ``"rgb_array"``.
    """

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "render_fps": 10}

    def __init__(
        self,
        state: str = "A",
        random_hole: bool = False,
        max_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        if state not in ("A", "B"):
            raise ValueError(f"state must be 'A' or 'B', got {state!r}")
        if max_steps is not None and (
            isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1
        ):
            raise ValueError(f"max_steps must be a positive integer or None, got {max_steps!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        self.state_variant = state
        self.random_hole = bool(random_hole)
        self.max_steps = None if max_steps is None else int(max_steps)
        self.render_mode = render_mode
        if state == "A":
            low, high = k.robot_nav_bounds_a()
            self._obs_fn = k.robot_nav_obs_a
        else:
            low, high = k.robot_nav_bounds_b()
            self._obs_fn = k.robot_nav_obs_b
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Discrete(k.RN_N_ACTIONS)
        self._state = k.robot_nav_new_state()
        self._rng: np.ndarray | None = None
        self._started = False

    @property
    def action_names(self) -> tuple[str, ...]:
        """What each action does, by action number."""
        return _ACTION_NAMES

    @property
    def kernel_state(self) -> np.ndarray:
        """A copy of the kernel state ``[x, y, hole x, hole y, steps]``."""
        return self._state.copy()

    def _obs(self) -> np.ndarray:
        out = np.empty(self.observation_space.shape[0], dtype=np.float64)
        self._obs_fn(self._state, out)
        return out

    def _info(self) -> dict[str, Any]:
        s = self._state
        return {
            "steps": int(s[k.RN_STEPS]),
            "agent_pos": (float(s[k.RN_X]), float(s[k.RN_Y])),
            "hole_pos": (float(s[k.RN_HX]), float(s[k.RN_HY])),
        }

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; ``seed`` re-seeds the kernel generator with ``rng_new(seed)``."""
        super().reset(seed=seed)
        if seed is not None:
            self._rng = k.rng_new(seed)
        elif self._rng is None:
            self._rng = k.rng_new(int(self.np_random.integers(0, 2**63 - 1)))
        k.robot_nav_reset(self._state, self._rng, self.random_hole)
        self._started = True
        if self.render_mode == "human":
            self.render()
        return self._obs(), self._info()

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = _as_action(action, k.RN_N_ACTIONS)
        reward, terminated = k.robot_nav_step(self._state, a)
        truncated = (
            not terminated
            and self.max_steps is not None
            and self._state[k.RN_STEPS] >= self.max_steps
        )
        if self.render_mode == "human":
            self.render()
        return self._obs(), float(reward), bool(terminated), bool(truncated), self._info()

    # ---------------------------------------------------------------------------------------
    # Rendering
    # ---------------------------------------------------------------------------------------
    def render(self):
        """Text (``ansi``/``human``) or an RGB frame (``rgb_array``), y axis pointing up."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode=... to the constructor")
            return None
        if self.render_mode == "rgb_array":
            return self._render_rgb()
        text = self._render_text()
        if self.render_mode == "human":
            sys.stdout.write(text)
            return None
        return text

    def _render_text(self, cells: int = 20) -> str:
        s = self._state
        size = k.RN_SIDE / cells
        rows = []
        for r in range(cells - 1, -1, -1):
            line = []
            for c in range(cells):
                x, y = (c + 0.5) * size, (r + 0.5) * size
                if math.hypot(x - s[k.RN_HX], y - s[k.RN_HY]) < k.RN_HOLE_RADIUS:
                    ch = "O"
                elif math.hypot(x - k.RN_GOAL_X, y - k.RN_GOAL_Y) < k.RN_GOAL_RADIUS:
                    ch = "G"
                else:
                    ch = "."
                line.append(ch)
            rows.append(line)
        ac = int(math.floor(s[k.RN_X] / size))
        ar = int(math.floor(s[k.RN_Y] / size))
        if 0 <= ac < cells and 0 <= ar < cells:
            rows[cells - 1 - ar][ac] = "A"
        border = "+" + "-" * cells + "+"
        body = "\n".join("|" + "".join(line) + "|" for line in rows)
        return (
            f"{border}\n{body}\n{border}\n"
            f"agent ({s[k.RN_X]:.2f}, {s[k.RN_Y]:.2f})  hole ({s[k.RN_HX]:.2f}, {s[k.RN_HY]:.2f})"
            f"  steps {int(s[k.RN_STEPS])}\n"
        )

    def _render_rgb(self, pixels: int = 200) -> np.ndarray:
        s = self._state
        scale = pixels / k.RN_SIDE
        centres = (np.arange(pixels) + 0.5) / scale
        xs = centres[None, :]
        ys = centres[::-1, None]  # row 0 is the top of the field (y = 10)
        img = np.zeros((pixels, pixels, 3), dtype=np.uint8)
        goal = (xs - k.RN_GOAL_X) ** 2 + (ys - k.RN_GOAL_Y) ** 2 < k.RN_GOAL_RADIUS**2
        hole = (xs - s[k.RN_HX]) ** 2 + (ys - s[k.RN_HY]) ** 2 < k.RN_HOLE_RADIUS**2
        agent = (xs - s[k.RN_X]) ** 2 + (ys - s[k.RN_Y]) ** 2 < 0.3**2
        img[goal] = (0, 160, 0)
        img[hole] = (128, 0, 0)
        img[agent] = (255, 255, 0)
        return img


def _as_action(action, n: int) -> int:
    """Validate a discrete action (Python or numpy integer, or a 0-d integer array)."""
    if isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
        action = action.item()
    if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
        raise ValueError(f"action must be an integer in 0..{n - 1}, got {action!r}")
    if not 0 <= action < n:
        raise ValueError(f"action must be in 0..{n - 1}, got {action}")
    return int(action)
