"""Chapter 6 on Taxi: the conditions, Q-learning, Algorithms 1, 2 and 3 at small scale."""
import numpy as np
import pytest
from gymnasium.envs.registration import registry

from cqi_learning.envs.taxi import (
    TAXI_CONDITIONS,
    TAXI_ENV_ID,
    make_taxi,
    taxi_condition_profile,
    taxi_decode,
    taxi_encode,
    taxi_feature_matrix,
    taxi_tables,
)
from cqi_learning.tabular import (
    abstract_states,
    check_sufficiency,
    evaluate_policy,
    fit_condition_tree,
    greedy_actions,
    learn_tree_with_conditions,
    q_learning,
    q_table_to_tree,
)

NAMES = [c.name for c in TAXI_CONDITIONS]


@pytest.fixture(scope="module")
def tables():
    return taxi_tables()


@pytest.fixture(scope="module")
def features():
    return taxi_feature_matrix()


@pytest.fixture(scope="module")
def q_table(tables):
    return q_learning(tables, episodes=5000, seed=3).q


def cond(name):
    return NAMES.index(name)


# ------------------------------------------------------------------------------ Taxi and conditions
def test_taxi_version_is_registered_and_decoding_matches_gymnasium():
    assert TAXI_ENV_ID in registry
    env = make_taxi()
    raw = env.unwrapped
    for s in range(500):
        assert taxi_decode(s) == tuple(raw.decode(s))
        assert taxi_encode(*taxi_decode(s)) == s
    with pytest.raises(ValueError):
        taxi_decode(500)


def test_tables_reproduce_gymnasium_steps(tables):
    env = make_taxi()
    rng = np.random.default_rng(0)
    for _ in range(200):
        s, a = int(rng.integers(500)), int(rng.integers(6))
        env.reset(seed=0)
        env.unwrapped.s = s
        s2, r, term, _, _ = env.step(a)
        assert (s2, r, term) == (tables.next_state[s, a], tables.reward[s, a], tables.terminated[s, a])
    assert tables.initial.sum() == pytest.approx(1.0)
    assert np.count_nonzero(tables.initial) == 300


def test_nineteen_conditions_by_hand():
    assert len(TAXI_CONDITIONS) == 19
    # Taxi at R (0, 0) with the passenger waiting there, heading for G (0, 4).
    f = dict(zip(NAMES, taxi_condition_profile(taxi_encode(0, 0, 0, 1))))
    expected_true = {
        "Destination is right of the taxi",
        "There is an obstacle between taxi and destination",  # the wall after column 1 in row 0
        "Taxi is at passenger location",
        "Taxi is on left edge of environment",
        "Taxi is on top edge of environment",
        "There is an obstacle on taxi's immediate left",  # the border
    }
    assert {n for n, v in f.items() if v} == expected_true
    # Taxi at (2, 2) carrying the passenger to Y (4, 0): nothing walls off row 2, but row 4 does.
    f = dict(zip(NAMES, taxi_condition_profile(taxi_encode(2, 2, 4, 2))))
    assert {n for n, v in f.items() if v} == {
        "Destination is below the taxi",
        "Destination is left of the taxi",
        "There is an obstacle between taxi and destination",
        "Passenger is in taxi",
    }
    # At the destination B with the passenger aboard; a wall on the immediate left of (4, 3).
    f = dict(zip(NAMES, taxi_condition_profile(taxi_encode(4, 3, 4, 3))))
    assert f["Taxi is at goal location"] and f["There is an obstacle on taxi's immediate left"]
    assert not f["There is an obstacle on taxi's immediate right"]


def test_thesis_states_283_and_183_share_every_condition(features):
    assert taxi_decode(283)[:2] == (2, 4) and taxi_decode(183)[:2] == (1, 4)
    assert np.array_equal(features[283], features[183])


def test_feature_matrix_rows_are_the_profiles(features):
    assert features.shape == (500, 19) and features.dtype == bool
    for s in (0, 77, 283, 499):
        assert np.array_equal(features[s], taxi_condition_profile(s))
    abstract = abstract_states(features)
    assert abstract.n == len({row.tobytes() for row in features})
    assert np.array_equal(abstract.profiles[abstract.mapping], features)


# ------------------------------------------------------------------------------ Q-learning
def test_q_learning_solves_taxi_in_gymnasium(q_table):
    result = evaluate_policy(make_taxi(), greedy_actions(q_table), episodes=20, seed=100, max_steps=50)
    assert result["solved_fraction"] == 1.0 and result["mean_penalties"] == 0.0
    assert result["mean_length"] < 20


def test_q_learning_is_seeded(tables):
    a = q_learning(tables, episodes=200, seed=1)
    b = q_learning(tables, episodes=200, seed=1)
    c = q_learning(tables, episodes=200, seed=2)
    assert np.array_equal(a.q, b.q) and not np.array_equal(a.q, c.q)
    assert a.episode_lengths.shape == (200,)
    with pytest.raises(ValueError):
        q_learning(tables, episodes=10, alpha=0.0)


# ------------------------------------------------------------------------------ Algorithm 1
TABLE_6_1 = np.array(  # F1, F2, F3 of states A-H and their best action
    [[0, 0, 0], [0, 1, 1], [1, 1, 1], [1, 1, 1], [0, 0, 1], [1, 0, 1], [0, 0, 0], [1, 1, 0]], dtype=bool
)
TABLE_6_1_ACTIONS = np.array([3, 4, 5, 5, 4, 5, 3, 3])


def test_sufficiency_on_the_thesis_example():
    two = check_sufficiency(TABLE_6_1[:, :2], TABLE_6_1_ACTIONS)
    assert not two.sufficient
    assert [list(g) for g in two.mixed_groups] == [[0, 4, 6], [2, 3, 7]]  # (A, E, G), (C, D, H)
    three = check_sufficiency(TABLE_6_1, TABLE_6_1_ACTIONS)
    assert three.sufficient and three.mixed_groups == ()
    assert "2 mixed groups" in two.describe(TABLE_6_1_ACTIONS)


def test_sufficiency_stops_early_and_follows_the_order():
    # Feature 2 alone separates everything here, so drawing it first ends the loop.
    f = np.array([[0, 1], [0, 0], [1, 1], [1, 0]], dtype=bool)
    y = np.array([1, 0, 1, 0])
    result = check_sufficiency(f, y, order=[1, 0])
    assert result.sufficient and result.conditions_used == (1,)
    assert check_sufficiency(f, y).conditions_used == (0, 1)
    with pytest.raises(ValueError):
        check_sufficiency(f, y, order=[2])


def test_sufficiency_on_taxi_reports_true_mixed_groups(q_table, features):
    labels = greedy_actions(q_table)
    result = check_sufficiency(features, labels)
    assert not result.sufficient and result.n_mixed_groups > 0
    seen = set()
    for group in result.mixed_groups:
        assert len(group) >= 2 and len(set(labels[group])) >= 2
        assert (features[group] == features[group[0]]).all()  # all 19 conditions agree
        seen |= set(group.tolist())
    # Every profile group with several best actions is reported, and nothing else.
    by_profile = {}
    for s in range(500):
        by_profile.setdefault(features[s].tobytes(), []).append(s)
    expected = {s for g in by_profile.values() if len(set(labels[g])) > 1 for s in g}
    assert seen == expected


# ------------------------------------------------------------------------------ Algorithm 2
def test_tree_replicates_a_sufficient_example():
    tree = fit_condition_tree(TABLE_6_1, TABLE_6_1_ACTIONS, ["F1", "F2", "F3"])
    assert tree.fidelity(TABLE_6_1, TABLE_6_1_ACTIONS) == 1.0
    assert tree.tree.criterion == "entropy"
    assert tree.node_count == 2 * tree.n_leaves - 1
    assert "F3" in tree.to_text()


def test_q_table_to_tree_on_taxi(q_table, features):
    labels = greedy_actions(q_table)
    tree = q_table_to_tree(q_table, features, NAMES)
    mixed = check_sufficiency(features, labels)
    in_mixed = np.zeros(500, dtype=bool)
    for g in mixed.mixed_groups:
        in_mixed[g] = True
    predicted = tree.predict(features)
    assert np.array_equal(predicted[~in_mixed], labels[~in_mixed])  # exact outside mixed groups
    assert tree.node_count > 1 and tree.node_count == 2 * tree.n_leaves - 1
    shallow = q_table_to_tree(q_table, features, NAMES, max_depth=3)
    assert shallow.depth <= 3 and shallow.node_count < tree.node_count
    text = tree.to_text(["south", "north", "east", "west", "pickup", "dropoff"])
    assert "Passenger is in taxi" in text and "class: pickup" in text
    reachable = [s for s in range(500) if taxi_decode(s)[2] != taxi_decode(s)[3]]
    assert q_table_to_tree(q_table, features, NAMES, states=reachable).tree.n_features_in_ == 19


# ------------------------------------------------------------------------------ Algorithm 3
def test_algorithm_3_learns(tables, features):
    result = learn_tree_with_conditions(tables, features, NAMES, episodes=3000, seed=0)
    assert result.abstract.n == abstract_states(features).n
    assert result.tree is not None and result.tree_updates > result.fits
    lengths = result.episode_lengths
    assert lengths[:100].mean() > 90  # the random single-leaf tree times out at 100 steps
    assert lengths[-500:].mean() < 0.6 * lengths[:100].mean()
    assert result.episode_returns[-500:].mean() > result.episode_returns[:100].mean() + 50
    assert np.array_equal(result.policy(), result.tree.predict(features))


def test_algorithm_3_refit_shortcuts_change_nothing(tables, features):
    # Depth 40 never binds on 19 boolean conditions, but forces a real refit before every step
    # after a best-action change; unlimited depth skips refits. Both must learn identically.
    kw = {"episodes": 2, "max_steps": 15, "epsilon": 0.5, "seed": 3}
    fast = learn_tree_with_conditions(tables, features, NAMES, **kw)
    slow = learn_tree_with_conditions(tables, features, NAMES, max_depth=40, **kw)
    assert slow.fits > 5 and fast.fits == 1
    assert np.array_equal(fast.q, slow.q)
    assert np.array_equal(fast.episode_returns, slow.episode_returns)
    assert np.array_equal(fast.tree_actions, slow.tree_actions)
    assert fast.tree_updates == slow.tree_updates


def test_algorithm_3_depth_limit(tables, features):
    result = learn_tree_with_conditions(tables, features, NAMES, episodes=3, max_steps=10,
                                        max_depth=2, seed=1)
    assert result.tree is not None and result.tree.depth <= 2
