"""Chapter 8: turn a learned decision-tree policy into a TAIG with WHILE loops in sequence.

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
  dimension (``s<d>_less_than(u)``), the other form §8.2 describes, and with
  ``condition_style="named"`` one per dimension named after the feature
  (``pole_angle_less_than(u)``; ``x<d>_less_than`` when the environment names none).
* More than two stages (§9.2): :func:`find_stage_features` finds ``k - 1`` stage features from
  their stability (each changed once in some observed episode and never more than once, in a
  consistent order), :func:`tree_to_staged_taig` builds one WHILE per stage in sequence and
  :func:`learn_staged_taig` does both, falling back to :func:`learn_taig` (Algorithm 8's feature,
  two loops) when fewer than two stage features are found, so a two-stage policy's TAIG is the
  thesis's. Why this rule: docs/decisions/k-stage-taigs.md.
* :func:`readable_tree` makes the exported graph readable without changing what it does on the
  observations it was checked on: redundant splits merged (:meth:`DecisionTree.simplified`) and
  thresholds rounded to the fewest significant digits that keep every action the same on a
  validation set of observations (:func:`round_thresholds`).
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


def action_start(env) -> int:
    """The environment's first action value (``Discrete(n, start=s)``); trees act 0-based."""
    return int(getattr(env.action_space, "start", 0))


def episode_feature_states(policy: TreePolicy, env, seed: int | None, max_steps: int = 500,
                           epsilon: float = 0.0) -> tuple[np.ndarray, float]:
    """Run the policy (ε-greedy) for one episode of at most ``max_steps`` steps; the tree's
    feature vectors in order (initial state first) and the return."""
    actor = EpsilonActor(policy.tree.n_actions, epsilon, seed)
    obs, _ = env.reset(seed=seed)
    rows = [policy.features(obs)]
    total = 0.0
    for _ in range(max_steps):
        obs, r, terminated, truncated, _ = env.step(actor.choose(policy.act(obs))
                                                    + action_start(env))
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


CONDITION_STYLES = ("dimension", "per_dimension", "named")
#: How the feature expansion's symbols read in a primitive id.
_SYMBOL_WORDS = {"+": "plus", "-": "minus", "−": "minus", "==": "equals", "=": "equals",
                 ">": "greater_than", "<": "less_than", "*": "times", "/": "over"}


def feature_identifier(name: str | None, dimension: int) -> str:
    """A feature name as the stem of a primitive id (``(a + b)`` → ``a_plus_b``); ``x<d>`` when
    there is no name or nothing of it is left."""
    if name:
        text = re.sub(r"(==|[-−+=><*/])", lambda m: f" {_SYMBOL_WORDS[m.group(1)]} ", name)
        ident = re.sub(r"[^0-9a-zA-Z]+", "_", text).strip("_").lower()
        if ident:
            return ident if not ident[0].isdigit() else f"x_{ident}"
    return f"x{int(dimension)}"


def named_condition_pids(feature_names: list[str] | None, n_features: int) -> list[str]:
    """``<feature>_less_than`` per dimension, made unique with the dimension where two clash."""
    names = list(feature_names or [])
    n = max(int(n_features), len(names))
    stems = [feature_identifier(names[d] if d < len(names) else None, d) for d in range(n)]
    pids = []
    for d, stem in enumerate(stems):
        pid = f"{stem}_less_than" if stems.count(stem) == 1 else f"{stem}_{d}_less_than"
        pids.append(pid)
    return pids


def condition_pid(dimension: int, style: str, feature_names: list[str] | None = None) -> str:
    if style == "dimension":
        return LESS_THAN_PID
    if style == "per_dimension":
        return f"s{int(dimension)}_less_than"
    if style == "named":
        return named_condition_pids(feature_names, int(dimension) + 1)[int(dimension)]
    raise ValueError(f"condition_style must be one of {list(CONDITION_STYLES)}, got {style!r}")


def _condition(dimension: int, value: float, style: str,
               feature_names: list[str] | None = None) -> tuple[str, list]:
    if style == "dimension":
        return LESS_THAN_PID, [int(dimension), float(value)]
    return condition_pid(dimension, style, feature_names), [float(value)]


def emit_tree(graph: Graph, tree: DecisionTree, action_pids: list[str],
              condition_style: str = "dimension", node: int = 0) -> None:
    """Append ``tree`` to ``graph`` as nested IF / ELSE / END_IF with action leaves (the
    "named" style names conditions after ``tree.feature_names``)."""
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
        pid, args = _condition(int(tree.feature[n]), float(tree.threshold[n]), condition_style,
                               tree.feature_names)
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
                 name: str = "learned_taig", condition_style: str = "dimension",
                 simplify: bool = False) -> TaigPolicy:
    """Algorithm 7, lines 3–13, given FindSubtaskFeature's result (``simplify``: merge the
    redundant splits each stage's tree has once the stage dimension's branches are gone)."""
    d = feature.dimension
    t1 = split_tree_for_while(policy.tree, d, feature.comp, feature.initial)
    t2 = split_tree_for_while(policy.tree, d, not feature.comp, feature.final)
    if simplify:
        t1, t2 = t1.simplified(), t2.simplified()
    g = Graph(name)
    g.set_halt_condition(DONE_PID)
    pid, args = _condition(d, feature.u, condition_style, policy.tree.feature_names)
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
               require_monotone: bool = False, simplify: bool = False,
               validation_states: np.ndarray | None = None) -> TaigPolicy | None:
    """Algorithm 7 from a learned tree: FindSubtaskFeature, then the two-loop TAIG (or None).
    With ``validation_states``, the stage threshold ``u_D`` is rounded as the tree's are
    (:func:`round_between`)."""
    feature = find_subtask_feature(policy, env, episodes, seed, max_steps, epsilon,
                                   require_monotone)
    if feature is None:
        return None
    if validation_states is not None:
        values = np.asarray(validation_states, float)[:, feature.dimension]
        u = round_between(feature.u, values, feature.initial, feature.final)
        feature = SubtaskFeature(feature.dimension, feature.comp, u, feature.initial,
                                 feature.final, feature.episodes, feature.single_change_episodes)
    return tree_to_taig(policy, feature, action_pids, name, condition_style, simplify)


# --------------------------------------------------------------------------------------------
# More than two stages (§9.2)
# --------------------------------------------------------------------------------------------


def find_stage_features(policy: TreePolicy, env, episodes: int = 100, seed: int = 0,
                        max_steps: int = 500, epsilon: float = OBSERVE_EPSILON,
                        max_stages: int | None = None) -> list[SubtaskFeature]:
    """The stage features of a policy with ``k >= 2`` stages, in the order the stages run.

    §9.2 asks for the transformation without the "exactly two stages" limit. A stage feature is
    found from its stability: over the ``episodes`` observed runs (as Algorithm 8 observes them,
    episodes of one transition not counted) it changed exactly once in at least one episode and
    more than once in none, so it is constant within a stage and different in the next. The
    stage features are ordered by when they change, and kept only while they form a chain:
    in every episode a later feature changes only after each earlier one has (a feature that
    changed at the same step as an earlier one, or before it, or without it, does not start a
    stage of its own and is left out). ``k - 1`` features are returned (``[]``: none); each
    one's ``initial``/``final``/``u`` come from the first episode in which it changed, as in
    Algorithm 8. ``max_stages`` caps ``k`` (2 keeps the first feature only).
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if max_stages is not None and max_stages < 2:
        raise ValueError(f"max_stages must be >= 2, got {max_stages}")
    runs: list[dict[int, int]] = []  # per episode: dimension -> step of its one change
    first: dict[int, tuple[float, float]] = {}
    once_count = ever_many = None
    for i in range(episodes):
        states, _ = episode_feature_states(policy, env, seed + i, max_steps, epsilon)
        if states.shape[0] < 3:
            continue
        changes = np.diff(states, axis=0) != 0
        counts = changes.sum(axis=0)
        if once_count is None:
            once_count = np.zeros(counts.shape, dtype=np.int64)
            ever_many = np.zeros(counts.shape, dtype=bool)
        once_count += counts == 1
        ever_many |= counts > 1
        run = {}
        for d in np.flatnonzero(counts == 1):
            run[int(d)] = int(np.flatnonzero(changes[:, d])[0])
            first.setdefault(int(d), (float(states[0, d]), float(states[-1, d])))
        runs.append(run)
    if once_count is None:
        return []
    stable = [int(d) for d in np.flatnonzero((once_count > 0) & ~ever_many)]
    mean_step = {d: float(np.mean([r[d] for r in runs if d in r])) for d in stable}
    chain: list[int] = []
    for d in sorted(stable, key=lambda d: (mean_step[d], d)):
        if all(all(e in r and r[e] < r[d] for e in chain) for r in runs if d in r):
            chain.append(d)
    if max_stages is not None:
        chain = chain[:max_stages - 1]
    out = []
    for d in chain:
        u1, u2 = first[d]
        out.append(SubtaskFeature(d, bool(u1 < u2), 0.5 * (u1 + u2), u1, u2, episodes,
                                  int(once_count[d])))
    return out


@dataclass
class StagedTaig:
    """A TAIG of ``k >= 2`` WHILE loops in sequence, one per stage.

    ``features[i]`` is the feature whose change ends stage ``i``; ``stage_trees[i]`` is the
    tree that stage runs (``len(stage_trees) == len(features) + 1``).
    """

    graph: Graph
    features: list[SubtaskFeature]
    stage_trees: list[DecisionTree]

    @property
    def stages(self) -> int:
        return len(self.stage_trees)

    @property
    def size(self) -> int:
        """TAIG size as Table 8.1 counts it: nodes other than ELSE, END_IF and END_WHILE."""
        return taig_size(self.graph)

    @property
    def feature(self) -> SubtaskFeature:
        """The first stage feature (the two-stage :class:`TaigPolicy`'s ``feature``)."""
        return self.features[0]

    @property
    def tree_stage1(self) -> DecisionTree:
        return self.stage_trees[0]

    @property
    def tree_stage2(self) -> DecisionTree:
        return self.stage_trees[1]


def stage_tree(tree: DecisionTree, features: list[SubtaskFeature], stage: int) -> DecisionTree:
    """Algorithm 9 for stage ``stage`` of ``len(features) + 1``: every branch on a stage
    feature resolved by the value the feature has in that stage (its final value for the
    features whose change came before, its initial value for the others)."""
    out = tree
    for i, f in enumerate(features):
        value = f.final if i < stage else f.initial
        out = split_tree_for_while(out, f.dimension, f.comp if i >= stage else not f.comp,
                                   value)
    return out


def tree_to_staged_taig(policy: TreePolicy, features: list[SubtaskFeature],
                        action_pids: list[str], name: str = "learned_taig",
                        condition_style: str = "dimension", simplify: bool = False
                        ) -> StagedTaig:
    """Algorithm 7 with ``k = len(features) + 1`` stages::

        HALT WHEN task_is_done
        WHILE (NOT) <f_1 less than u_1>   # stage 1: until f_1 has changed
            <π_1>
        END_WHILE
        ...
        WHILE (NOT) <f_k-1 less than u_k-1>
            <π_k-1>
        END_WHILE
        WHILE NOT task_is_done            # the last stage
            <π_k>
        END_WHILE

    With one feature this is :func:`tree_to_taig`'s graph."""
    if not features:
        raise ValueError("a staged TAIG needs at least one stage feature")
    trees = [stage_tree(policy.tree, features, s) for s in range(len(features) + 1)]
    if simplify:
        trees = [t.simplified() for t in trees]
    g = Graph(name)
    g.set_halt_condition(DONE_PID)
    for f, t in zip(features, trees):
        pid, args = _condition(f.dimension, f.u, condition_style, policy.tree.feature_names)
        g.add_loop(pid, args, negation=not f.comp)
        emit_tree(g, t, action_pids, condition_style)
        g.add_end_loop()
    g.add_loop(DONE_PID, negation=True)
    emit_tree(g, trees[-1], action_pids, condition_style)
    g.add_end_loop()
    g.compile()
    return StagedTaig(g, list(features), trees)


def learn_staged_taig(policy: TreePolicy, env, action_pids: list[str], episodes: int = 100,
                      seed: int = 0, name: str = "learned_taig",
                      condition_style: str = "dimension", max_steps: int = 500,
                      epsilon: float = OBSERVE_EPSILON, simplify: bool = False,
                      validation_states: np.ndarray | None = None,
                      max_stages: int | None = None) -> StagedTaig | None:
    """The TAIG of as many stages as :func:`find_stage_features` finds (or None).

    With fewer than two stable stage features this is :func:`learn_taig` (Algorithm 8's
    feature, two loops), so a two-stage policy's TAIG is the thesis's; with two or more it has
    one WHILE per stage. With ``validation_states`` each stage threshold is rounded as in
    :func:`learn_taig`."""
    features = find_stage_features(policy, env, episodes, seed, max_steps, epsilon, max_stages)
    if len(features) < 2:
        two = learn_taig(policy, env, action_pids, episodes, seed, name, condition_style,
                         max_steps, epsilon, simplify=simplify,
                         validation_states=validation_states)
        if two is None:
            return None
        return StagedTaig(two.graph, [two.feature], [two.tree_stage1, two.tree_stage2])
    if validation_states is not None:
        states = np.asarray(validation_states, float)
        features = [SubtaskFeature(f.dimension, f.comp,
                                   round_between(f.u, states[:, f.dimension], f.initial,
                                                 f.final),
                                   f.initial, f.final, f.episodes, f.single_change_episodes)
                    for f in features]
    return tree_to_staged_taig(policy, features, action_pids, name, condition_style, simplify)


# --------------------------------------------------------------------------------------------
# Readable graphs: fewer digits, no redundant IFs
# --------------------------------------------------------------------------------------------


def tree_actions(tree: DecisionTree, states: np.ndarray) -> np.ndarray:
    """The tree's greedy action in each row of ``states`` (vectorised :meth:`DecisionTree.act`)."""
    states = np.asarray(states, dtype=np.float64)
    node = np.zeros(states.shape[0], dtype=np.int64)
    rows = np.arange(states.shape[0])
    while True:
        branch = tree.feature[node] >= 0
        if not branch.any():
            break
        f = np.where(branch, tree.feature[node], 0)
        go_left = states[rows, f] < tree.threshold[node]
        node = np.where(branch, np.where(go_left, tree.left[node], tree.right[node]), node)
    return np.argmax(tree.q[node], axis=1)


def _rounded(value: float):
    """``value`` at 1, 2, ... 17 significant digits (each distinct one once)."""
    seen = set()
    for digits in range(1, 18):
        r = float(f"{value:.{digits}g}")
        if r not in seen:
            seen.add(r)
            yield r


def round_thresholds(tree: DecisionTree, states: np.ndarray) -> DecisionTree:
    """A copy of ``tree`` whose thresholds have the fewest significant digits that keep every
    action the same on ``states`` (rows: feature vectors, e.g. observed episodes'). Nodes are
    rounded one at a time, root first, each checked on the tree with the earlier ones rounded;
    17 digits give the threshold back, so a node that cannot be rounded keeps its own."""
    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or states.shape[0] == 0:
        raise ValueError("round_thresholds needs a non-empty (n, features) array of states")
    want = tree_actions(tree, states)
    thr = tree.threshold.copy()
    thr.setflags(write=True)

    def with_thr(t):
        return DecisionTree(tree.feature, t, tree.left, tree.right, tree.q, tree.feature_names,
                            tree.action_names)

    for n in tree.iter_nodes():
        if tree.feature[n] < 0:
            continue
        for r in _rounded(float(tree.threshold[n])):
            trial = thr.copy()
            trial[n] = r
            if np.array_equal(tree_actions(with_thr(trial), states), want):
                thr = trial
                break
    return with_thr(thr)


def round_between(u: float, values, initial: float, final: float) -> float:
    """``u`` with the fewest significant digits that still lies strictly between ``initial`` and
    ``final`` and puts every one of ``values`` on the same side (``x < u``) as ``u`` does."""
    values = np.asarray(values, dtype=np.float64)
    lo, hi = min(initial, final), max(initial, final)
    side = values < u
    for r in _rounded(float(u)):
        if lo < r < hi and np.array_equal(values < r, side) and ((initial < r) == (initial < u)):
            return r
    return float(u)


def observed_states(policy: TreePolicy, env, episodes: int, seed: int = 0, max_steps: int = 500,
                    epsilon: float = OBSERVE_EPSILON) -> np.ndarray:
    """A validation set: the feature vectors of ``episodes`` greedy and ``episodes`` ε-greedy
    episodes of ``policy`` on seeds ``seed``, ``seed + 1``, ..."""
    rows = []
    for i in range(int(episodes)):
        for eps in (0.0, epsilon):
            rows.append(episode_feature_states(policy, env, seed + i, max_steps, eps)[0])
    return np.concatenate(rows)


def readable_tree(tree: DecisionTree, states: np.ndarray | None = None,
                  simplify: bool = True) -> DecisionTree:
    """``tree`` with redundant splits merged (``simplify``) and, given ``states``, thresholds
    rounded (:func:`round_thresholds`); merged again after rounding."""
    out = tree.simplified() if simplify else tree
    if states is not None:
        out = round_thresholds(out, states)
        if simplify:
            out = out.simplified()
    return out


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
        self.obs, r, terminated, truncated, _ = self.env.step(self.actor.choose(int(action))
                                                              + action_start(self.env))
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
        if condition_style not in CONDITION_STYLES:
            raise ValueError(f"condition_style must be one of {list(CONDITION_STYLES)}, "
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
        return f"x{d}"

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        out = [ConditionalPrimitive(DONE_PID, _task_is_done, "Task is done",
                                    "True once the episode has ended.")]
        if self.condition_style == "dimension":
            out.insert(0, ConditionalPrimitive(
                LESS_THAN_PID, _dimension_less_than, "Dimension is less than",
                "True if dimension d of the observed state is less than u.",
                parsed_description=lambda args: f"{self._feature_name(int(args[0]))} < {args[1]}"))
        else:
            named = named_condition_pids(self.feature_names, self.n_features)
            for d in range(self.n_features):
                pid = named[d] if self.condition_style == "named" else \
                    condition_pid(d, "per_dimension")
                out.insert(d, ConditionalPrimitive(
                    pid, _make_less_than(d), f"{self._feature_name(d)} is less than",
                    f"True if {self._feature_name(d)} is less than the given value.",
                    parsed_description=lambda args, d=d: f"{self._feature_name(d)} < {args[0]}"))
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
