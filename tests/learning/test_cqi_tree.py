"""Unit tests of every CQI formula, the two reference-code bug regressions, and a cross-check of
the numba flat-array tree against a plain object-per-node model of the same rules; and of the
opt-in emulation of those bugs (``reference_bugs``, a research switch) against a plain model of
the reference's behaviour."""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.trees import CQIParams, CQITree
from cqi_learning.trees.cqi import FEAT, LEFT, RIGHT, SLOT, THR, VIS, candidate_eu


# A deliberately plain, object-per-node model of CQI written from the rules in the docstring of
# cqi_learning.trees.cqi, used to cross-check the flat-array numba implementation.
class Cand:
    def __init__(self, m, u, q, n_a, p=1):
        self.m, self.u, self.p = m, u, p
        self.q = [np.array(q, float), np.array(q, float)]
        self.v = [0.5, 0.5]


class Node:
    def __init__(self, q, v, low, high, n_s):
        self.q = np.array(q, float)
        self.v = v
        self.low = np.array(low, float)
        self.high = np.array(high, float)
        self.feature = None
        self.u = None
        self.left = self.right = None
        self.cands = [
            Cand(m, p / n_s * (self.high[m] - self.low[m]) + self.low[m], q, len(q), p)
            for m in range(len(low))
            for p in range(1, n_s)
        ]

    def leaf(self, s):
        n = self
        while n.feature is not None:
            n = n.left if s[n.feature] < n.u else n.right
        return n


class RefCQI:
    def __init__(self, low, high, n_a, alpha, gamma, d, hmax, hdecay, n_s):
        self.root = Node(np.zeros(n_a), 1.0, low, high, n_s)
        self.alpha, self.gamma, self.d = alpha, gamma, d
        self.hmax, self.hdecay, self.h, self.n_s = hmax, hdecay, hmax, n_s

    def eu(self, c, a_star):
        return sum((c.q[i].max() - c.q[i][a_star]) * c.v[i] for i in range(2))

    def update(self, s, a, r, s2, done):
        target = r if done else r + self.gamma * self.root.leaf(s2).q.max()
        d, al = self.d, self.alpha
        n = self.root
        prod = 1.0
        while True:
            n.v = n.v * d + (1 - d)
            prod *= n.v
            if n.feature is None:
                break
            c, o = (n.left, n.right) if s[n.feature] < n.u else (n.right, n.left)
            o.v *= d
            n = c
        n.q[a] = (1 - al) * n.q[a] + al * target
        for c in n.cands:
            side = 0 if s[c.m] < c.u else 1
            c.v = [c.v[0] * d, c.v[1] * d]
            c.v[side] += 1 - d
            c.q[side][a] = (1 - al) * c.q[side][a] + al * target
        a_star = int(np.argmax(n.q))
        eus = [self.eu(c, a_star) for c in n.cands]
        k = int(np.argmax(eus))
        if prod * eus[k] > self.h:
            self.split(n, n.cands[k], s)
            n.cands = []
            self.h = self.hmax
            return True
        self.h *= self.hdecay
        return False

    def split(self, n, c, s):
        n.feature, n.u = c.m, c.u
        lh = n.high.copy()
        lh[c.m] = c.u
        rl = n.low.copy()
        rl[c.m] = c.u
        n.left = Node(c.q[0], c.v[0], n.low, lh, self.n_s)
        n.right = Node(c.q[1], c.v[1], rl, n.high, self.n_s)

    def size(self, n=None):
        n = n or self.root
        return 1 if n.feature is None else 1 + self.size(n.left) + self.size(n.right)


class RefCQIWithBugs(RefCQI):
    """The plain model with the reference code's bugs, as described in the module docstring of
    cqi_learning.trees.cqi: one shared box narrowed in place on every descent (bug 2), the branch
    at the midpoint of the box (bug 1), the children's candidates in the split dimension between
    the box's bound and the candidate's value, the other dimensions' candidates inherited. Each
    leaf's candidate list is in the reference's order (the parent's other-dimension candidates in
    order, then the split dimension's new ones), so ``argmax`` breaks ties as the reference does;
    with ``integer`` the shared box is an integer array (written thresholds truncated)."""

    def __init__(self, low, high, *args, midpoint=True, bounds=True, integer=False):
        super().__init__(low, high, *args)
        self.shared = [np.array(low, float), np.array(high, float)]
        self.midpoint, self.bounds, self.integer = midpoint, bounds, integer

    def _write(self, side, f, u):
        self.shared[side][f] = np.trunc(u) if self.integer else u

    def split(self, leaf, c, s):
        n = self.root
        while n is not leaf:  # the descent, writing into the shared box
            if s[n.feature] < n.u:
                self._write(1, n.feature, n.u)
                n = n.left
            else:
                self._write(0, n.feature, n.u)
                n = n.right
        lo, hi = ((self.shared[0][c.m], self.shared[1][c.m]) if self.bounds
                  else (leaf.low[c.m], leaf.high[c.m]))
        t = (lo + hi) / 2 if self.midpoint else c.u
        super().split(leaf, c, s)  # children over the true regions, then the reference's values
        leaf.u = t
        leaf.left.high[c.m] = leaf.right.low[c.m] = t
        place = {(x.m, x.p): i for i, x in enumerate(leaf.cands)}
        for child, a, b in ((leaf.left, lo, c.u), (leaf.right, c.u, hi)):
            for x in child.cands:
                x.u = (leaf.cands[place[x.m, x.p]].u if x.m != c.m
                       else x.p / self.n_s * (b - a) + a)
            child.cands.sort(key=lambda x: (x.m == c.m, x.p if x.m == c.m else place[x.m, x.p]))


LOW = np.array([0.0, -1.0])
HIGH = np.array([10.0, 1.0])


def make(n_splits=4, **kw):
    params = dict(alpha=0.25, gamma=0.5, split_threshold_max=1e9, n_splits=n_splits,
                  visit_decay=0.9, split_threshold_decay=1.0)
    params.update(kw)
    return CQITree(LOW, HIGH, 3, CQIParams(**params))


def test_candidates_are_ns_minus_one_per_dimension_at_the_thesis_positions():
    for n_s in (2, 3, 4, 9):
        t = make(n_splits=n_s)
        cands = t.candidates(0)
        assert len(cands) == 2 * (n_s - 1)
        for m in range(2):
            values = [c["value"] for c in cands if c["feature"] == m]
            expected = [p / n_s * (HIGH[m] - LOW[m]) + LOW[m] for p in range(1, n_s)]
            assert values == pytest.approx(expected, abs=1e-12)
        assert all(c["left_v"] == 0.5 and c["right_v"] == 0.5 for c in cands)


def test_pcqi_is_the_single_midpoint_split():
    t = make(n_splits=2)
    assert [(c["feature"], c["value"]) for c in t.candidates(0)] == [(0, 5.0), (1, 0.0)]


def test_leaf_and_candidate_q_updates_and_targets():
    t = make()
    s = np.array([1.0, 0.5])  # left of every dim-0 candidate (2.5, 5, 7.5)? no: 1 < 2.5 -> left
    s2 = np.array([9.0, -0.5])
    # done: target = r
    t.update(s, 1, -2.0, s2, True)
    q = t.q_values(s)
    assert q == pytest.approx([0.0, 0.25 * -2.0, 0.0])
    # not done: target = r + gamma * max_a Q(leaf(s2), a); s2 is in the same (root) leaf
    target = 1.0 + 0.5 * max(q)
    t.update(s, 1, 1.0, s2, False)
    assert t.q_values(s)[1] == pytest.approx(0.75 * q[1] + 0.25 * target)
    cands = t.candidates(0)
    for c in cands:
        on_left = s[c["feature"]] < c["value"]
        upd, other = (c["left_q"], c["right_q"]) if on_left else (c["right_q"], c["left_q"])
        assert upd[1] == pytest.approx(0.75 * (0.25 * -2.0) + 0.25 * target)
        assert other == pytest.approx([0.0, 0.0, 0.0])


def test_candidate_visit_frequencies_decay_and_the_state_side_gains_one_minus_d():
    t = make()
    s = np.array([6.0, 0.2])
    t.update(s, 0, -1.0, s, True)
    for c in t.candidates(0):
        on_left = s[c["feature"]] < c["value"]
        assert c["left_v"] == pytest.approx(0.5 * 0.9 + (0.1 if on_left else 0.0))
        assert c["right_v"] == pytest.approx(0.5 * 0.9 + (0.0 if on_left else 0.1))


def test_path_visits_update_and_siblings_only_decay():
    t = make()
    t.force_split(0, 0)  # root: s[0] < 2.5
    right = int(t.node_int[0, RIGHT])
    left = int(t.node_int[0, LEFT])
    t.force_split(right, 2 * 3 - 1)  # right child: split dimension 1
    rl, rr = int(t.node_int[right, LEFT]), int(t.node_int[right, RIGHT])
    before = t.node_real[:, VIS].copy()
    s = np.array([8.0, 0.9])  # root -> right -> (dimension 1 high) -> rr
    assert t.leaf_of(s) == rr
    t.update(s, 0, -1.0, s, True)
    v = t.node_real[:, VIS]
    d = 0.9
    for n in (0, right, rr):
        assert v[n] == pytest.approx(before[n] * d + (1 - d))
    for n in (left, rl):  # the siblings of path nodes
        assert v[n] == pytest.approx(before[n] * d)


def test_split_value_is_the_path_visit_product_times_the_best_eu():
    t = make()
    rng = np.random.default_rng(3)
    for _ in range(40):
        s = rng.uniform(LOW, HIGH)
        t.update(s, int(rng.integers(3)), float(rng.normal()), s, True)
    t.force_split(0, 1)
    for _ in range(40):
        s = rng.uniform(LOW, HIGH)
        t.update(s, int(rng.integers(3)), float(rng.normal()), s, True)
    s = np.array([7.0, 0.0])
    leaf = t.leaf_of(s)
    slot = int(t.node_int[leaf, SLOT])
    a_star = int(np.argmax(t.leaf_q[slot]))
    eus = []
    for c in t.candidates(leaf):
        eu = ((c["left_q"].max() - c["left_q"][a_star]) * c["left_v"]
              + (c["right_q"].max() - c["right_q"][a_star]) * c["right_v"])
        assert c["eu"] == pytest.approx(eu)
        eus.append(eu)
    prod = t.node_real[0, VIS] * t.node_real[leaf, VIS]
    assert t.split_value(s) == pytest.approx(prod * max(eus))
    assert max(eus) > 0


def test_eu_of_a_hand_set_candidate():
    q = np.zeros((1, 2, 3, 1))
    q[0, 0, :, 0] = [1.0, 3.0, 2.0]   # left child: max 3, a* = 0 -> 3 - 1 = 2
    q[0, 1, :, 0] = [5.0, 4.0, 0.0]   # right child: max 5 = Rq[a*] -> 0
    v = np.zeros((1, 4, 1))
    v[0, 0, 0], v[0, 1, 0] = 0.25, 0.75
    assert candidate_eu(q, v, 0, 0, 0) == pytest.approx(2 * 0.25 + 0 * 0.75)
    assert candidate_eu(q, v, 0, 0, 2) == pytest.approx((3 - 2) * 0.25 + (5 - 0) * 0.75)


def test_threshold_decays_and_resets_after_a_split():
    t = CQITree(LOW, HIGH, 2, CQIParams(alpha=0.5, gamma=0.0, split_threshold_max=0.05,
                                        n_splits=2, visit_decay=0.5, split_threshold_decay=0.8))
    s = np.array([1.0, 0.0])
    assert not t.update(s, 0, 0.0, s, True)  # nothing to gain yet
    assert t.split_threshold == pytest.approx(0.05 * 0.8)
    split = False
    for i in range(50):
        x = np.array([1.0 + 8.0 * (i % 2), 0.0])
        a = i % 2
        split = t.update(x, a, 1.0 if (x[0] < 5) == (a == 0) else -1.0, x, True)
        if split:
            break
    assert split
    assert t.split_threshold == pytest.approx(0.05)


def test_new_leaves_take_the_candidates_children_and_fresh_candidates_over_their_boxes():
    t = make(n_splits=4)
    rng = np.random.default_rng(0)
    for _ in range(30):
        s = rng.uniform(LOW, HIGH)
        t.update(s, int(rng.integers(3)), float(s[0]), s, True)
    k = 1  # dimension 0 at 5.0
    c = t.candidates(0)[k]
    t.force_split(0, k)
    left, right = int(t.node_int[0, LEFT]), int(t.node_int[0, RIGHT])
    assert t.leaf_q[t.node_int[left, SLOT]] == pytest.approx(c["left_q"])
    assert t.leaf_q[t.node_int[right, SLOT]] == pytest.approx(c["right_q"])
    assert t.node_real[left, VIS] == pytest.approx(c["left_v"])
    assert t.node_real[right, VIS] == pytest.approx(c["right_v"])
    lo, hi = t.leaf_box_of(left)
    assert list(lo) == [0.0, -1.0] and list(hi) == [5.0, 1.0]
    new = t.candidates(left)
    assert [x["value"] for x in new if x["feature"] == 0] == pytest.approx([1.25, 2.5, 3.75])
    assert all(x["left_q"] == pytest.approx(c["left_q"]) for x in new)
    assert all(x["left_v"] == 0.5 and x["right_v"] == 0.5 for x in new)


def test_bug1_regression_branch_uses_the_chosen_candidates_value_not_the_box_midpoint():
    """The reference code built the branch with (low + high) / 2 whatever candidate won."""
    t = make(n_splits=4)
    t.force_split(0, 0)  # candidate 0: dimension 0 at 2.5; the box midpoint would be 5.0
    assert int(t.node_int[0, FEAT]) == 0
    assert t.node_real[0, THR] == pytest.approx(2.5)
    assert t.leaf_of([3.0, 0.0]) == int(t.node_int[0, RIGHT])
    # a deeper split: right box [2.5, 10] on dimension 0, candidate p=3 at 2.5 + 3/4 * 7.5
    r = int(t.node_int[0, RIGHT])
    t.force_split(r, 2)
    assert t.node_real[r, THR] == pytest.approx(2.5 + 0.75 * 7.5)
    # and learning finds a split that is not a midpoint: reward depends on s[0] < 2.5
    t = CQITree([0.0], [10.0], 2, CQIParams(alpha=0.2, gamma=0.0, split_threshold_max=0.01,
                                            n_splits=4, visit_decay=0.99))
    rng = np.random.default_rng(1)
    while t.n_nodes == 1:
        s = rng.uniform(0, 10, 1)
        a = int(rng.integers(2))
        t.update(s, a, 1.0 if (a == 0) == (s[0] < 2.5) else 0.0, s, True)
    assert t.node_real[0, THR] == pytest.approx(2.5)


def test_bug2_regression_the_bounds_are_never_written():
    """The reference code narrowed the box by assigning into observation_space.low/high."""
    low, high = LOW.copy(), HIGH.copy()
    t = CQITree(low, high, 3, CQIParams(alpha=0.3, split_threshold_max=1e-3, n_splits=3,
                                        visit_decay=0.95))
    rng = np.random.default_rng(2)
    for _ in range(3000):
        s = rng.uniform(LOW, HIGH)
        a = int(rng.integers(3))
        t.update(s, a, float(np.sin(s[0]) * (a - 1) + s[1] * a), s, True)
    assert t.n_nodes > 9
    assert np.array_equal(low, LOW) and np.array_equal(high, HIGH)
    assert np.array_equal(t.low, LOW) and np.array_equal(t.high, HIGH)
    # every leaf's box is exactly the intersection of the constraints on its path
    stack = [(0, LOW.copy(), HIGH.copy())]
    while stack:
        n, lo, hi = stack.pop()
        f = int(t.node_int[n, FEAT])
        if f < 0:
            blo, bhi = t.leaf_box_of(n)
            assert np.array_equal(blo, lo) and np.array_equal(bhi, hi)
            continue
        u = t.node_real[n, THR]
        assert lo[f] < u < hi[f]
        lhi = hi.copy()
        lhi[f] = u
        rlo = lo.copy()
        rlo[f] = u
        stack.append((int(t.node_int[n, LEFT]), lo.copy(), lhi))
        stack.append((int(t.node_int[n, RIGHT]), rlo, hi.copy()))


def _three_splits(**kw):
    """Split the root on dimension 0 (at 5), then its right child (at 7.5), then its left child."""
    low, high = LOW.copy(), HIGH.copy()
    t = CQITree(low, high, 3, CQIParams(n_splits=2, **kw))
    t.force_split(0, 0)
    left, right = int(t.node_int[0, LEFT]), int(t.node_int[0, RIGHT])
    t.force_split(right, 0)
    t.force_split(left, 0)
    assert np.array_equal(low, LOW) and np.array_equal(high, HIGH)  # the caller's arrays, always
    return t, left, right


def _dim0_candidates(t, n):
    return [c["value"] for c in t.candidates(int(n)) if c["feature"] == 0]


def test_default_mode_keeps_the_corrected_bounds_and_branch_values():
    t, left, right = _three_splits()
    assert t.shared_bounds is None and t.par.shape == (8,)
    assert t.node_real[left, THR] == 2.5 and t.node_real[right, THR] == 7.5
    assert _dim0_candidates(t, t.node_int[left, LEFT]) == [1.25]
    assert _dim0_candidates(t, t.node_int[left, RIGHT]) == [3.75]
    assert t.leaf_box_of(int(t.node_int[left, LEFT]))[0][0] == 0.0


def test_reference_bug2_emulation_corrupts_the_shared_bounds_on_every_descent():
    """reference_bugs="bounds": the descent to the right child writes low[0] = 5, the one to the
    left child high[0] = 5, and low[0] = 5 (true: 0) then places the new candidates."""
    t, left, right = _three_splits(reference_bugs="bounds")
    lo, hi = t.shared_bounds
    assert lo.tolist() == [5.0, -1.0] and hi.tolist() == [5.0, 1.0]
    assert t.node_real[right, THR] == 7.5 and t.node_real[left, THR] == 2.5  # no bug 1 here
    assert _dim0_candidates(t, t.node_int[right, LEFT]) == [6.25]  # box [5, 7.5] still right
    # left child of the left child covers [0, 2.5); its candidate comes from [5, 2.5]
    assert _dim0_candidates(t, t.node_int[left, LEFT]) == [3.75]
    assert t.leaf_box_of(int(t.node_int[left, LEFT]))[1][0] == 2.5


def test_reference_bug1_emulation_branches_at_the_box_midpoint():
    t = make(n_splits=4, reference_bugs="midpoint")
    t.force_split(0, 0)  # candidate 0: dimension 0 at 2.5 measured, the branch tests 5.0
    assert t.node_real[0, THR] == 5.0
    assert t.leaf_of([3.0, 0.0]) == int(t.node_int[0, LEFT])
    # the children's dimension-0 candidates lie between the bounds and 2.5, not 5.0
    assert _dim0_candidates(t, t.node_int[0, LEFT]) == pytest.approx([0.625, 1.25, 1.875])
    assert _dim0_candidates(t, t.node_int[0, RIGHT]) == pytest.approx([4.375, 6.25, 8.125])
    # both bugs: the third split of _three_splits branches at (5 + 5) / 2 = 5, the whole region
    # of that node (s[0] < 5), so its right child is a leaf no state can reach
    t, left, right = _three_splits(reference_bugs=True)
    assert t.node_real[left, THR] == 5.0
    assert t.leaf_of([4.9, 0.0]) == int(t.node_int[left, LEFT])


@pytest.mark.parametrize("bugs", [True, "midpoint", "bounds"])
@pytest.mark.parametrize("n_s", [2, 4])
def test_reference_bug_emulation_matches_the_plain_model_with_the_bugs(bugs, n_s):
    rng = np.random.default_rng(20 + n_s)
    low, high = np.array([0.0, -1.0, 2.0]), np.array([10.0, 1.0, 3.0])
    p = CQIParams(alpha=0.2, gamma=0.9, split_threshold_max=0.05, n_splits=n_s, visit_decay=0.99,
                  split_threshold_decay=0.99, reference_bugs=bugs)
    t = CQITree(low, high, 3, p)
    ref = RefCQIWithBugs(low, high, 3, 0.2, 0.9, 0.99, 0.05, 0.99, n_s,
                         midpoint=bugs in (True, "midpoint"), bounds=bugs in (True, "bounds"))
    _run_in_lockstep(t, ref, rng, low, high, check_threshold=False)
    _check_bug_emulation(t, ref, bugs, low, high)


@pytest.mark.parametrize("bugs", [True, "bounds"])
def test_reference_bug_emulation_on_integer_states_ties_and_integer_bounds(bugs):
    """Integer-valued states with a constant dimension make exact ties between candidates common:
    the emulation must break them in the reference's list order, and with integer bounds truncate
    what bug 2 writes (as the reference's ``dtype=int`` space does)."""
    rng = np.random.default_rng(7)
    low, high = np.array([0, -1, 2, 0]), np.array([9, 1, 3, 4])
    p = CQIParams(alpha=0.2, gamma=0.9, split_threshold_max=0.05, n_splits=3, visit_decay=0.99,
                  split_threshold_decay=0.99, reference_bugs=bugs)
    t = CQITree(low, high, 3, p)
    ref = RefCQIWithBugs(low, high, 3, 0.2, 0.9, 0.99, 0.05, 0.99, 3,
                         midpoint=bugs is True, bounds=True, integer=True)

    def state():
        x = rng.integers(low, high + 1).astype(float)
        x[3] = 2.0  # constant: its candidates all see one side, so they tie
        return x

    _run_in_lockstep(t, ref, rng, low, high, check_threshold=False, draw=state)
    _check_bug_emulation(t, ref, bugs, low, high)
    lo, hi = t.shared_bounds
    assert np.array_equal(lo, np.trunc(lo)) and np.array_equal(hi, np.trunc(hi))


def _check_bug_emulation(t, ref, bugs, low, high):
    if bugs != "midpoint":
        assert np.array_equal(np.stack(t.shared_bounds), np.stack(ref.shared))
        assert not np.array_equal(np.stack(t.shared_bounds), np.stack([low, high]))
    t2 = CQITree.from_state_dict(t.state_dict())
    assert np.array_equal(t2.par, t.par) and t2.params.reference_bugs == bugs


def test_reference_bugs_through_train_config():
    from cqi_learning.training import TrainConfig, train

    kw = dict(env="vi", steps=5_000, eps_decay_steps=1_000, alpha=0.3, split_threshold_max=1e-3)
    res = train(TrainConfig(method="cqi", n_splits=3, reference_bugs=True, **kw))
    assert res.learner.params.reference_bugs is True and res.tree_size > 9
    assert res.config.hyper_parameters()["reference_bugs"] is True
    lo, hi = res.learner.shared_bounds
    assert np.any(lo > res.spec.low) or np.any(hi < res.spec.high)
    assert np.array_equal(res.learner.low, res.spec.low)
    assert "reference_bugs" not in TrainConfig(method="cqi", **kw).hyper_parameters()
    with pytest.raises(ValueError, match="Pyeatt"):
        TrainConfig(method="pyeatt", reference_bugs=True)
    with pytest.raises(ValueError, match="reference_bugs"):
        TrainConfig(method="cqi", reference_bugs="both")


def test_training_leaves_the_environments_observation_space_alone():
    import gymnasium as gym

    import cqi_learning  # noqa: F401
    from cqi_learning.training import TrainConfig, train

    res = train(TrainConfig(method="cqi", env="rn-a", steps=20_000, eps_decay_steps=5_000,
                            alpha=0.05, split_threshold_max=1.0, n_splits=4))
    assert res.tree_size > 1
    env = gym.make("RobotNavigationA-v0")
    assert np.array_equal(env.observation_space.low, res.spec.low)
    assert np.array_equal(res.learner.low, res.spec.low)
    assert np.array_equal(res.learner.high, res.spec.high)


@pytest.mark.parametrize("n_s", [2, 5])
def test_numba_tree_matches_a_plain_reference_model_step_by_step(n_s):
    rng = np.random.default_rng(10 + n_s)
    low, high = np.array([0.0, -1.0, 2.0]), np.array([10.0, 1.0, 3.0])
    p = CQIParams(alpha=0.2, gamma=0.9, split_threshold_max=0.05, n_splits=n_s, visit_decay=0.99,
                  split_threshold_decay=0.99)
    t = CQITree(low, high, 3, p)
    ref = RefCQI(low, high, 3, 0.2, 0.9, 0.99, 0.05, 0.99, n_s)
    _run_in_lockstep(t, ref, rng, low, high, check_threshold=True)


def _run_in_lockstep(t, ref, rng, low, high, check_threshold, draw=None):
    """3000 random transitions through the numba tree and the plain model, compared each step."""
    draw = draw or (lambda: rng.uniform(low, high))
    splits = 0
    for i in range(3000):
        s, s2 = draw(), draw()
        a = int(rng.integers(3))
        r = float((s[0] < 3) * (a == 0) + (s[1] > 0.5) * (a == 1)) - 0.5
        done = bool(rng.random() < 0.3)
        split = t.update(s, a, r, s2, done)
        assert split == ref.update(s, a, r, s2, done), i
        splits += split
        assert t.q_values(s2) == pytest.approx(ref.root.leaf(s2).q, abs=1e-12)
        if check_threshold:
            assert t.split_threshold == pytest.approx(ref.h, rel=1e-12)
    assert splits >= 5
    assert t.n_nodes == ref.size()


def test_state_dict_round_trip_and_decision_tree_export():
    t = make()
    rng = np.random.default_rng(5)
    for _ in range(200):
        s = rng.uniform(LOW, HIGH)
        t.update(s, int(rng.integers(3)), float(s[0] > 5), s, True)
    t.force_split(0, 1)
    t2 = CQITree.from_state_dict(t.state_dict())
    dt = t.to_decision_tree(["x", "y"], ["a", "b", "c"])
    for s in rng.uniform(LOW, HIGH, (50, 2)):
        assert t2.q_values(s) == pytest.approx(t.q_values(s))
        assert dt.act(s) == t.act(s)
    assert dt.n_nodes == t.n_nodes == 3
    assert "x < 5" in dt.to_text() and "digraph" in dt.to_dot()


def test_bad_input_is_rejected_clearly():
    with pytest.raises(ValueError, match="n_splits"):
        CQIParams(n_splits=1)
    with pytest.raises(ValueError, match="alpha"):
        CQIParams(alpha=0.0)
    with pytest.raises(ValueError, match="finite bounds"):
        CQITree([0.0, -np.inf], [1.0, 1.0], 2)
    with pytest.raises(ValueError, match="upper bound"):
        CQITree([1.0], [0.0], 2)
    t = make()
    with pytest.raises(ValueError, match="observation of 2"):
        t.act([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="action 3"):
        t.update([1.0, 0.0], 3, 0.0, [1.0, 0.0], True)
    with pytest.raises(ValueError, match="not a leaf"):
        t.force_split(0, 0) or t.force_split(0, 0)
    from cqi_learning.training import TrainConfig

    with pytest.raises(ValueError, match="pCQI"):
        TrainConfig(method="pcqi", n_splits=3)
    with pytest.raises(ValueError, match="unknown environment"):
        TrainConfig(env="NoSuchTask-v9")  # CartPole-v1 and other gymnasium ids are known
