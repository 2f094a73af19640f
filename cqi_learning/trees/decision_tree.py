"""A plain, read-only decision-tree policy: what the learners export and chapter 8 transforms.

Node ``i`` is a branch when ``feature[i] >= 0``: states with ``s[feature[i]] < threshold[i]`` go to
``left[i]``, the others to ``right[i]``. A leaf acts greedily on its Q vector ``q[i]`` (lowest
action index on ties). Node 0 is the root.
"""
from __future__ import annotations

import json

import numpy as np


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


class DecisionTree:
    """An immutable binary decision tree policy over a real-valued state vector."""

    def __init__(self, feature, threshold, left, right, q, feature_names=None, action_names=None):
        self.feature = np.asarray(feature, dtype=np.int64).copy()
        self.threshold = np.asarray(threshold, dtype=np.float64).copy()
        self.left = np.asarray(left, dtype=np.int64).copy()
        self.right = np.asarray(right, dtype=np.int64).copy()
        self.q = np.atleast_2d(np.asarray(q, dtype=np.float64)).copy()
        n = self.feature.shape[0]
        if n == 0:
            raise ValueError("a decision tree needs at least one node")
        for name, arr in (("threshold", self.threshold), ("left", self.left), ("right", self.right)):
            if arr.shape != (n,):
                raise ValueError(f"{name} has shape {arr.shape}, expected ({n},)")
        if self.q.shape[0] != n:
            raise ValueError(f"q has {self.q.shape[0]} rows, expected {n}")
        for i in range(n):
            if self.feature[i] >= 0:
                for c in (self.left[i], self.right[i]):
                    if not 0 < c < n:
                        raise ValueError(f"node {i} has child {c} outside the tree")
        self.feature_names = list(feature_names) if feature_names is not None else None
        self.action_names = list(action_names) if action_names is not None else None
        for a in (self.feature, self.threshold, self.left, self.right, self.q):
            a.setflags(write=False)

    # -- queries ------------------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        """Number of nodes reachable from the root (branches plus leaves)."""
        return sum(1 for _ in self.iter_nodes())

    @property
    def n_actions(self) -> int:
        return self.q.shape[1]

    def is_leaf(self, node: int) -> bool:
        return self.feature[node] < 0

    def leaf_action(self, node: int) -> int:
        """Greedy action of a leaf node."""
        if not self.is_leaf(node):
            raise ValueError(f"node {node} is a branch, not a leaf")
        return int(np.argmax(self.q[node]))

    def leaf_of(self, state) -> int:
        """Leaf node that holds ``state``."""
        n = 0
        while self.feature[n] >= 0:
            n = self.left[n] if state[self.feature[n]] < self.threshold[n] else self.right[n]
        return int(n)

    def act(self, state) -> int:
        """Greedy action for ``state``."""
        return self.leaf_action(self.leaf_of(state))

    def iter_nodes(self, node: int = 0):
        """Depth-first (pre-order) node indices reachable from ``node``."""
        stack = [node]
        while stack:
            n = stack.pop()
            yield n
            if self.feature[n] >= 0:
                stack.append(int(self.right[n]))
                stack.append(int(self.left[n]))

    def depth(self) -> int:
        """Number of branch nodes on the longest root-to-leaf path."""
        best = 0
        stack = [(0, 0)]
        while stack:
            n, d = stack.pop()
            if self.feature[n] >= 0:
                stack.append((int(self.left[n]), d + 1))
                stack.append((int(self.right[n]), d + 1))
            else:
                best = max(best, d)
        return best

    def split_features(self) -> set[int]:
        """Dimensions some reachable branch tests."""
        return {int(self.feature[n]) for n in self.iter_nodes() if self.feature[n] >= 0}

    def feature_name(self, f: int) -> str:
        if self.feature_names is not None and f < len(self.feature_names):
            return self.feature_names[f]
        return f"s[{f}]"

    def action_name(self, a: int) -> str:
        if self.action_names is not None and a < len(self.action_names):
            return self.action_names[a]
        return f"action {a}"

    # -- transformation -----------------------------------------------------------------------
    def rebuilt(self, choose) -> DecisionTree:
        """A compacted copy in which every branch node ``n`` with ``choose(n)`` in ``{"left",
        "right"}`` is replaced by that child (``None`` keeps the branch)."""
        feats, thr, left, right, q = [], [], [], [], []

        def emit(n: int) -> int:
            while self.feature[n] >= 0:
                c = choose(n)
                if c == "left":
                    n = int(self.left[n])
                elif c == "right":
                    n = int(self.right[n])
                elif c is None:
                    break
                else:
                    raise ValueError(f"choose() must return 'left', 'right' or None, got {c!r}")
            idx = len(feats)
            feats.append(int(self.feature[n]))
            thr.append(float(self.threshold[n]))
            left.append(-1)
            right.append(-1)
            q.append(self.q[n])
            if self.feature[n] >= 0:
                left[idx] = emit(int(self.left[n]))
                right[idx] = emit(int(self.right[n]))
            return idx

        emit(0)
        return DecisionTree(feats, thr, left, right, np.asarray(q), self.feature_names,
                            self.action_names)

    def simplified(self, weights=None) -> DecisionTree:
        """A copy with the same greedy policy and no redundant splits, built bottom-up:

        * a branch whose two children are leaves with the same greedy action becomes one leaf
          (so whole subtrees that always take one action collapse);
        * a chain of splits on one feature that keeps taking the same action on one side
          becomes one split: ``s[f] < u: a | (s[f] < v: a | T)`` with ``v > u`` is
          ``s[f] < v: a | T`` (and the mirror image, ``(s[f] < v: T | a) | a`` with ``v < u``
          is ``s[f] < v: T | a``).

        The greedy policy is unchanged: if two leaves' Q vectors have their (first) maximum at
        ``a``, so does any positive combination of them. A merged leaf's Q vector is the leaves'
        average weighted by ``weights[node]`` (e.g. visit counts; equal weights when ``None`` or
        when both weights are 0).
        """
        w = np.ones(self.feature.shape[0]) if weights is None else np.asarray(weights, float)
        feats, thr = self.feature.copy(), self.threshold.astype(float).copy()
        left, right = self.left.copy(), self.right.copy()
        q, weight = self.q.copy(), w.copy()

        def post_order(n: int):
            stack, out = [n], []
            while stack:
                m = stack.pop()
                out.append(m)
                if feats[m] >= 0:
                    stack.extend((int(left[m]), int(right[m])))
            return reversed(out)

        def leaf_action(n: int) -> int | None:
            return None if feats[n] >= 0 else int(np.argmax(q[n]))

        def merge_into(keep: int, other: int) -> None:
            wk, wo = weight[keep], weight[other]
            if wk + wo <= 0:
                wk = wo = 1.0
            q[keep] = (wk * q[keep] + wo * q[other]) / (wk + wo)
            weight[keep] = weight[keep] + weight[other]

        def step(n: int) -> bool:
            """One simplification at branch ``n``; False when none applies."""
            lc, rc = int(left[n]), int(right[n])
            la, ra = leaf_action(lc), leaf_action(rc)
            if la is not None and la == ra:
                merge_into(lc, rc)
                q[n], weight[n], feats[n] = q[lc], weight[lc], -1
                return True
            if la is not None and feats[rc] == feats[n] and thr[rc] > thr[n] \
                    and leaf_action(int(left[rc])) == la:
                merge_into(lc, int(left[rc]))
                thr[n], right[n] = thr[rc], right[rc]
                return True
            if ra is not None and feats[lc] == feats[n] and thr[lc] < thr[n] \
                    and leaf_action(int(right[lc])) == ra:
                merge_into(rc, int(right[lc]))
                thr[n], left[n] = thr[lc], left[lc]
                return True
            return False

        for n in post_order(0):
            while feats[n] >= 0 and step(n):
                pass
        merged = DecisionTree(feats, thr, left, right, q, self.feature_names, self.action_names)
        return merged.rebuilt(lambda n: None)

    def q_gap(self, node: int) -> float:
        """How much a leaf prefers its greedy action: best Q minus second-best Q (0 with one
        action)."""
        if not self.is_leaf(node):
            raise ValueError(f"node {node} is a branch, not a leaf")
        row = np.sort(self.q[node])[::-1]
        return float(row[0] - row[1]) if row.size > 1 else 0.0

    def leaves(self) -> list[int]:
        """Reachable leaf nodes, depth first (left before right)."""
        return [n for n in self.iter_nodes() if self.feature[n] < 0]

    # -- serialisation ------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {
            "feature": self.feature.tolist(),
            "threshold": self.threshold.tolist(),
            "left": self.left.tolist(),
            "right": self.right.tolist(),
            "q": self.q.tolist(),
            "feature_names": self.feature_names,
            "action_names": self.action_names,
        }

    @classmethod
    def from_dict(cls, data: dict) -> DecisionTree:
        try:
            return cls(data["feature"], data["threshold"], data["left"], data["right"], data["q"],
                       data.get("feature_names"), data.get("action_names"))
        except KeyError as exc:
            raise ValueError(f"decision tree data lacks the field {exc.args[0]!r}") from None

    def to_json(self) -> str:
        return json.dumps(self.to_dict())

    def to_text(self) -> str:
        """Indented if/else listing of the tree."""
        lines: list[str] = []

        def rec(n: int, ind: str) -> None:
            if self.feature[n] < 0:
                lines.append(f"{ind}{self.action_name(self.leaf_action(n))}")
                return
            lines.append(f"{ind}if {self.feature_name(int(self.feature[n]))} < {self.threshold[n]:.6g}:")
            rec(int(self.left[n]), ind + "    ")
            lines.append(f"{ind}else:")
            rec(int(self.right[n]), ind + "    ")

        rec(0, "")
        return "\n".join(lines) + "\n"

    def to_dot(self, name: str = "policy", leaf_notes: dict[int, str] | None = None) -> str:
        """Graphviz DOT source: branches as boxes (``yes`` edge = condition true), leaves as
        ellipses labelled with their action and, below it, ``leaf_notes[node]`` if given."""
        out = [f'digraph "{name}" {{', '  node [fontname="Helvetica"];']
        for n in self.iter_nodes():
            if self.feature[n] >= 0:
                label = _dot_escape(
                    f"{self.feature_name(int(self.feature[n]))} < {self.threshold[n]:.6g}"
                )
                out.append(f'  n{n} [shape=box, label="{label}"];')
                out.append(f'  n{n} -> n{self.left[n]} [label="yes"];')
                out.append(f'  n{n} -> n{self.right[n]} [label="no"];')
            else:
                label = _dot_escape(self.action_name(self.leaf_action(n)))
                if leaf_notes and n in leaf_notes:
                    label += "\\n" + _dot_escape(leaf_notes[n])
                out.append(f'  n{n} [shape=ellipse, style=filled, fillcolor="#dfe9f7", label="{label}"];')
        out.append("}")
        return "\n".join(out) + "\n"


def sklearn_to_decision_tree(tree, feature_names=None, action_names=None) -> DecisionTree:
    """A fitted ``DecisionTreeClassifier`` as this package's :class:`DecisionTree` (its leaves'
    "Q-values" are the class frequencies, so the greedy action is the tree's prediction).

    The actions are ``predict``'s for every float32-representable observation (gymnasium's
    float32 Box spaces); scikit-learn rounds float64 inputs to float32 before comparing."""
    t = tree.tree_
    n_actions = len(action_names) if action_names else int(max(tree.classes_) + 1)
    q = np.zeros((t.node_count, n_actions))
    for c, cls in enumerate(tree.classes_):
        q[:, int(cls)] = t.value[:, 0, c]
    leaf = t.children_left < 0
    feature = np.where(leaf, -1, t.feature).astype(np.int64)
    # sklearn sends x <= thr left; this package sends x < thr left: the next float up is the same
    threshold = np.where(leaf, 0.0, np.nextafter(t.threshold, np.inf))
    return DecisionTree(feature, threshold, t.children_left.astype(np.int64),
                        t.children_right.astype(np.int64), q, feature_names, action_names)

