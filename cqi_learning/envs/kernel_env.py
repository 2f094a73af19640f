"""What the gymnasium environments over numba kernels share: settings checks, seeding, step, render.

A subclass keeps its kernel state and parameters and supplies four small hooks —
``_kernel_reset()``, ``_kernel_step(action) -> (reward, terminated)``, ``_steps_taken()`` and
``_n_actions()`` — plus ``_obs()``, ``_info()``, ``_render_text()`` and ``_render_rgb()``.
"""
from __future__ import annotations

import sys
from typing import Any

import gymnasium as gym
import numpy as np

from cqi_learning.envs import kernels as k


def as_action(action, n: int) -> int:
    """Validate a discrete action (Python or numpy integer, or a 0-d integer array)."""
    if isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
        action = action.item()
    if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
        raise ValueError(f"action must be an integer in 0..{n - 1}, got {action!r}")
    if not 0 <= action < n:
        raise ValueError(f"action must be in 0..{n - 1}, got {action}")
    return int(action)


class KernelEnv(gym.Env):
    """Base class of the environments whose dynamics are numba kernels."""

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "render_fps": 4}

    def _init_common(self, max_steps: int | None, render_mode: str | None) -> None:
        """Check and keep ``max_steps`` and ``render_mode``; the episode has not started."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        if max_steps is not None and (
            isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or max_steps < 1
        ):
            raise ValueError(f"max_steps must be a positive integer or None, got {max_steps!r}")
        self.max_steps = None if max_steps is None else int(max_steps)
        self.render_mode = render_mode
        self._rng: np.ndarray | None = None
        self._started = False

    # -- hooks --------------------------------------------------------------------------------
    def _kernel_reset(self) -> None:
        raise NotImplementedError

    def _kernel_step(self, action: int) -> tuple[float, bool]:
        raise NotImplementedError

    def _steps_taken(self) -> int:
        raise NotImplementedError

    def _n_actions(self) -> int:
        raise NotImplementedError

    def _obs(self) -> np.ndarray:
        raise NotImplementedError

    def _info(self) -> dict[str, Any]:
        raise NotImplementedError

    def _render_text(self) -> str:
        raise NotImplementedError

    def _render_rgb(self) -> np.ndarray:
        raise NotImplementedError

    # -- gymnasium API ------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; ``seed`` re-seeds the kernel generator with ``rng_new(seed)``."""
        super().reset(seed=seed)
        if seed is not None:
            self._rng = k.rng_new(seed)
        elif self._rng is None:
            self._rng = k.rng_new(int(self.np_random.integers(0, 2**63 - 1)))
        self._kernel_reset()
        self._started = True
        if self.render_mode == "human":
            self.render()
        return self._obs(), self._info()

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        reward, terminated = self._kernel_step(as_action(action, self._n_actions()))
        truncated = (not terminated and self.max_steps is not None
                     and self._steps_taken() >= self.max_steps)
        if self.render_mode == "human":
            self.render()
        return self._obs(), float(reward), bool(terminated), bool(truncated), self._info()

    def render(self):
        """Text (``ansi`` returns it, ``human`` prints it) or an RGB frame (``rgb_array``)."""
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
