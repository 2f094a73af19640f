"""The grid searches of Appendix D: Table D.1 (pCQI, CQI, CQI2) and Table D.2 (Pyeatt Method).

The thesis gives only the bounds of each search. The grids here fill those bounds with the
values its best results use (Table D.3): learning rates on a 1-2-5 sequence, thresholds ``H_S``
on powers of ten, every ``n_S`` in range, and "history list min" on a 1-2-3-5-8 sequence, always
including both bounds.
"""
from __future__ import annotations

import itertools
import math

from ..training.env_spec import canonical_env_name

#: Table D.1: (alpha low, alpha high), (H_S low, H_S high), (n_S low, n_S high) per env and method.
TABLE_D1 = {
    "RobotNavigationA-v0": {
        "pcqi": ((0.0001, 0.3), (1, 10_000_000), None),
        "cqi": ((0.0001, 0.3), (1, 1_000_000_000), (2, 9)),
        "cqi2": ((0.001, 0.3), (0.1, 10_000_000_000), (2, 10)),
    },
    "RobotNavigationB-v0": {
        "pcqi": ((0.0001, 0.2), (0.01, 1000), None),
        "cqi": ((0.0001, 0.2), (0.01, 1000), (2, 7)),
        "cqi2": ((0.001, 0.4), (0.05, 100_000), (2, 9)),
    },
    "VehicleIntersection-v0": {
        "pcqi": ((0.01, 0.4), (0.00005, 1000), None),
        "cqi": ((0.01, 0.4), (0.00001, 1000), (2, 7)),
        "cqi2": ((0.01, 0.5), (0.00001, 10_000), (2, 9)),
    },
}
#: Table D.2: (alpha low, alpha high), (history list min low, high) per env for the Pyeatt Method.
TABLE_D2 = {
    "RobotNavigationA-v0": ((0.01, 1.0), (1000, 25_000)),
    "RobotNavigationB-v0": ((0.1, 0.8), (5000, 30_000)),
    "VehicleIntersection-v0": ((0.01, 0.8), (1000, 15_000)),
}


def _sequence(low: float, high: float, mantissas) -> list[float]:
    """Values m·10^k (m in ``mantissas``) inside [low, high], plus both bounds, ascending."""
    if not 0 < low <= high:
        raise ValueError(f"bounds must satisfy 0 < low <= high, got ({low}, {high})")
    out = {float(low), float(high)}
    for k in range(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 2):
        for m in mantissas:
            v = float(f"{m}e{k}")
            if low * (1 - 1e-12) <= v <= high * (1 + 1e-12):
                out.add(v)
    return sorted(out)


def alpha_values(low: float, high: float) -> list[float]:
    """Learning rates on a 1-2-5 sequence within the bounds."""
    return _sequence(low, high, (1, 2, 5))


def threshold_values(low: float, high: float) -> list[float]:
    """Split thresholds ``H_S`` on powers of ten within the bounds, plus both bounds."""
    return _sequence(low, high, (1,))


def history_values(low: int, high: int) -> list[int]:
    """History-list minimums on a 1-2-3-5-8 sequence within the bounds."""
    return [int(round(v)) for v in _sequence(low, high, (1, 2, 3, 5, 8))]


def grid(env: str, method: str, scale: float = 1.0) -> list[dict]:
    """Every hyper-parameter combination of the grid search for ``method`` on ``env``.

    At a reduced ``scale`` (fewer training steps) the bounds that are numbers of steps — the
    Pyeatt Method's history list minimum — shrink by the same factor, so the method gets as many
    chances to split as at the thesis's scale.
    """
    env = canonical_env_name(env)
    if method == "pyeatt":
        (a_lo, a_hi), (h_lo, h_hi) = TABLE_D2[env]
        h_lo, h_hi = max(60, int(round(h_lo * scale))), max(60, int(round(h_hi * scale)))
        return [{"alpha": a, "history_min": h}
                for a, h in itertools.product(alpha_values(a_lo, a_hi), history_values(h_lo, h_hi))]
    if method not in TABLE_D1[env]:
        raise ValueError(f"no grid for method {method!r}; known: pcqi, cqi, cqi2, pyeatt")
    (a_lo, a_hi), (t_lo, t_hi), ns = TABLE_D1[env][method]
    n_values = [2] if ns is None else list(range(ns[0], ns[1] + 1))
    if method == "cqi":  # Table D.1's n_S = 2 for CQI is pCQI, which has its own grid
        n_values = [n for n in n_values if n >= 3]
    return [{"alpha": a, "split_threshold_max": t, "n_splits": n}
            for a, t, n in itertools.product(alpha_values(a_lo, a_hi),
                                             threshold_values(t_lo, t_hi), n_values)]
