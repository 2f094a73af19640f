"""Training and evaluating the chapter-7 tree learners with whole episodes inside numba.

:func:`train` runs pCQI, CQI, CQI2 or the Pyeatt Method on Robot Navigation A/B or Vehicle
Intersection. The environment's own ``@njit`` kernels (:mod:`cqi_learning.envs.kernels`) are
called from the loop, so a step costs a few hundred nanoseconds plus the tree update. Python only
runs between chunks of steps: to grow the tree's arrays, to report progress and to log.

Exploration follows §7.5.1: ``ε = max(ε_min, 1 − step/d)`` with ``ε_min = 0.05``; γ, d and the
number of steps default to the thesis's values per environment (:data:`ENV_DEFAULTS`).
Any other gymnasium task trains through :mod:`.gym_runner` (vector stepping, same kernels).
The agent draws from its own generator, so the environment's stream is the one a gymnasium
environment reset with the same seed would draw.
"""
from __future__ import annotations

import platform
import time
from dataclasses import replace

import numpy as np

from ..envs.gym_adapter import GymEnvSpec
from ..envs.kernels import rng_new
from .env_spec import EnvSpec, is_builtin_env, make_env_spec
from .gym_runner import evaluate_gym, train_gym
from .learners import (  # defined there, re-exported here
    LEARNER_DUMMIES,
    M_CQI,
    M_PYEATT,
    METHODS,
    Evaluation,
    TrainConfig,
    TrainResult,
    TreePolicy,
    build_learner,
    default_n_splits,
    feature_plan,
    learner_arrays,
)
from .loops import L_LOGGED, L_RESET, L_STEP, greedy_rollouts, random_rollout_steps, train_chunk

# --------------------------------------------------------------------------------------------
# Python API
# --------------------------------------------------------------------------------------------


def train(config: TrainConfig, progress=None, chunk_steps: int = 20_000) -> TrainResult:
    """Train one tree. ``progress(steps_done, result_so_far)`` is called after every chunk.

    Ctrl-C (KeyboardInterrupt) ends training at the end of the running chunk and returns what
    was learned so far, with ``interrupted`` set and ``steps_done`` counting the steps taken.
    Gymnasium tasks other than the built-ins train through :func:`.gym_runner.train_gym`.
    """
    if not is_builtin_env(config.env):
        return train_gym(config, progress, chunk_steps)
    spec = make_env_spec(config.env, **config.env_settings)
    learner, expander, n_feat = build_learner(config, spec)
    fstate, istate = spec.new_state()
    env_rng = rng_new(config.seed)
    agent_rng = rng_new(config.seed + 0x5EED_0000_0001)
    raw = np.zeros(spec.obs_size)
    cur = np.zeros(n_feat)
    nxt = np.zeros(n_feat)
    loop = np.zeros(5)
    loop[L_RESET] = 1.0
    sched = np.array([config.eps_min, float(config.eps_decay_steps), float(config.max_episode_steps)])
    plan = feature_plan(expander)
    rets, sizes, ends = [], [], []
    method = M_PYEATT if config.method == "pyeatt" else M_CQI
    total = int(config.steps)
    done = 0
    first = None
    t0 = time.perf_counter()
    try:
        while done < total:
            n = min(chunk_steps, total - done)
            log_ret = np.zeros(n)
            log_size = np.zeros(n, dtype=np.int64)
            log_step = np.zeros(n, dtype=np.int64)
            loop[L_LOGGED] = 0.0
            chunk_done = 0
            while chunk_done < n:
                if not learner.has_room():
                    learner.grow()
                chunk_done += train_chunk(method, spec.kind, fstate, istate, spec.eparams,
                                          env_rng, agent_rng, *learner_arrays(learner, LEARNER_DUMMIES),
                                          plan, raw, cur, nxt, loop, sched, log_ret, log_size,
                                          log_step, n - chunk_done)
            k = int(loop[L_LOGGED])
            rets.append(log_ret[:k].copy())
            sizes.append(log_size[:k].copy())
            ends.append(log_step[:k].copy())
            done += n
            first = first or (done, time.perf_counter() - t0)
            if progress is not None:
                progress(done, _result(config, learner, expander, spec, rets, sizes, ends,
                                       time.perf_counter() - t0, done, first))
    except KeyboardInterrupt:
        # numba defers the signal to the end of the running kernel: the tree is consistent
        return replace(_result(config, learner, expander, spec, rets, sizes, ends,
                               time.perf_counter() - t0, int(loop[L_STEP]), first),
                       interrupted=True)
    return _result(config, learner, expander, spec, rets, sizes, ends, time.perf_counter() - t0,
                   first_chunk=first)


def _result(config, learner, expander, spec, rets, sizes, ends, seconds,
            steps_done=-1, first_chunk=None) -> TrainResult:
    cat = np.concatenate
    return TrainResult(config, learner, expander, spec,
                       cat(rets) if rets else np.zeros(0),
                       cat(sizes) if sizes else np.zeros(0, dtype=np.int64),
                       cat(ends) if ends else np.zeros(0, dtype=np.int64), seconds, steps_done,
                       first_chunk=first_chunk)


#: Exploration during evaluation. The thesis evaluates "over the course of 50,000 steps"; the
#: reference code does so with ε = 0.05 and no learning, which also keeps a greedy policy that
#: would hold every light red forever from stalling a Vehicle Intersection evaluation.
EVAL_EPSILON = 0.05


def evaluate(learner_or_result, spec: EnvSpec | None = None, expander=None, *, steps: int = 50_000,
             episodes: int | None = None, seed: int = 1_000_003, max_episode_steps: int = 0,
             epsilon: float = EVAL_EPSILON) -> Evaluation:
    """Evaluate a tree in numba without learning: the episodes completed within ``steps`` steps
    (the thesis: 50,000), or exactly ``episodes`` episodes, acting ε-greedily (``epsilon=0`` for
    the pure greedy policy)."""
    if not 0.0 <= epsilon <= 1.0:
        raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
    if isinstance(learner_or_result, TrainResult):
        res = learner_or_result
        learner, spec, expander = res.learner, res.spec, res.expander
        if max_episode_steps == 0:
            max_episode_steps = res.config.max_episode_steps
    else:
        learner = learner_or_result
        if spec is None:
            raise ValueError("evaluate() needs the EnvSpec when given a bare learner")
    if isinstance(spec, GymEnvSpec):  # no kernels: the task steps in Python
        return evaluate_gym(learner, spec, expander, steps=steps, episodes=episodes, seed=seed,
                            max_episode_steps=max_episode_steps, epsilon=epsilon)
    fstate, istate = spec.new_state()
    n_feat = expander.size if expander is not None else spec.obs_size
    cap = int(episodes) if episodes is not None else int(steps)
    out_ret = np.zeros(cap)
    out_len = np.zeros(cap, dtype=np.int64)
    n, pr, pl = greedy_rollouts(spec.kind, fstate, istate, spec.eparams, rng_new(seed),
                                rng_new(seed + 0x5EED_0000_0001), float(epsilon),
                                learner.node_int, learner.node_real, learner.leaf_q,
                                feature_plan(expander), np.zeros(spec.obs_size), np.zeros(n_feat),
                                int(steps) if episodes is None else 2**62,
                                cap, int(max_episode_steps), out_ret, out_len)
    return Evaluation(out_ret[:n].copy(), out_len[:n].copy(), float(pr), int(pl))


def random_step_rate(spec: EnvSpec, steps: int = 1_000_000, seed: int = 0) -> float:
    """Random-action steps per second of the bare environment kernels (after a warm-up)."""
    fstate, istate = spec.new_state()
    raw = np.zeros(spec.obs_size)
    random_rollout_steps(spec.kind, fstate, istate, spec.eparams, rng_new(seed), rng_new(seed + 1),
                         spec.n_actions, raw, 100)
    t = time.perf_counter()
    random_rollout_steps(spec.kind, fstate, istate, spec.eparams, rng_new(seed), rng_new(seed + 1),
                         spec.n_actions, raw, steps)
    return steps / (time.perf_counter() - t)


def versions() -> dict:
    """Versions recorded in results files."""
    import numba  # deferred: only when a results file is written

    out = {"python": platform.python_version(), "numpy": np.__version__,
           "numba": numba.__version__}
    try:
        from importlib.metadata import version  # deferred: only when a results file is written

        out["taig_ros"] = version("taig_ros")
    except Exception:  # pragma: no cover - not installed as a distribution
        out["taig_ros"] = "unknown"
    try:
        import gymnasium  # deferred: optional (the learn extra)

        out["gymnasium"] = gymnasium.__version__
    except ImportError:  # pragma: no cover
        pass
    return out


__all__ = ["EVAL_EPSILON", "METHODS", "Evaluation", "TrainConfig", "TrainResult", "TreePolicy",
           "default_n_splits", "evaluate", "random_step_rate", "train", "versions"]
