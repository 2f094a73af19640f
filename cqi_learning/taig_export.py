"""Chapter 8: turn a learned decision-tree policy into a TAIG with two WHILE loops in sequence.

* :func:`find_subtask_feature` is Algorithm 8 (FindSubtaskFeature): run the policy ``n`` times,
  mark every dimension of the state the tree reads that changed exactly once in an episode, and
  take the first marked dimension ``D``; ``comp`` says whether its value went up, ``u_D`` is the
  midpoint between its initial and final values. (The printed line 9 lost its operator in the
  thesis; its text calls ``u_D`` "a midway point between these two values".) Episodes that
  end at their first step are not counted: with a single transition every coordinate that moved
  "changed exactly once", which would make, say, the agent's x position the stage feature.
  ``require_monotone=True`` adds §8.2's prerequisite literally ("constant at some value in the
  first stage, and constant at some different value in the second stage"): a dimension that
  changed more than once in any observed episode is not marked.
* :func:`split_tree_for_while` is Algorithm 9 (SplitTreesForWhile): every branch on ``D`` is
  replaced by the child the given stage takes. Algorithm 9 takes the left child for the
  lower-valued stage and the right child otherwise, ignoring the branch's threshold; that is
  right whenever the threshold lies between the two stage values, which holds for the tree's own
  splits of a two-valued dimension inside its box. Given the stage's value, this function routes
  by the threshold itself (``value < threshold`` → left), which is the same choice in that case
  and never a wrong one otherwise.
* :func:`tree_to_taig` is Algorithm 7: a real :class:`taig_core.Graph` ::

      HALT WHEN task_is_done
      WHILE (NOT) dimension_less_than [D, u_D]     # W1: still in the first stage
          <π_t1 as nested IF / ELSE / END_IF, leaves = the environment's action primitives>
      END_WHILE
      WHILE NOT task_is_done                       # W2
          <π_t2 likewise>
      END_WHILE

  The halt condition ends the graph as soon as the episode ends (also during the first loop,
  e.g. when the robot falls into the hole before passing it). Conditions are the thesis's
  "dimension d is less than u" primitive, ``dimension_less_than(d, u)``; with
  ``condition_style="per_dimension"`` there is instead one single-argument primitive per
  dimension (``s<d>_less_than(u)``), the other form §8.2 describes.
* :class:`EnvPrimitiveLibrary` and :class:`EnvMemory` run such a graph in the gymnasium
  environment with :class:`taig_core.Executor`; :func:`run_taig_episode` does one episode and
  :func:`run_tree_episode` runs the tree itself on the same seed, for comparison.
  :mod:`cqi_learning.taig_run` wraps both for the ``taig run`` command (no-argument
  constructors that read the run file ``taig-learn export-taig`` writes).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from taig_core import (
    ActionPrimitive,
    BaseMemory,
    BasePrimitiveLibrary,
    ConditionalPrimitive,
    Executor,
    Graph,
    NodeType,
    Outcome,
)

from .training import TreePolicy
from .trees.decision_tree import DecisionTree

LESS_THAN_PID = "dimension_less_than"
DONE_PID = "task_is_done"
#: Node types not counted in the thesis's TAIG sizes (Table 8.1).
UNCOUNTED = (NodeType.ELSE, NodeType.END_IF, NodeType.END_WHILE)


def action_pid(name: str) -> str:
    """A primitive id from an action's description: lower case, words joined by ``_``."""
    pid = re.sub(r"[^0-9a-zA-Z]+", "_", name.strip()).strip("_").lower()
    if not pid:
        raise ValueError(f"cannot make a primitive id from action name {name!r}")
    return pid if not pid[0].isdigit() else f"a_{pid}"


# --------------------------------------------------------------------------------------------
# Algorithm 8
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SubtaskFeature:
    """Result of FindSubtaskFeature: the stage dimension and how it changes."""

    dimension: int
    comp: bool
    u: float
    initial: float
    final: float
    episodes: int
    single_change_episodes: int


def changed_exactly_once(states: np.ndarray) -> np.ndarray:
    """``t_B`` of Algorithm 8 for one episode: per dimension, did the value change exactly once?

    ``states`` holds the episode's states in order, one row per time step (initial state first).
    """
    return changes_per_dimension(states) == 1


def changes_per_dimension(states: np.ndarray) -> np.ndarray:
    """How many times each dimension's value changed from one time step to the next."""
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2:
        raise ValueError("states must be a 2-D array (time step × dimension)")
    if states.shape[0] < 2:
        return np.zeros(states.shape[1], dtype=np.int64)
    return (np.diff(states, axis=0) != 0).sum(axis=0)


class EpsilonActor:
    """ε-greedy action choice with its own generator, seeded per episode.

    Every step draws one uniform number, and a second one (the random action) when it is below
    ε, so a tree and the TAIG made from it draw the same numbers on the same seed.
    """

    def __init__(self, n_actions: int, epsilon: float = 0.0, seed: int | None = None):
        if not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
        self.n_actions = int(n_actions)
        self.epsilon = float(epsilon)
        self.rng = np.random.default_rng(None if seed is None else [int(seed), 0xE95])

    def choose(self, greedy_action: int) -> int:
        if self.epsilon > 0.0 and self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        return int(greedy_action)


def episode_feature_states(policy: TreePolicy, env, seed: int | None, max_steps: int = 500,
                           epsilon: float = 0.0) -> tuple[np.ndarray, float]:
    """Run the policy (ε-greedy) for one episode of at most ``max_steps`` steps; the tree's
    feature vectors in order (initial state first) and the return."""
    actor = EpsilonActor(policy.tree.n_actions, epsilon, seed)
    obs, _ = env.reset(seed=seed)
    rows = [policy.features(obs)]
    total = 0.0
    for _ in range(max_steps):
        obs, r, terminated, truncated, _ = env.step(actor.choose(policy.act(obs)))
        total += float(r)
        rows.append(policy.features(obs))
        if terminated or truncated:
            break
    return np.asarray(rows), total


#: Exploration while observing the policy in FindSubtaskFeature and in evaluations: the
#: reference code's evaluation protocol (ε = 0.05, see ``training.EVAL_EPSILON``). It also keeps
#: a greedy policy that walks in a closed loop (which γ = 0.8 makes only slightly worse than
#: reaching the goal) from hiding the stage change.
OBSERVE_EPSILON = 0.05


def find_subtask_feature(policy: TreePolicy, env, episodes: int = 100, seed: int = 0,
                         max_steps: int = 500, epsilon: float = OBSERVE_EPSILON,
                         require_monotone: bool = False) -> SubtaskFeature | None:
    """Algorithm 8 on ``episodes`` runs of ``policy`` in ``env`` (seeds ``seed + i``), each at
    most ``max_steps`` steps, acting ε-greedily.

    ``T_B`` is the union (logical OR) of ``t_B`` over the episodes longer than one step (less,
    with ``require_monotone``, the dimensions that changed more than once in some episode);
    ``D`` is its first true dimension, ``u1``/``u2`` its values at the start and end of the
    first episode in which it changed once. Returns ``None`` when no dimension qualifies (the
    policy cannot be split into stages).
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    union = None
    first: dict[int, tuple[float, float]] = {}
    counts = None
    for i in range(episodes):
        states, _ = episode_feature_states(policy, env, seed + i, max_steps, epsilon)
        if states.shape[0] < 3:
            continue  # one transition cannot show two stages
        t_b = changed_exactly_once(states)
        many = changes_per_dimension(states) > 1
        if union is None:
            union = np.zeros_like(t_b)
            counts = np.zeros(t_b.shape, dtype=np.int64)
            ever_many = np.zeros_like(t_b)
        union |= t_b
        ever_many |= many
        counts += t_b
        for d in np.flatnonzero(t_b):
            first.setdefault(int(d), (float(states[0, d]), float(states[-1, d])))
    if union is None:
        return None
    marked = union & ~ever_many if require_monotone else union
    if not marked.any():
        return None
    d = int(np.flatnonzero(marked)[0])
    u1, u2 = first[d]
    return SubtaskFeature(d, bool(u1 < u2), 0.5 * (u1 + u2), u1, u2, episodes, int(counts[d]))


# --------------------------------------------------------------------------------------------
# Algorithm 9
# --------------------------------------------------------------------------------------------


def split_tree_for_while(tree: DecisionTree, dimension: int, comp: bool,
                         stage_value: float | None = None) -> DecisionTree:
    """SplitTreesForWhile: a copy of ``tree`` with every branch on ``dimension`` resolved.

    Without ``stage_value`` this is Algorithm 9 literally: ``comp=True`` (the lower-valued stage)
    keeps left children, ``comp=False`` right children. With ``stage_value``, each branch keeps
    the child that value reaches (``stage_value < threshold`` → left).
    """

    def choose(n: int):
        if tree.feature[n] != dimension:
            return None
        if stage_value is None:
            return "left" if comp else "right"
        return "left" if stage_value < tree.threshold[n] else "right"

    return tree.rebuilt(choose)


# --------------------------------------------------------------------------------------------
# Algorithm 7
# --------------------------------------------------------------------------------------------


@dataclass
class TaigPolicy:
    """Outcome of Algorithm 7."""

    graph: Graph
    feature: SubtaskFeature
    tree_stage1: DecisionTree
    tree_stage2: DecisionTree

    @property
    def size(self) -> int:
        """TAIG size as Table 8.1 counts it: nodes other than ELSE, END_IF and END_WHILE."""
        return taig_size(self.graph)


def taig_size(graph: Graph) -> int:
    """Number of nodes other than ELSE, END_IF and END_WHILE (Table 8.1's count)."""
    return sum(1 for n in graph.nodes if n.type not in UNCOUNTED)


def condition_pid(dimension: int, style: str) -> str:
    return LESS_THAN_PID if style == "dimension" else f"s{int(dimension)}_less_than"


def _condition(dimension: int, value: float, style: str) -> tuple[str, list]:
    if style == "dimension":
        return LESS_THAN_PID, [int(dimension), float(value)]
    if style == "per_dimension":
        return condition_pid(dimension, style), [float(value)]
    raise ValueError(f"condition_style must be 'dimension' or 'per_dimension', got {style!r}")


def emit_tree(graph: Graph, tree: DecisionTree, action_pids: list[str],
              condition_style: str = "dimension", node: int = 0) -> None:
    """Append ``tree`` to ``graph`` as nested IF / ELSE / END_IF with action leaves."""
    stack: list[tuple[str, int]] = [("node", node)]
    while stack:
        what, n = stack.pop()
        if what == "else":
            graph.add_else()
            continue
        if what == "end":
            graph.add_end_if()
            continue
        if tree.is_leaf(n):
            graph.add_action(action_pids[tree.leaf_action(n)])
            continue
        pid, args = _condition(int(tree.feature[n]), float(tree.threshold[n]), condition_style)
        graph.add_if(pid, args)
        stack.append(("end", -1))
        stack.append(("node", int(tree.right[n])))
        stack.append(("else", -1))
        stack.append(("node", int(tree.left[n])))


def tree_to_graph(tree: DecisionTree, action_pids: list[str], name: str = "tree_policy",
                  condition_style: str = "dimension") -> Graph:
    """The trivial TAIG of §8.1: ``WHILE NOT task_is_done`` around the whole tree."""
    g = Graph(name)
    g.set_halt_condition(DONE_PID)
    g.add_loop(DONE_PID, negation=True)
    emit_tree(g, tree, action_pids, condition_style)
    g.add_end_loop()
    g.compile()
    return g


def tree_to_taig(policy: TreePolicy, feature: SubtaskFeature, action_pids: list[str],
                 name: str = "learned_taig", condition_style: str = "dimension") -> TaigPolicy:
    """Algorithm 7, lines 3–13, given FindSubtaskFeature's result."""
    d = feature.dimension
    t1 = split_tree_for_while(policy.tree, d, feature.comp, feature.initial)
    t2 = split_tree_for_while(policy.tree, d, not feature.comp, feature.final)
    g = Graph(name)
    g.set_halt_condition(DONE_PID)
    pid, args = _condition(d, feature.u, condition_style)
    g.add_loop(pid, args, negation=not feature.comp)
    emit_tree(g, t1, action_pids, condition_style)
    g.add_end_loop()
    g.add_loop(DONE_PID, negation=True)
    emit_tree(g, t2, action_pids, condition_style)
    g.add_end_loop()
    g.compile()
    return TaigPolicy(g, feature, t1, t2)


def learn_taig(policy: TreePolicy, env, action_pids: list[str], episodes: int = 100, seed: int = 0,
               name: str = "learned_taig", condition_style: str = "dimension",
               max_steps: int = 500, epsilon: float = OBSERVE_EPSILON,
               require_monotone: bool = False) -> TaigPolicy | None:
    """Algorithm 7 from a learned tree: FindSubtaskFeature, then the two-loop TAIG (or None)."""
    feature = find_subtask_feature(policy, env, episodes, seed, max_steps, epsilon,
                                   require_monotone)
    if feature is None:
        return None
    return tree_to_taig(policy, feature, action_pids, name, condition_style)


# --------------------------------------------------------------------------------------------
# Running a learned TAIG in the environment
# --------------------------------------------------------------------------------------------


class EnvMemory(BaseMemory):
    """Memory for a learned TAIG: the environment, its current observation and the episode's
    bookkeeping. ``features()`` is the vector the tree's conditions read (expanded for CQI2).

    With ``epsilon > 0`` an action primitive is replaced by a random action with probability ε,
    drawing exactly as :func:`run_tree_episode` does, so both see the same episode on one seed.
    An episode ends when the environment says so or after ``max_steps`` steps.
    """

    def __init__(self, env, policy: TreePolicy | None = None, max_steps: int = 500,
                 epsilon: float = 0.0):
        super().__init__()
        self.env = env
        self.epsilon = float(epsilon)
        self.actor = EpsilonActor(int(env.action_space.n), self.epsilon)
        self.expander = policy.expander if policy is not None else None
        self.max_steps = int(max_steps)
        self.obs = None
        self._features = None
        self.done = True
        self.total_reward = 0.0
        self.steps = 0
        self.trajectory: list[np.ndarray] = []

    def memory_name(self) -> str:
        return "learned_taig_env_memory"

    def reset(self, seed: int | None = None):
        """Start an episode."""
        self.obs, _ = self.env.reset(seed=seed)
        self.actor = EpsilonActor(int(self.env.action_space.n), self.epsilon, seed)
        self._features = None
        self.done = False
        self.total_reward = 0.0
        self.steps = 0
        self.trajectory = [self.features()]
        return self.obs

    def features(self) -> np.ndarray:
        if self.obs is None:
            raise RuntimeError("the environment has not been reset")
        if self._features is None:
            obs = np.asarray(self.obs, dtype=np.float64).reshape(-1)
            self._features = self.expander.expand(obs) if self.expander is not None else obs
        return self._features

    def step(self, action: int) -> None:
        """Apply an action (a no-op once the episode is over)."""
        if self.done:
            return
        self.obs, r, terminated, truncated, _ = self.env.step(self.actor.choose(int(action)))
        self._features = None
        self.total_reward += float(r)
        self.steps += 1
        self.trajectory.append(self.features())
        self.done = bool(terminated or truncated or self.steps >= self.max_steps)


class EnvPrimitiveLibrary(BasePrimitiveLibrary):
    """Action primitives = the environment's actions; conditions = ``dimension_less_than(d, u)``
    (or ``s<d>_less_than(u)``) and ``task_is_done``."""

    def __init__(self, action_names: list[str], feature_names: list[str] | None = None,
                 n_features: int | None = None, condition_style: str = "dimension",
                 name: str = "learned_policy_library"):
        if condition_style not in ("dimension", "per_dimension"):
            raise ValueError(f"condition_style must be 'dimension' or 'per_dimension', "
                             f"got {condition_style!r}")
        self._actions = list(action_names)
        self.action_pids = [action_pid(a) for a in self._actions]
        if len(set(self.action_pids)) != len(self.action_pids):
            raise ValueError(f"action names give clashing primitive ids: {self.action_pids}")
        self.feature_names = list(feature_names) if feature_names is not None else None
        self.n_features = (len(self.feature_names) if self.feature_names is not None
                           else int(n_features or 0))
        self.condition_style = condition_style
        self._lib_name = name
        super().__init__()

    def library_name(self) -> str:
        return self._lib_name

    def list_action_primitives(self) -> list[ActionPrimitive]:
        out = []
        for i, (pid, text) in enumerate(zip(self.action_pids, self._actions)):
            out.append(ActionPrimitive(pid, _make_action(i), text.capitalize(),
                                       f"Take action {i} of the environment ({text})."))
        return out

    def _feature_name(self, d: int) -> str:
        if self.feature_names is not None and 0 <= d < len(self.feature_names):
            return self.feature_names[d]
        return f"s[{d}]"

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        out = [ConditionalPrimitive(DONE_PID, _task_is_done, "Task is done",
                                    "True once the episode has ended.")]
        if self.condition_style == "dimension":
            out.insert(0, ConditionalPrimitive(
                LESS_THAN_PID, _dimension_less_than, "Dimension is less than",
                "True if dimension d of the observed state is less than u.",
                parsed_description=lambda args: f"{self._feature_name(int(args[0]))} < {args[1]}"))
        else:
            for d in range(self.n_features):
                out.insert(d, ConditionalPrimitive(
                    condition_pid(d, "per_dimension"), _make_less_than(d),
                    f"{self._feature_name(d)} is less than",
                    f"True if {self._feature_name(d)} is less than the given value."))
        return out


def _make_action(i: int):
    def act(memory: EnvMemory) -> None:
        memory.step(i)

    act.__name__ = f"action_{i}"
    return act


def _dimension_less_than(memory: EnvMemory, dimension, value) -> bool:
    return bool(memory.features()[int(dimension)] < float(value))


def _make_less_than(d: int):
    def less_than(memory: EnvMemory, value) -> bool:
        return bool(memory.features()[d] < float(value))

    less_than.__name__ = f"s{d}_less_than"
    return less_than


def _task_is_done(memory: EnvMemory) -> bool:
    return bool(memory.done)


def library_args(policy: TreePolicy, action_names: list[str], condition_style: str = "dimension"
                 ) -> dict:
    """Keyword arguments of :class:`EnvPrimitiveLibrary` for a learned policy's graph."""
    return {"action_names": list(action_names), "feature_names": policy.tree.feature_names,
            "n_features": None if policy.tree.feature_names else
            int(max(policy.tree.split_features(), default=-1) + 1),
            "condition_style": condition_style}


def library_for(policy: TreePolicy, action_names: list[str], condition_style: str = "dimension"
                ) -> EnvPrimitiveLibrary:
    """The primitive library for a learned policy's graph."""
    return EnvPrimitiveLibrary(**library_args(policy, action_names, condition_style))


def run_taig_episode(graph: Graph, library: EnvPrimitiveLibrary, memory: EnvMemory,
                     seed: int | None, executor: Executor | None = None) -> dict[str, Any]:
    """One episode of the graph with taig_core's executor; ``{"return", "steps", "outcome"}``."""
    memory.reset(seed)
    ex = executor or Executor(library, memory)
    result = ex.run(graph)
    if result.outcome not in (Outcome.COMPLETED, Outcome.HALTED):
        raise RuntimeError(f"the learned graph did not run to its end: {result.outcome.value}: "
                           f"{result.error}")
    return {"return": memory.total_reward, "steps": memory.steps, "outcome": result.outcome.value,
            "nodes_executed": result.steps, "done": memory.done}


def run_tree_episode(policy: TreePolicy, env, seed: int | None, max_steps: int = 500,
                     epsilon: float = 0.0) -> dict[str, Any]:
    """One episode of the tree policy itself (ε-greedy as :class:`EnvMemory` with the same ε)."""
    states, total = episode_feature_states(policy, env, seed, max_steps, epsilon)
    return {"return": total, "steps": len(states) - 1, "states": states}
