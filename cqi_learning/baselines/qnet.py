"""A small neural Q-function in numpy, trained by DQN: the oracle that VIPER distils.

Design: a two-hidden-layer ReLU MLP with Adam and the Huber loss, written against numpy alone,
not PyTorch: the networks VIPER needs for classic-control tasks are a few thousand weights,
where numpy costs no more per call, and torch would add a several-hundred-MB dependency to the
``learn`` extra (docs/decisions/design-notes.md). Inputs are scaled to about
[-1, 1] from the task's (warm-up) bounds, so one learning rate serves all tasks.

DQN is the usual one (Mnih et al. 2015): ε-greedy acting with a linear ε schedule, a replay
buffer, a target network copied every ``target_update`` steps, Double-DQN targets; the weights
kept are those with the best greedy return in periodic evaluations (as rl-zoo's EvalCallback).
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from ..envs.gym_adapter import GymEnvSpec, rollouts


class QNetwork:
    """``Q(s, ·)`` as a ReLU MLP over observations scaled by ``(low, high)``."""

    def __init__(self, n_in: int, n_actions: int, low, high, hidden=(64, 64), seed: int = 0):
        rng = np.random.default_rng(seed)
        sizes = [int(n_in), *map(int, hidden), int(n_actions)]
        self.weights = []
        for a, b in zip(sizes[:-1], sizes[1:]):
            self.weights += [rng.normal(0.0, np.sqrt(2.0 / a), (a, b)), np.zeros(b)]
        self.weights[-2] *= 0.1  # small initial Q-values
        low, high = np.asarray(low, float), np.asarray(high, float)
        self.center = (high + low) / 2.0
        self.scale = np.where(high > low, (high - low) / 2.0, 1.0)
        self.n_actions = int(n_actions)

    def _forward(self, x, weights=None):
        w = self.weights if weights is None else weights
        h = (np.asarray(x, float) - self.center) / self.scale
        acts = [h]
        for i in range(0, len(w) - 2, 2):
            h = np.maximum(h @ w[i] + w[i + 1], 0.0)
            acts.append(h)
        return h @ w[-2] + w[-1], acts

    def q(self, states) -> np.ndarray:
        """``(n, n_actions)`` Q-values of a batch of observations."""
        return self._forward(np.atleast_2d(states))[0]

    def act(self, state) -> int:
        """The greedy action in one observation."""
        return int(np.argmax(self.q(state)[0]))

    def gradients(self, x, actions, targets) -> tuple[list[np.ndarray], float]:
        """Gradients of the mean Huber loss of ``Q(x, a)`` against ``targets``, and the loss."""
        q, acts = self._forward(x)
        n = x.shape[0]
        err = q[np.arange(n), actions] - targets
        loss = float(np.mean(np.where(np.abs(err) <= 1.0, 0.5 * err ** 2, np.abs(err) - 0.5)))
        g = np.zeros_like(q)
        g[np.arange(n), actions] = np.clip(err, -1.0, 1.0) / n
        grads = [None] * len(self.weights)
        for i in range(len(self.weights) - 2, -1, -2):
            a = acts[i // 2]
            grads[i] = a.T @ g
            grads[i + 1] = g.sum(axis=0)
            if i > 0:
                g = (g @ self.weights[i].T) * (a > 0)
        return grads, loss

    def to_dict(self) -> dict:
        return {"weights": [w.tolist() for w in self.weights], "center": self.center.tolist(),
                "scale": self.scale.tolist(), "n_actions": self.n_actions}

    @classmethod
    def from_dict(cls, data: dict) -> QNetwork:
        net = cls.__new__(cls)
        net.weights = [np.asarray(w, float) for w in data["weights"]]
        net.center = np.asarray(data["center"], float)
        net.scale = np.asarray(data["scale"], float)
        net.n_actions = int(data["n_actions"])
        return net


class Adam:
    """Adam over a list of arrays, updated in place."""

    def __init__(self, params, lr: float):
        self.params, self.lr, self.t = params, lr, 0
        self.m = [np.zeros_like(p) for p in params]
        self.v = [np.zeros_like(p) for p in params]

    def step(self, grads, b1: float = 0.9, b2: float = 0.999, eps: float = 1e-8) -> None:
        self.t += 1
        c1, c2 = 1.0 - b1 ** self.t, 1.0 - b2 ** self.t
        for p, g, m, v in zip(self.params, grads, self.m, self.v):
            m *= b1
            m += (1.0 - b1) * g
            v *= b2
            v += (1.0 - b2) * g * g
            p -= self.lr * (m / c1) / (np.sqrt(v / c2) + eps)


@dataclass(frozen=True)
class DQNConfig:
    """DQN settings; :data:`DQN_SETTINGS` holds per-task values."""

    steps: int = 50_000
    lr: float = 1e-3
    gamma: float = 0.99
    batch: int = 64
    buffer: int = 50_000
    learning_starts: int = 1_000
    train_freq: int = 4
    gradient_steps: int = 1
    target_update: int = 500
    exploration_fraction: float = 0.2
    final_eps: float = 0.05
    hidden: tuple[int, ...] = (64, 64)
    #: Every ``eval_every`` steps the greedy network runs ``eval_episodes`` episodes; the best
    #: weights so far are the result (DQN's greedy return often collapses late in training).
    eval_every: int = 5_000
    eval_episodes: int = 5


#: Per-task DQN settings, after the tuned values of rl-baselines3-zoo for these tasks (smaller
#: networks; step budgets cut for a shared 2-core machine).
DQN_SETTINGS = {
    "CartPole-v1": DQNConfig(steps=60_000, lr=2.3e-3, batch=64, buffer=100_000,
                             learning_starts=1_000, train_freq=256, gradient_steps=128,
                             target_update=10, exploration_fraction=0.16, final_eps=0.04,
                             hidden=(128, 128)),
    "MountainCar-v0": DQNConfig(steps=80_000, lr=4e-3, gamma=0.98, batch=128, buffer=10_000,
                                learning_starts=1_000, train_freq=16, gradient_steps=8,
                                target_update=600, exploration_fraction=0.2, final_eps=0.07),
    "Acrobot-v1": DQNConfig(steps=60_000, lr=6.3e-4, batch=128, buffer=50_000,
                            learning_starts=0, train_freq=4, gradient_steps=4,
                            target_update=250, exploration_fraction=0.12, final_eps=0.1),
    "LunarLander-v3": DQNConfig(steps=100_000, lr=6.3e-4, batch=128, buffer=50_000,
                                learning_starts=0, train_freq=4, gradient_steps=4,
                                target_update=250, exploration_fraction=0.12, final_eps=0.1,
                                hidden=(128, 128)),
}


@dataclass
class DQNResult:
    """A trained oracle and how it was trained."""

    net: QNetwork
    config: DQNConfig
    seconds: float
    episode_returns: np.ndarray
    best_eval_return: float = float("nan")
    #: The training step after which the kept weights were evaluated.
    best_step: int = 0

    def info(self) -> dict:
        return {"config": asdict(self.config), "seconds": self.seconds,
                "best_periodic_eval_return": self.best_eval_return, "best_step": self.best_step,
                "episodes": int(self.episode_returns.size),
                "last_100_training_return": float(self.episode_returns[-100:].mean())
                if self.episode_returns.size else None}


def eval_seed(seed: int, step: int) -> int:
    """Seed of the periodic evaluation after ``step`` training steps."""
    return seed + 104_729 + step


def train_dqn(spec: GymEnvSpec, config: DQNConfig | None = None, seed: int = 0,
              low=None, high=None) -> DQNResult:
    """Train a Q-network on one copy of the task (bounds: the spec's, or ``low``/``high``)."""
    cfg = config or DQN_SETTINGS.get(spec.name, DQNConfig())
    if low is None:
        low, high = spec.warmup_bounds(seed=seed + 7_919)
    rng = np.random.default_rng(seed)
    net = QNetwork(spec.obs_size, spec.n_actions, low, high, cfg.hidden, seed)
    target = [w.copy() for w in net.weights]
    opt = Adam(net.weights, cfg.lr)
    n = spec.obs_size
    cap = min(cfg.buffer, cfg.steps)
    s_buf, s2_buf = np.zeros((cap, n)), np.zeros((cap, n))
    a_buf = np.zeros(cap, dtype=np.int64)
    r_buf, d_buf = np.zeros(cap), np.zeros(cap)
    env = spec.make_gym()
    rets, ret = [], 0.0
    best = (-np.inf, None, 0)
    t0 = time.perf_counter()
    # BLAS threads only cost time on matrices this small (and spin on a busy machine)
    limit = threadpool_limits(limits=1)
    try:
        obs, _ = env.reset(seed=seed)
        s = spec.features(obs, 1)[0]
        explore = max(1, int(cfg.exploration_fraction * cfg.steps))
        for t in range(cfg.steps):
            eps = max(cfg.final_eps, 1.0 - t / explore * (1.0 - cfg.final_eps))
            a = int(rng.integers(spec.n_actions)) if rng.random() < eps else net.act(s)
            obs, r, term, trunc, _ = env.step(a + spec.action_start)
            s2 = spec.features(obs, 1)[0]
            i = t % cap
            s_buf[i], a_buf[i], r_buf[i], s2_buf[i], d_buf[i] = s, a, r, s2, float(term)
            ret += float(r)
            if term or trunc:
                rets.append(ret)
                ret = 0.0
                obs, _ = env.reset()
                s2 = spec.features(obs, 1)[0]
            s = s2
            if t + 1 >= max(cfg.learning_starts, cfg.batch) and (t + 1) % cfg.train_freq == 0:
                size = min(t + 1, cap)
                for _ in range(cfg.gradient_steps):
                    j = rng.integers(0, size, cfg.batch)
                    q_next = net.q(s2_buf[j])
                    q_targ = net._forward(s2_buf[j], target)[0]
                    chosen = q_targ[np.arange(cfg.batch), q_next.argmax(axis=1)]  # Double DQN
                    y = r_buf[j] + cfg.gamma * (1.0 - d_buf[j]) * chosen
                    grads, _ = net.gradients(s_buf[j], a_buf[j], y)
                    grads = [np.clip(g, -10.0, 10.0) for g in grads]
                    opt.step(grads)
            if (t + 1) % cfg.target_update == 0:
                target = [w.copy() for w in net.weights]
            if (t + 1) % cfg.eval_every == 0 or t + 1 == cfg.steps:
                score = rollouts(spec, net.act, episodes=cfg.eval_episodes,
                                 seed=eval_seed(seed, t + 1))[0].mean()
                if score > best[0]:
                    best = (score, [w.copy() for w in net.weights], t + 1)
    finally:
        env.close()
        limit.restore_original_limits()
    if best[1] is not None:
        net.weights[:] = best[1]
    return DQNResult(net, cfg, time.perf_counter() - t0, np.array(rets), float(best[0]), best[2])
