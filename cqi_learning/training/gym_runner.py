"""Training and evaluating the tree learners on any gymnasium task (the built-ins keep the kernels).

:func:`train_gym` steps ``num_envs`` copies of the task through ``gymnasium.vector`` and hands
each vector step's transitions to the numba kernels of :mod:`.gym_loops`: acting and the tree
update are compiled, only the environment runs in Python, so training runs close to the task's
own step rate (``benchmarks/learning_bench.py`` prints both).

The transitions of the ``num_envs`` episodes reach the tree interleaved, one after another; the
ε schedule counts transitions. Truncation by a time limit is not a terminal state: its tuple
bootstraps from the final observation.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..envs.gym_adapter import GymEnvSpec, make_gym_spec, rollouts
from ..envs.kernels import rng_new
from ..trees.cqi_adaptive import maintain
from .gym_loops import act_batch, expand_batch, learn_batch
from .learners import (
    LEARNER_DUMMIES,
    M_CQI,
    M_PYEATT,
    Evaluation,
    TrainConfig,
    TrainResult,
    build_learner,
    feature_plan,
    learner_arrays,
)


def train_gym(config: TrainConfig, progress=None, chunk_steps: int = 20_000) -> TrainResult:
    """:func:`~cqi_learning.training.train` for a gymnasium task (see the module docstring)."""
    spec = make_gym_spec(config.env, **config.env_settings)
    n = int(config.num_envs)
    low, high = spec.warmup_bounds(config.warmup_steps, seed=config.seed + 7_919, num_envs=n)
    spec = replace(spec, low=low, high=high)
    learner, expander, n_feat = build_learner(config, spec)
    plan = feature_plan(expander)
    agent_rng = rng_new(config.seed + 0x5EED_0000_0001)
    method = M_PYEATT if config.method == "pyeatt" else M_CQI
    cur = np.zeros((n, n_feat))
    nxt = np.zeros((n, n_feat))
    actions = np.zeros(n, dtype=np.int64)
    ep_ret, ep_len = np.zeros(n), np.zeros(n, dtype=np.int64)
    rets, sizes, ends = [], [], []
    total, done, next_report = int(config.steps), 0, chunk_steps
    venv = spec.make_vector(n, config.max_episode_steps)
    adaptive = getattr(learner, "adaptive", False)  # data-driven thresholds / undoing splits
    next_maintain = int(config.maintain_every)
    first = None  # (steps, seconds) when the first chunk ended: it includes compiling
    t0 = time.perf_counter()

    def result(steps_done=-1):
        return TrainResult(config, learner, expander, spec, np.array(rets),
                           np.array(sizes, dtype=np.int64), np.array(ends, dtype=np.int64),
                           time.perf_counter() - t0, steps_done, first_chunk=first)

    try:
        venv.action_space.seed(config.seed)
        obs, _ = venv.reset(seed=config.seed)
        expand_batch(spec.features(obs, n), plan, cur)
        while done < total:
            eps = max(config.eps_min, 1.0 - done / config.eps_decay_steps)
            act_batch(learner.node_int, learner.node_real, learner.leaf_q, cur, eps, agent_rng,
                      actions)
            obs, r, term, trunc, info = venv.step(actions + spec.action_start)
            raw_next = spec.features(obs, n)
            ended = np.logical_or(term, trunc)
            final = raw_next
            if ended.any():
                final = raw_next.copy()
                for i in np.flatnonzero(ended):
                    final[i] = spec.features(info["final_obs"][i], 1)[0]
            expand_batch(final, plan, nxt)
            take = min(n, total - done)
            reward = np.asarray(r, dtype=np.float64)
            if adaptive:
                learner.observe(cur[:take])
            i = 0
            while i < take:
                if not learner.has_room():
                    learner.grow()
                i = learn_batch(method, *learner_arrays(learner, LEARNER_DUMMIES), cur[:take],
                                actions[:take], reward[:take], nxt[:take],
                                np.asarray(term[:take], dtype=np.bool_), i)
            ep_ret += reward
            ep_len += 1
            done += take
            if adaptive and done >= next_maintain:
                next_maintain += int(config.maintain_every)
                maintain(learner)
            for j in np.flatnonzero(ended[:take]):
                rets.append(ep_ret[j])
                sizes.append(learner.n_nodes)
                ends.append(done)
                ep_ret[j], ep_len[j] = 0.0, 0
            expand_batch(raw_next, plan, cur)
            if done >= next_report or done >= total:
                next_report += chunk_steps
                first = first or (done, time.perf_counter() - t0)
                if progress is not None:
                    progress(done, result(done))
    except KeyboardInterrupt:
        return replace(result(done), interrupted=True)
    finally:
        venv.close()
    return result()


def evaluate_gym(learner, spec: GymEnvSpec, expander=None, *, steps: int = 50_000,
                 episodes: int | None = None, seed: int = 1_000_003, max_episode_steps: int = 0,
                 epsilon: float = 0.0) -> Evaluation:
    """Run a tree (``node_int``/``node_real``/``leaf_q``) in the task without learning."""
    plan = feature_plan(expander)
    n_feat = expander.size if expander is not None else spec.obs_size
    feats = np.zeros((1, n_feat))
    out = np.zeros(1, dtype=np.int64)
    rng = rng_new(seed + 0x5EED_0000_0001)

    def act(x):
        expand_batch(x.reshape(1, -1), plan, feats)
        act_batch(learner.node_int, learner.node_real, learner.leaf_q, feats, epsilon, rng, out)
        return out[0]

    rets, lens, pr, pl, _ = rollouts(spec, act, episodes=episodes,
                                     steps=None if episodes is not None else steps, seed=seed,
                                     max_episode_steps=max_episode_steps)
    return Evaluation(rets, lens, float(pr), int(pl))


def gym_random_step_rate(spec: GymEnvSpec, steps: int = 50_000, num_envs: int = 8,
                         seed: int = 0) -> float:
    """Random-action transitions per second of the task in the same vector env as training."""
    venv = spec.make_vector(num_envs)
    try:
        venv.reset(seed=seed)
        acts = np.random.default_rng(seed).integers(0, spec.n_actions,
                                                    size=(steps // num_envs + 1, num_envs))
        acts += spec.action_start
        venv.step(acts[0])
        t = time.perf_counter()
        for a in acts[1:]:
            venv.step(a)
        return (acts.shape[0] - 1) * num_envs / (time.perf_counter() - t)
    finally:
        venv.close()
