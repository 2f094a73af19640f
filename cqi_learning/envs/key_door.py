"""Robot Navigation C: a three-stage Robot Navigation variant (fetch a key, open a door, reach the goal).

The thesis's chapter 8 transformation needs exactly two stages (§9.2 names this as a limit);
this environment has three, so a learned tree's TAIG should have three WHILE loops in sequence.

The field is Robot Navigation's 10 × 10 square, with a wall along ``y = WALL_Y`` that has one
door in it at ``(DOOR_X, WALL_Y)``. The agent starts in ``[0, 2)²``, below the wall; the key
lies at ``KEY``, also below the wall; the goal is Robot Navigation's ``(9, 9)``, above it.
Actions move the agent one unit (less when the target is nearer, so it stops on it):

- 0 ``toward key``: toward the key (a no-op once the key is held, since it is carried);
- 1 ``toward door``: toward the door; arriving there with the key opens it;
- 2 ``toward goal``: toward the goal.

A move that would cross the wall anywhere but through the open door, or that arrives at the door
without the key, is a collision: reward −100 and the episode ends, as falling into Robot
Navigation's hole does (it makes each stage's wrong action costly, so the stage flags carry the
value differences a tree learner splits on).

Observation (``Box``): ``[agent_x, agent_y, has_key, door_open]``; the two flags each go from
0 to 1 once in an episode that solves the task, key first, which is what makes the stages
visible to :func:`cqi_learning.taig_export.find_stage_features`. Reward −1 per step, 0 on
reaching the goal (which ends the episode), as in Robot Navigation. Episodes are truncated after
``max_steps`` steps (default 100): a policy that keeps choosing ``toward key`` once it holds the
key would otherwise stand still for ever.

The dynamics are plain Python (the environment trains on the generic gymnasium path of
:mod:`cqi_learning.envs.gym_adapter`): an episode is at most a hundred cheap steps, and a
numba kernel would need the training loops' dispatch to learn a fourth environment kind.
Registered on ``import cqi_learning`` as ``RobotNavigationKeyDoor-v0``.
"""
from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

__all__ = ["ACTION_NAMES", "FEATURE_NAMES", "KeyDoorNavigationEnv"]

SIDE = 10.0
GOAL = (9.0, 9.0)
GOAL_RADIUS = 1.0
KEY = (8.0, 1.5)
WALL_Y = 6.0
DOOR_X = 2.0
#: Half the door's width: a move crosses the wall through the door when it crosses ``y = WALL_Y``
#: within this distance of ``DOOR_X``.
DOOR_HALF_WIDTH = 1.0
#: Distance within which the key is picked up and the door opened.
REACH = 0.5
START_SPAN = 2.0
STEP = 1.0
#: Reward of a collision (a move into the wall or the locked door), which ends the episode, as
#: falling into Robot Navigation's hole does.
COLLISION = -100.0

ACTION_NAMES = ("toward key", "toward door", "toward goal")
FEATURE_NAMES = ("agent_x", "agent_y", "has_key", "door_open")


class KeyDoorNavigationEnv(gym.Env):
    """Fetch the key, open the door in the wall, reach the goal (see the module docstring).

    Args:
        max_steps: truncate an episode after this many steps (default 100).
        render_mode: ``"ansi"`` (returns text) or ``"human"`` (prints it).
    """

    metadata = {"render_modes": ["ansi", "human"], "render_fps": 4}

    def __init__(self, max_steps: int = 100, render_mode: str | None = None,
                 collisions: bool = True, stage_reward: float = 10.0) -> None:
        self.collisions = bool(collisions)
        self.stage_reward = float(stage_reward)
        if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
                or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or "
                             f"None, got {render_mode!r}")
        self.max_steps = int(max_steps)
        self.render_mode = render_mode
        self.observation_space = spaces.Box(np.zeros(4), np.array([SIDE, SIDE, 1.0, 1.0]),
                                            dtype=np.float64)
        self.action_space = spaces.Discrete(len(ACTION_NAMES))
        self._x = self._y = 0.0
        self._key = self._door = False
        self._steps = 0

    @property
    def action_names(self) -> tuple[str, ...]:
        """What each action does, by action number."""
        return ACTION_NAMES

    @property
    def targets(self) -> dict[str, tuple[float, float]]:
        """Where each action heads: ``{"key": ..., "door": ..., "goal": ...}`` (field units)."""
        return {"key": KEY, "door": (DOOR_X, WALL_Y), "goal": GOAL}

    def _obs(self) -> np.ndarray:
        return np.array([self._x, self._y, float(self._key), float(self._door)])

    def _info(self) -> dict[str, Any]:
        return {"steps": self._steps, "agent_pos": (self._x, self._y), "has_key": self._key,
                "door_open": self._door}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._x, self._y = (float(v) for v in self.np_random.random(2) * START_SPAN)
        self._key = self._door = False
        self._steps = 0
        if self.render_mode == "human":
            self.render()
        return self._obs(), self._info()

    def _crosses_wall_outside_door(self, x1: float, y1: float) -> bool:
        """Would the move to ``(x1, y1)`` cross the wall line other than through the open door?
        Standing on the line and stepping up counts as crossing there (so the closed door
        cannot be walked through from its own point); stepping back down does not."""
        x0, y0 = self._x, self._y
        if not (y0 <= WALL_Y < y1 or y1 <= WALL_Y < y0):
            return False
        t = (WALL_Y - y0) / (y1 - y0)
        cross_x = x0 + t * (x1 - x0)
        return not (self._door and abs(cross_x - DOOR_X) <= DOOR_HALF_WIDTH)

    def step(self, action):
        if isinstance(action, np.ndarray) and action.shape == ():
            action = action.item()
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)) \
                or not 0 <= int(action) < len(ACTION_NAMES):
            raise ValueError(f"action must be 0, 1 or 2, got {action!r}")
        tx, ty = (KEY, (DOOR_X, WALL_Y), GOAL)[int(action)]
        ox, oy = self._x, self._y
        collided = False
        bonus = 0.0
        if not (int(action) == 0 and self._key):
            dx, dy = tx - self._x, ty - self._y
            dist = math.hypot(dx, dy)
            if dist > 0.0:
                f = min(1.0, STEP / dist)
                nx, ny = self._x + f * dx, self._y + f * dy
                if self._crosses_wall_outside_door(nx, ny):
                    collided = True
                else:
                    self._x, self._y = nx, ny
        self._steps += 1
        if not self._key and math.hypot(self._x - KEY[0], self._y - KEY[1]) < REACH:
            self._key = True
            bonus = self.stage_reward
        if not self._door and math.hypot(self._x - DOOR_X, self._y - WALL_Y) < REACH:
            if self._key:
                self._door = True
                bonus = self.stage_reward
            else:
                collided = True  # walked into the locked door
        if collided and not self.collisions:
            collided = False
            self._x, self._y = ox, oy
        if collided:
            reward, terminated = COLLISION, True
        else:
            terminated = math.hypot(self._x - GOAL[0], self._y - GOAL[1]) < GOAL_RADIUS
            reward = (0.0 if terminated else -1.0) + bonus
        truncated = not terminated and self._steps >= self.max_steps
        if self.render_mode == "human":
            self.render()
        return self._obs(), reward, terminated, truncated, self._info()

    def render(self):
        """Text: ``A`` agent, ``K`` key (until taken), ``D``/``d`` door closed/open, ``G`` goal."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode")
            return None
        cells = 20
        size = SIDE / cells
        rows = []
        for r in range(cells - 1, -1, -1):
            line = []
            for c in range(cells):
                x, y = (c + 0.5) * size, (r + 0.5) * size
                ch = "."
                if abs(y - WALL_Y) < size / 2:
                    ch = ("d" if self._door else "D") if abs(x - DOOR_X) <= DOOR_HALF_WIDTH \
                        else "#"
                if math.hypot(x - GOAL[0], y - GOAL[1]) < GOAL_RADIUS:
                    ch = "G"
                if not self._key and math.hypot(x - KEY[0], y - KEY[1]) < size:
                    ch = "K"
                if math.floor(self._x / size) == c and math.floor(self._y / size) == r:
                    ch = "A"
                line.append(ch)
            rows.append("".join(line))
        text = "\n".join(rows) + (f"\nagent ({self._x:.2f}, {self._y:.2f}) key {self._key} door "
                                  f"{self._door} steps {self._steps}\n")
        if self.render_mode == "human":
            print(text, end="")
            return None
        return text
