"""One trial = train one tree with one seed, then evaluate it; the unit every experiment repeats."""
from __future__ import annotations

import time

import numpy as np

from ..training import ENV_DEFAULTS, TrainConfig, canonical_env_name, evaluate, train

#: Scale of the default (reduced) experiments relative to the thesis: steps and ε-decay length
#: are multiplied by this, trials and evaluation steps are set below.
REDUCED_SCALE = 0.1
#: Ten trials: with three, Welch's t-test leaves most claimed orderings within noise (issue 21).
REDUCED_TRIALS = 10
REDUCED_EVAL_STEPS = 10_000
FULL_TRIALS = 10
FULL_EVAL_STEPS = 50_000


def scaled_budget(env: str, scale: float) -> dict:
    """Training steps and ε-decay length for ``env`` at ``scale`` × the thesis's (§7.5.1)."""
    if not 0 < scale <= 10:
        raise ValueError(f"scale must be in (0, 10], got {scale}")
    d = ENV_DEFAULTS[canonical_env_name(env)]
    return {"steps": max(1000, int(round(d["steps"] * scale))),
            "eps_decay_steps": max(100, int(round(d["eps_decay_steps"] * scale)))}


def run_trial(config: dict, eval_steps: int = REDUCED_EVAL_STEPS, eval_seed: int | None = None,
              keep_policy: bool = False, curve_window: int = 100) -> dict:
    """Train with ``TrainConfig(**config)``, evaluate for ``eval_steps`` steps; a results row.

    The evaluation seed defaults to ``1_000_003 + seed`` so that trials never share episodes with
    training. ``keep_policy`` adds the learned :class:`~cqi_learning.training.TreePolicy` (under
    ``"policy"``) for callers that transform or export it.
    """
    cfg = TrainConfig(**config)
    t0 = time.perf_counter()
    res = train(cfg)
    seconds = time.perf_counter() - t0
    ev = evaluate(res, steps=eval_steps,
                  seed=(1_000_003 + cfg.seed) if eval_seed is None else eval_seed)
    steps_c, sizes_c, ret_c = res.size_reward_curve(curve_window)
    row = {
        "env": cfg.env,
        "method": cfg.method,
        "seed": cfg.seed,
        **{f"hp_{k}": v for k, v in cfg.hyper_parameters().items()},
        "tree_size": res.tree_size,
        "avg_reward": ev.mean_return,
        "eval_episodes": ev.n_episodes,
        "eval_steps": eval_steps,
        "train_seconds": round(seconds, 3),
        "train_steps_per_second": round(cfg.steps / seconds, 1) if seconds > 0 else None,
        "curve": _thin_curve(steps_c, sizes_c, ret_c),
    }
    if keep_policy:
        row["policy"] = res.policy()
    return row


def _thin_curve(steps, sizes, rets, max_points: int = 400) -> list[list[float]]:
    """At most ``max_points`` (step, tree size, running mean return) triples, evenly spaced."""
    if len(steps) == 0:
        return []
    idx = np.unique(np.linspace(0, len(steps) - 1, min(max_points, len(steps))).astype(int))
    return [[int(steps[i]), int(sizes[i]), float(rets[i])] for i in idx]


def summarize(rows: list[dict]) -> dict:
    """Mean / standard deviation of tree size and reward over trials (population std, as a
    table of 10 trials reports), and the values themselves."""
    sizes = np.array([r["tree_size"] for r in rows], dtype=float)
    rewards = np.array([r["avg_reward"] for r in rows], dtype=float)
    if not rows:
        nan = float("nan")
        return {"trials": 0, "size_mean": nan, "size_std": nan, "size_min": nan, "size_max": nan,
                "reward_mean": nan, "reward_std": nan, "reward_min": nan, "reward_max": nan}
    return {
        "trials": len(rows),
        "size_mean": float(sizes.mean()),
        "size_std": float(sizes.std()),
        "size_min": float(sizes.min()),
        "size_max": float(sizes.max()),
        "reward_mean": float(rewards.mean()),
        "reward_std": float(rewards.std()),
        "reward_min": float(rewards.min()),
        "reward_max": float(rewards.max()),
        # the trials' values, which the claimed orderings are tested on
        "size_values": sizes.tolist(),
        "reward_values": rewards.tolist(),
    }
