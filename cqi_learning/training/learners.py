"""What a training run is made of, shared by the numba runner (:mod:`.runner`) and the gymnasium
runner (:mod:`.gym_runner`): its :class:`TrainConfig`, the learner built from it and that
learner's kernel arrays, and what it yields (:class:`TrainResult`, :class:`TreePolicy`,
:class:`Evaluation`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ..trees.cqi import CQIParams, CQITree
from ..trees.decision_tree import DecisionTree
from ..trees.fcf import StateExpander, fcfs_from_names
from ..trees.pyeatt import PyeattParams, PyeattTree
from .env_spec import EnvSpec, env_defaults, is_builtin_env
from .hyperparameters import table_d3_entry

METHODS = ("pcqi", "cqi", "cqi2", "pyeatt")
M_CQI, M_PYEATT = 0, 1


@dataclass(frozen=True)
class TrainConfig:
    """Everything that defines one training run. ``None`` fields take the thesis's defaults."""

    method: str = "cqi"
    env: str = "RobotNavigationA-v0"
    steps: int | None = None
    seed: int = 0
    alpha: float = 0.01
    gamma: float | None = None
    split_threshold_max: float = 1.0
    #: ``n_S``; ``None``: 2 for pCQI and CQI2, Table D.3's CQI (R) value for CQI on a built-in
    #: environment, else 4. CQI with ``n_S = 2`` is refused: that is pCQI.
    n_splits: int | None = None
    visit_decay: float = 0.999
    split_threshold_decay: float = 0.9999
    history_min: int = 3000
    significance: float = 0.05
    eps_min: float = 0.05
    eps_decay_steps: int | None = None
    max_episode_steps: int = 0
    fcfs: tuple[str, ...] = ("sum", "equal", "difference", "greater")
    env_settings: dict = field(default_factory=dict)
    #: Research switch for the CQI family, off by default: emulate the reference implementation's
    #: bugs (True: both; "midpoint" / "bounds": one). See :class:`~cqi_learning.trees.cqi.CQIParams`.
    reference_bugs: bool | str = False
    #: CQI family: a leaf budget (0: none) and the size-regularised split value's λ (§9.2);
    #: see :class:`~cqi_learning.trees.cqi.CQIParams`.
    max_leaves: int = 0
    size_penalty: float = 0.0
    #: CQI family on the gymnasium path: adaptive CQI (beyond the thesis, off by default):
    #: data-driven candidate thresholds after B visits of a leaf, and undoing splits whose value
    #: fell to at most ``undo_below``; see :mod:`cqi_learning.trees.cqi_adaptive`.
    data_thresholds: int = 0
    undo_below: float = 0.0
    #: transitions between two :meth:`~cqi_learning.trees.cqi.CQITree.maintain` calls
    maintain_every: int = 1000
    #: Gymnasium tasks other than the built-ins: copies stepped together, and the random steps
    #: that set the bounds of unbounded observation dimensions (:mod:`cqi_learning.envs.gym_adapter`).
    num_envs: int = 8
    warmup_steps: int = 10_000

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}; known: {list(METHODS)}")
        env, d = env_defaults(self.env, self.steps)
        object.__setattr__(self, "env", env)
        if self.num_envs < 1 or self.warmup_steps < 0:
            raise ValueError(f"num_envs must be >= 1 and warmup_steps >= 0, got "
                             f"{self.num_envs} and {self.warmup_steps}")
        for key in ("steps", "gamma", "eps_decay_steps"):
            if getattr(self, key) is None:
                object.__setattr__(self, key, d[key])
        if self.n_splits is None:
            object.__setattr__(self, "n_splits", default_n_splits(self.method, self.env))
        if self.method == "cqi" and self.n_splits == 2:
            raise ValueError("CQI with n_splits (n_S) = 2 is pCQI: one midpoint split per "
                             "dimension, no choice of split value; use method 'pcqi', or "
                             "n_splits >= 3 for CQI")
        if self.method == "pyeatt" and (self.max_leaves or self.size_penalty):
            raise ValueError("max_leaves and size_penalty apply to the CQI family, not to the "
                             "Pyeatt Method")
        if self.method == "pcqi" and self.n_splits != 2:
            raise ValueError(f"pCQI has exactly one midpoint split per dimension (n_splits = 2), "
                             f"got n_splits = {self.n_splits}")
        if int(self.steps) != self.steps or self.steps < 0:
            raise ValueError(f"steps must be a non-negative integer, got {self.steps}")
        if self.eps_decay_steps <= 0:
            raise ValueError(f"eps_decay_steps must be > 0, got {self.eps_decay_steps}")
        if not 0.0 <= self.eps_min <= 1.0:
            raise ValueError(f"eps_min must be in [0, 1], got {self.eps_min}")
        if self.max_episode_steps < 0:
            raise ValueError(f"max_episode_steps must be >= 0, got {self.max_episode_steps}")
        object.__setattr__(self, "fcfs", tuple(self.fcfs))
        fcfs_from_names(self.fcfs)
        if self.reference_bugs is not False:
            if self.method == "pyeatt":
                raise ValueError("reference_bugs emulates bugs of the CQI reference code; it does "
                                 "not apply to the Pyeatt Method")
            CQIParams(reference_bugs=self.reference_bugs)  # validates the value
        if self.data_thresholds or self.undo_below:
            if self.method == "pyeatt":
                raise ValueError("data_thresholds and undo_below apply to the CQI family")
            if is_builtin_env(self.env):
                raise ValueError("data_thresholds and undo_below run on the gymnasium path only "
                                 "(the built-in environments' numba loops do not call them)")
            CQIParams(data_thresholds=self.data_thresholds, undo_below=self.undo_below,
                      reference_bugs=self.reference_bugs)  # validates the values
            if int(self.maintain_every) != self.maintain_every or self.maintain_every < 1:
                raise ValueError(f"maintain_every must be an integer >= 1, got {self.maintain_every}")

    def cqi_params(self) -> CQIParams:
        return CQIParams(alpha=self.alpha, gamma=self.gamma,
                         split_threshold_max=self.split_threshold_max, n_splits=self.n_splits,
                         visit_decay=self.visit_decay,
                         split_threshold_decay=self.split_threshold_decay,
                         reference_bugs=self.reference_bugs, max_leaves=self.max_leaves,
                         size_penalty=self.size_penalty, data_thresholds=self.data_thresholds,
                         undo_below=self.undo_below)

    def pyeatt_params(self) -> PyeattParams:
        return PyeattParams(alpha=self.alpha, gamma=self.gamma, history_min=self.history_min,
                            significance=self.significance)

    def hyper_parameters(self) -> dict:
        """The hyper-parameters that matter for this method (for results files)."""
        common = {"alpha": self.alpha, "gamma": self.gamma, "eps_min": self.eps_min,
                  "eps_decay_steps": self.eps_decay_steps, "steps": self.steps}
        if not is_builtin_env(self.env):
            common.update(num_envs=self.num_envs, warmup_steps=self.warmup_steps)
        if self.method == "pyeatt":
            return {**common, "history_min": self.history_min, "significance": self.significance}
        out = {**common, "split_threshold_max": self.split_threshold_max,
               "n_splits": self.n_splits, "visit_decay": self.visit_decay,
               "split_threshold_decay": self.split_threshold_decay}
        if self.method == "cqi2":
            out["fcfs"] = list(self.fcfs)
        if self.reference_bugs:
            out["reference_bugs"] = self.reference_bugs
        if self.max_leaves:
            out["max_leaves"] = self.max_leaves
        if self.size_penalty:
            out["size_penalty"] = self.size_penalty
        if self.data_thresholds:
            out["data_thresholds"] = self.data_thresholds
        if self.undo_below:
            out["undo_below"] = self.undo_below
        if self.data_thresholds or self.undo_below:
            out["maintain_every"] = self.maintain_every
        return out

    def to_dict(self) -> dict:
        out = asdict(self)
        out["fcfs"] = list(self.fcfs)
        return out

    def with_(self, **changes) -> TrainConfig:
        return replace(self, **changes)


def default_n_splits(method: str, env: str) -> int:
    """``n_S`` when none is given: pCQI and CQI2 2; CQI Table D.3's CQI (R) value on a built-in
    environment (RN-A 4, RN-B 6, VI 6), 4 on any other task."""
    if method != "cqi":
        return 2
    if not is_builtin_env(env):
        return 4
    return int(table_d3_entry(env, method)["n_splits"])


class TreePolicy:
    """A frozen tree policy over the *real* observation (expands it first for CQI2)."""

    def __init__(self, tree: DecisionTree, expander: StateExpander | None = None):
        self.tree = tree
        self.expander = expander

    def features(self, obs) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float64).reshape(-1)
        return self.expander.expand(obs) if self.expander is not None else obs

    def act(self, obs) -> int:
        return self.tree.act(self.features(obs))

    @property
    def n_nodes(self) -> int:
        return self.tree.n_nodes

    def to_dict(self) -> dict:
        return {"tree": self.tree.to_dict(),
                "fcfs": [f.name for f in self.expander.fcfs] if self.expander else None,
                "n_real": self.expander.n_real if self.expander else None}

    @classmethod
    def from_dict(cls, data: dict) -> TreePolicy:
        tree = DecisionTree.from_dict(data["tree"])
        exp = None
        if data.get("fcfs"):
            names = tree.feature_names[: data["n_real"]] if tree.feature_names else None
            exp = StateExpander(data["n_real"], fcfs_from_names(data["fcfs"]), names)
        return cls(tree, exp)


@dataclass
class TrainResult:
    """Outcome of :func:`train`."""

    config: TrainConfig
    learner: CQITree | PyeattTree
    expander: StateExpander | None
    spec: EnvSpec
    episode_returns: np.ndarray
    episode_sizes: np.ndarray
    episode_end_steps: np.ndarray
    seconds: float
    steps_done: int = -1
    interrupted: bool = False
    #: ``(steps, seconds)`` at the end of the first chunk, which includes compiling (or loading)
    #: the numba kernels; None until it ended.
    first_chunk: tuple[int, float] | None = None

    def __post_init__(self):
        if self.steps_done < 0:
            self.steps_done = int(self.config.steps)

    @property
    def steps_per_second(self) -> float:
        """Steps per second over the whole run, compiling the kernels included."""
        return self.steps_done / self.seconds if self.seconds > 0 else math.inf

    @property
    def steady_steps_per_second(self) -> float | None:
        """Steps per second after the first chunk (the training rate without compiling);
        None when the run was a single chunk."""
        if self.first_chunk is None:
            return None
        steps, seconds = self.first_chunk
        if self.steps_done <= steps or self.seconds <= seconds:
            return None
        return (self.steps_done - steps) / (self.seconds - seconds)

    @property
    def tree_size(self) -> int:
        return self.learner.n_nodes

    def policy(self) -> TreePolicy:
        names = self.expander.names if self.expander else self.spec.feature_names
        tree = self.learner.to_decision_tree(names, self.spec.action_names)
        return TreePolicy(tree, self.expander)

    def size_reward_curve(self, window: int = 100) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(step, tree size, running mean of the last `window` training returns)`` per episode."""
        r = self.episode_returns
        if r.size == 0:
            return np.zeros(0), np.zeros(0), np.zeros(0)
        c = np.cumsum(np.insert(r, 0, 0.0))
        idx = np.arange(1, r.size + 1)
        lo = np.maximum(0, idx - window)
        mean = (c[idx] - c[lo]) / (idx - lo)
        return self.episode_end_steps, self.episode_sizes, mean


def build_learner(config: TrainConfig, spec: EnvSpec):
    expander = None
    low, high = spec.low, spec.high
    if config.method == "cqi2":
        expander = StateExpander(spec.obs_size, fcfs_from_names(config.fcfs), spec.feature_names)
        low, high = expander.expand_bounds(spec.low, spec.high)
    n_feat = len(low)
    if config.method == "pyeatt":
        return PyeattTree(n_feat, spec.n_actions, config.pyeatt_params()), expander, n_feat
    if config.reference_bugs and spec.integer_obs:
        # The reference narrows the space's own integer arrays (cqi.py, bug 2); the expanded
        # bounds of integer bounds are integers too (sums, differences, 0/1).
        low, high = np.asarray(low).astype(np.int64), np.asarray(high).astype(np.int64)
    return CQITree(low, high, spec.n_actions, config.cqi_params()), expander, n_feat


def learner_arrays(learner, dummies):
    """The fourteen learner arrays of :func:`train_chunk` (dummies for the other method)."""
    if isinstance(learner, PyeattTree):
        d = dummies
        return (learner.node_int, learner.node_real, learner.leaf_q, d["leaf_box"], d["cand_thr"],
                d["cand_q"], d["cand_v"], learner.slot_node, learner.cnt, d["par"],
                learner.hist_s, learner.hist_dq, learner.hist_n, learner.ppar)
    d = dummies
    return (learner.node_int, learner.node_real, learner.leaf_q, learner.leaf_box,
            learner.cand_thr, learner.cand_q, learner.cand_v, learner.slot_node, learner.cnt,
            learner.par, d["hist_s"], d["hist_dq"], d["hist_n"], d["ppar"])


LEARNER_DUMMIES = {
    "leaf_box": np.zeros((1, 2, 1)),
    "cand_thr": np.zeros((1, 1)),
    "cand_q": np.zeros((1, 2, 1, 1)),
    "cand_v": np.zeros((1, 4, 1)),
    "par": np.zeros(8),
    "hist_s": np.zeros((1, 1, 1), dtype=np.float32),
    "hist_dq": np.zeros((1, 1)),
    "hist_n": np.zeros(1, dtype=np.int64),
    "ppar": np.zeros(5),
}


def feature_plan(expander: StateExpander | None) -> np.ndarray:
    return expander.plan if expander is not None else np.zeros((0, 3), dtype=np.int64)


@dataclass
class Evaluation:
    """Greedy evaluation of a tree: returns of the episodes completed within the step budget."""

    returns: np.ndarray
    lengths: np.ndarray
    partial_return: float
    partial_length: int

    @property
    def mean_return(self) -> float:
        """Mean over complete episodes; the cut-off episode's return if none completed."""
        if self.returns.size:
            return float(self.returns.mean())
        return float(self.partial_return)

    @property
    def n_episodes(self) -> int:
        return int(self.returns.size)
