"""CQI2's feature combinations (Equation 7.2, Algorithm 6, §7.5.1 sizes)."""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.training import make_env_spec
from cqi_learning.trees.fcf import (
    DIFF,
    EQUAL,
    GREATER,
    SUM,
    THESIS_FCFS,
    StateExpander,
    expanded_size,
    fcfs_from_names,
)


def test_expanded_sizes_of_section_7_5_1():
    assert expanded_size(4) == 40  # Robot Navigation A
    assert expanded_size(12) == 408  # Vehicle Intersection, V = 2
    # Robot Navigation B: the formula gives 6 * C(5, 2) + 5 = 65 (the thesis prints 60; see fcf.py)
    assert expanded_size(5) == 65
    for n_real in (4, 5, 12):
        assert StateExpander(n_real).size == expanded_size(n_real)
    assert make_env_spec("vi").obs_size == 12
    assert StateExpander(make_env_spec("rn-a").obs_size).size == 40


def test_formula_counts_commutative_once_and_non_commutative_twice():
    assert expanded_size(3, (SUM,)) == 3 + 3
    assert expanded_size(3, (DIFF,)) == 3 + 6
    assert expanded_size(3, (SUM, EQUAL, DIFF, GREATER)) == 3 + 3 * 6


def test_algorithm_6_order_and_values():
    ex = StateExpander(3, THESIS_FCFS, ["a", "b", "c"])
    s = np.array([1.0, 4.0, 1.0])
    out = ex.expand(s)
    assert list(out[:3]) == [1.0, 4.0, 1.0]
    # pair (0, 1): sum, equal, a-b, b-a, a>b, b>a ; then (0, 2) ; then (1, 2)
    assert list(out[3:9]) == [5.0, 0.0, -3.0, 3.0, 0.0, 1.0]
    assert list(out[9:15]) == [2.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    assert list(out[15:21]) == [5.0, 0.0, 3.0, -3.0, 1.0, 0.0]
    assert ex.names[3:9] == ["(a + b)", "(a == b)", "(a - b)", "(b - a)", "(a > b)", "(b > a)"]


def test_bounds_follow_each_fcfs_bound_function_and_contain_the_values():
    ex = StateExpander(2)
    low, high = ex.expand_bounds([0.0, -1.0], [10.0, 2.0])
    assert list(low) == [0.0, -1.0, -1.0, 0.0, -2.0, -11.0, 0.0, 0.0]
    assert list(high) == [10.0, 2.0, 12.0, 1.0, 11.0, 2.0, 1.0, 1.0]
    rng = np.random.default_rng(0)
    for _ in range(200):
        s = rng.uniform([0.0, -1.0], [10.0, 2.0])
        e = ex.expand(s)
        assert np.all(e >= low) and np.all(e <= high)


def test_fcf_lookup_and_errors():
    assert fcfs_from_names(["sum", "greater"]) == (SUM, GREATER)
    with pytest.raises(ValueError, match="unknown feature combination"):
        fcfs_from_names(["product"])
    with pytest.raises(ValueError, match="shape"):
        StateExpander(3).expand([1.0, 2.0])
