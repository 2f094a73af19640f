"""Robot Navigation (thesis section 7.1) as a gymnasium environment, states A and B.

The dynamics are the numba kernels of :mod:`cqi_learning.envs.kernels` (``robot_nav_*``); this
class only adds the gymnasium API, an optional step limit and rendering. See the kernels module
for the rules, the action and angle conventions and the seeding contract.

Registered on ``import cqi_learning`` as ``RobotNavigationA-v0`` (``state="A"``) and
``RobotNavigationB-v0`` (``state="B"``).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from cqi_learning.envs import kernels as k
from cqi_learning.envs.kernel_env import KernelEnv

__all__ = ["RobotNavigationEnv"]

_ACTION_NAMES = ("toward goal", "perpendicular right", "perpendicular left")


class RobotNavigationEnv(KernelEnv):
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
        self._init_common(max_steps, render_mode)
        self.state_variant = state
        self.random_hole = bool(random_hole)
        if state == "A":
            low, high = k.robot_nav_bounds_a()
            self._obs_fn = k.robot_nav_obs_a
        else:
            low, high = k.robot_nav_bounds_b()
            self._obs_fn = k.robot_nav_obs_b
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self.action_space = spaces.Discrete(k.RN_N_ACTIONS)
        self._state = k.robot_nav_new_state()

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

    def _kernel_reset(self) -> None:
        k.robot_nav_reset(self._state, self._rng, self.random_hole)

    def _kernel_step(self, action: int) -> tuple[float, bool]:
        return k.robot_nav_step(self._state, action)

    def _steps_taken(self) -> int:
        return int(self._state[k.RN_STEPS])

    def _n_actions(self) -> int:
        return k.RN_N_ACTIONS

    # ---------------------------------------------------------------------------------------
    # Rendering (text or an RGB frame, y axis pointing up)
    # ---------------------------------------------------------------------------------------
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
