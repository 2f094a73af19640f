"""Saved policies: a JSON file with the tree, the feature expansion, the environment and how it
was learned, so ``evaluate``, ``export-tree`` and ``export-taig`` can work from the file alone.

Any tree learner writes the same file: the CQI family and the Pyeatt Method through
:func:`policy_document`, VIPER and any fitted scikit-learn ``DecisionTreeClassifier`` over an
environment's observations through :func:`sklearn_policy` / :func:`sklearn_policy_document`."""
from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np

from taig_core import atomic_write_text

from ..trees.cqi import FEAT, LEFT, RIGHT, SLOT, THR
from ..trees.decision_tree import sklearn_to_decision_tree
from .env_spec import EnvSpec, make_env_spec
from .learners import Evaluation, TreePolicy
from .runner import evaluate, versions

FORMAT = "cqi_learning.policy"
VERSION = 1


def policy_document(policy: TreePolicy, env: str, env_settings: dict, method: str,
                    hyper_parameters: dict, seed: int | None = None, extra: dict | None = None
                    ) -> dict:
    """The JSON-ready document of a learned policy."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "env": env,
        "env_settings": dict(env_settings),
        "method": method,
        "seed": seed,
        "hyper_parameters": hyper_parameters,
        "tree_size": policy.n_nodes,
        "policy": policy.to_dict(),
        "versions": versions(),
        **(extra or {}),
    }


def sklearn_policy(classifier, spec) -> TreePolicy:
    """A fitted ``sklearn.tree.DecisionTreeClassifier`` over ``spec``'s raw observations (its
    classes: 0-based action indices) as a :class:`TreePolicy` with the environment's feature and
    action names; ValueError when the tree does not fit the environment."""
    tree_ = getattr(classifier, "tree_", None)
    if tree_ is None or not hasattr(classifier, "classes_"):
        raise ValueError("expected a fitted scikit-learn DecisionTreeClassifier (no tree_ or "
                         "classes_: call fit first)")
    n_in = int(getattr(classifier, "n_features_in_", tree_.n_features))
    if n_in != spec.obs_size:
        raise ValueError(f"the tree reads {n_in} features, but {spec.name}'s observations have "
                         f"{spec.obs_size}")
    classes = np.asarray(classifier.classes_)
    if not np.issubdtype(classes.dtype, np.number) or np.any(classes != np.round(classes)) \
            or classes.min() < 0 or classes.max() >= spec.n_actions:
        raise ValueError(f"the tree's classes {classes.tolist()} are not action indices of "
                         f"{spec.name} (0 .. {spec.n_actions - 1})")
    return TreePolicy(sklearn_to_decision_tree(classifier, spec.feature_names, spec.action_names))


def sklearn_policy_document(classifier, env: str, env_settings: dict | None = None,
                            method: str = "sklearn", hyper_parameters: dict | None = None,
                            seed: int | None = None, extra: dict | None = None) -> dict:
    """The policy document of a scikit-learn tree learned over ``env``'s observations."""
    settings = dict(env_settings or {})
    policy = sklearn_policy(classifier, make_env_spec(env, **settings))
    return policy_document(policy, env, settings, method, dict(hyper_parameters or {}), seed,
                           extra)


def save_policy(path: str, document: dict) -> str:
    """Write a policy document atomically."""
    atomic_write_text(path, json.dumps(document, indent=1) + "\n")
    return path


def load_policy(path: str) -> tuple[TreePolicy, dict]:
    """Read a policy file; returns the policy and the whole document."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except FileNotFoundError:
        raise FileNotFoundError(f"no policy file at {path}") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not a JSON policy file ({exc})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ValueError(f"{path}: not a cqi_learning policy file (format field missing or wrong)")
    if doc.get("version") != VERSION:
        raise ValueError(f"{path}: unsupported policy file version {doc.get('version')!r}")
    try:
        return TreePolicy.from_dict(doc["policy"]), doc
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"{path}: malformed policy ({exc})") from None


def spec_of(doc: dict) -> EnvSpec:
    """The environment a policy document was learned in."""
    return make_env_spec(doc["env"], **doc.get("env_settings", {}))


def tree_arrays(policy: TreePolicy) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(node_int, node_real, leaf_q)`` in the numba layout, one leaf row per node."""
    t = policy.tree
    n = t.feature.shape[0]
    node_int = np.full((n, 4), -1, dtype=np.int64)
    node_real = np.zeros((n, 2))
    node_int[:, FEAT] = t.feature
    node_int[:, LEFT] = t.left
    node_int[:, RIGHT] = t.right
    node_real[:, THR] = t.threshold
    leaves = t.feature < 0
    node_int[leaves, SLOT] = np.flatnonzero(leaves)
    return node_int, node_real, np.ascontiguousarray(t.q)


def evaluate_policy(policy: TreePolicy, spec: EnvSpec, *, steps: int = 50_000,
                    episodes: int | None = None, seed: int = 1_000_003, epsilon: float = 0.05,
                    max_episode_steps: int = 0) -> Evaluation:
    """:func:`~cqi_learning.training.evaluate` for a saved (plain) tree policy."""
    node_int, node_real, leaf_q = tree_arrays(policy)
    frozen = SimpleNamespace(node_int=node_int, node_real=node_real, leaf_q=leaf_q)
    return evaluate(frozen, spec, policy.expander, steps=steps, episodes=episodes, seed=seed,
                    epsilon=epsilon, max_episode_steps=max_episode_steps)
