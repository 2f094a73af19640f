"""VIPER as a learner beside the CQI family: ``taig-learn train --method viper`` distils a DQN
oracle (loaded from a file, or trained and saved) into a tree and writes the same policy file as
CQI, so ``evaluate``, ``export-tree``, ``export-taig`` and ``taig run`` take it."""
from __future__ import annotations

import json
import os

from taig_core import atomic_write_text

from ..baselines.qnet import DQN_SETTINGS, DQNConfig, QNetwork, train_dqn
from ..baselines.viper import viper
from ..envs.gym_adapter import GymEnvSpec, make_gym_spec
from ..training.policy_file import policy_document, sklearn_policy

#: ``taig-learn train --method viper``'s defaults (those of ``reproduce interpretable``).
TRAIN_DEFAULTS = {"max_leaves": 8, "iterations": 8, "episodes_per_iteration": 10,
                  "max_samples": 20_000, "validation_episodes": 10}


def load_or_train_oracle(spec: GymEnvSpec, path: str | None = None, seed: int = 0, log=None):
    """``(network, how it was made)``: the DQN oracle saved at ``path`` (the JSON written by
    ``reproduce interpretable`` or by this function), else one trained now with the task's
    :data:`~cqi_learning.baselines.qnet.DQN_SETTINGS` and saved at ``path`` when given."""
    if path and os.path.exists(path):
        try:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            net = QNetwork.from_dict(doc["net"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"{path}: not a DQN oracle file ({exc})") from None
        if net.weights[0].shape[0] != spec.obs_size or net.n_actions != spec.n_actions:
            raise ValueError(f"{path}: the oracle's network does not fit {spec.name} "
                             f"({net.weights[0].shape[0]} inputs, {net.n_actions} actions)")
        return net, {"oracle": path, "oracle_env": doc.get("env")}
    config = DQN_SETTINGS.get(spec.name, DQNConfig())
    if log:
        log(f"training the DQN oracle for {spec.name} ({config.steps} steps)")
    res = train_dqn(spec, config, seed=seed)
    if path:
        atomic_write_text(path, json.dumps({"env": spec.name, "seed": seed, "dqn": res.info(),
                                            "net": res.net.to_dict()}))
    return res.net, {"oracle": path, "oracle_env": spec.name, "dqn": res.info()}


def viper_policy_document(env: str, env_settings: dict | None = None, *, oracle_path=None,
                          seed: int = 0, log=None, **settings) -> dict:
    """Run VIPER on ``env`` and return its policy document (the CQI family's file format)."""
    hp = {**TRAIN_DEFAULTS, **{k: v for k, v in settings.items() if v is not None}}
    unknown = set(hp) - set(TRAIN_DEFAULTS) - {"max_episode_steps"}
    if unknown:
        raise ValueError(f"unknown VIPER setting(s) {sorted(unknown)}")
    env_settings = dict(env_settings or {})
    spec = make_gym_spec(env, **env_settings)
    oracle, how = load_or_train_oracle(spec, oracle_path, seed=0, log=log)
    res = viper(spec, oracle, seed=seed, **hp)
    policy = sklearn_policy(res.tree, spec)
    extra = {**how, "train_seconds": res.seconds, "best_iteration": res.best_iteration,
             "viper_iterations": res.iterations, "leaves": res.n_leaves}
    return policy_document(policy, env, env_settings, "viper", hp, seed, extra)
