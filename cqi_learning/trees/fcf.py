"""Feature Combination Functions (FCFs) of CQI2 (thesis §7.4.2, Equation 7.2, Algorithm 6).

An FCF is the triple ``<F_F, F_B, commutative>``: ``F_F(x, y) -> z`` combines two feature
values, ``F_B(x_low, x_high, y_low, y_high) -> (z_low, z_high)`` gives the bounds of the new
dimension, and ``commutative`` says whether ``F_F(x, y) == F_F(y, x)``.

:func:`expand_state` is Algorithm 6: the expanded state starts with the real state, then for
every pair of real dimensions ``(i, j)`` with ``i < j`` (in lexicographic order) and every FCF in
the given order it appends ``F_F(s_i, s_j)`` and, for a *non-commutative* FCF, also
``F_F(s_j, s_i)``. (Algorithm 6 as printed appends the swapped value for commutative FCFs; that
contradicts the size formula printed beside it and would only duplicate values, so the swapped
value is appended for the non-commutative ones, which is what the formula counts.)

The expanded size is ``E = (2·N_ncomm + N_comm)·C(N_R, 2) + N_R``. With the thesis's four FCFs
(sum and equality commutative, difference and greater-than not) this gives 40 for Robot
Navigation A (N_R = 4) and 408 for Vehicle Intersection with V = 2 (N_R = 12), as §7.5.1 says.
For Robot Navigation B (N_R = 5) the same formula gives ``6·10 + 5 = 65``; §7.5.1 prints 60,
which no consistent reading of Algorithm 6 and the formula produces (it equals the formula without
the ``+ N_R`` term), so 65 is what this module returns.
"""
from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np
from numba import njit

from . import _jit  # noqa: F401  (cache locator; before any @njit)

#: Integer codes of the built-in FCFs, used by the numba kernels.
FCF_SUM, FCF_EQUAL, FCF_DIFF, FCF_GREATER = 0, 1, 2, 3


@dataclass(frozen=True)
class FeatureCombination:
    """One FCF: its code, name, symbol for readable feature names, and commutativity."""

    code: int
    name: str
    symbol: str
    commutative: bool

    def value(self, x: float, y: float) -> float:
        """``F_F(x, y)``."""
        return float(_combine(self.code, x, y))

    def bounds(self, x_low: float, x_high: float, y_low: float, y_high: float) -> tuple[float, float]:
        """``F_B(x_low, x_high, y_low, y_high) -> (z_low, z_high)``."""
        if self.code == FCF_SUM:
            return x_low + y_low, x_high + y_high
        if self.code == FCF_DIFF:
            return x_low - y_high, x_high - y_low
        return 0.0, 1.0  # booleans


#: The four FCFs used in the thesis's CQI2 runs (§7.5.1), in the thesis's order.
SUM = FeatureCombination(FCF_SUM, "sum", "+", True)
EQUAL = FeatureCombination(FCF_EQUAL, "equal", "==", True)
DIFF = FeatureCombination(FCF_DIFF, "difference", "-", False)
GREATER = FeatureCombination(FCF_GREATER, "greater", ">", False)
THESIS_FCFS: tuple[FeatureCombination, ...] = (SUM, EQUAL, DIFF, GREATER)
FCFS_BY_NAME = {f.name: f for f in THESIS_FCFS}


def fcfs_from_names(names) -> tuple[FeatureCombination, ...]:
    """Look FCFs up by name (``sum``, ``equal``, ``difference``, ``greater``)."""
    out = []
    for name in names:
        try:
            out.append(FCFS_BY_NAME[name])
        except KeyError:
            raise ValueError(
                f"unknown feature combination {name!r}; known: {sorted(FCFS_BY_NAME)}"
            ) from None
    return tuple(out)


def expanded_size(n_real: int, fcfs=THESIS_FCFS) -> int:
    """``E = (2·N_ncomm + N_comm)·C(N_R, 2) + N_R`` (§7.4.2)."""
    n_comm = sum(1 for f in fcfs if f.commutative)
    n_ncomm = len(fcfs) - n_comm
    return (2 * n_ncomm + n_comm) * comb(n_real, 2) + n_real


@njit(cache=True)
def _combine(code, x, y):
    if code == 0:
        return x + y
    if code == 1:
        return 1.0 if x == y else 0.0
    if code == 2:
        return x - y
    return 1.0 if x > y else 0.0


def combination_plan(n_real: int, fcfs=THESIS_FCFS) -> np.ndarray:
    """The ordered list of appended dimensions as rows ``(code, i, j)``: value ``F_code(s_i, s_j)``."""
    rows = []
    for i in range(n_real):
        for j in range(i + 1, n_real):
            for f in fcfs:
                rows.append((f.code, i, j))
                if not f.commutative:
                    rows.append((f.code, j, i))
    return np.asarray(rows, dtype=np.int64).reshape(-1, 3)


@njit(cache=True)
def expand_into(state, plan, out):
    """Write the expanded state (Algorithm 6) of ``state`` into ``out`` using a combination plan."""
    n = state.shape[0]
    for i in range(n):
        out[i] = state[i]
    for r in range(plan.shape[0]):
        out[n + r] = _combine(plan[r, 0], state[plan[r, 1]], state[plan[r, 2]])


class StateExpander:
    """Algorithm 6 for one real state size: expands states and bounds, and names the new features."""

    def __init__(self, n_real: int, fcfs=THESIS_FCFS, real_names=None):
        if n_real < 1:
            raise ValueError(f"the real state needs at least one dimension, got {n_real}")
        self.n_real = int(n_real)
        self.fcfs = tuple(fcfs)
        self.plan = combination_plan(self.n_real, self.fcfs)
        self.size = self.n_real + self.plan.shape[0]
        if real_names is None:
            real_names = [f"s[{i}]" for i in range(self.n_real)]
        if len(real_names) != self.n_real:
            raise ValueError(f"expected {self.n_real} feature names, got {len(real_names)}")
        by_code = {f.code: f for f in self.fcfs}
        self.names = list(real_names) + [
            f"({real_names[i]} {by_code[c].symbol} {real_names[j]})" for c, i, j in self.plan
        ]

    def expand(self, state) -> np.ndarray:
        """The expanded state of one real state."""
        state = np.asarray(state, dtype=np.float64)
        if state.shape != (self.n_real,):
            raise ValueError(f"expected a state of shape ({self.n_real},), got {state.shape}")
        out = np.empty(self.size)
        expand_into(state, self.plan, out)
        return out

    def expand_bounds(self, low, high) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the expanded space from the real bounds, using each FCF's ``F_B``."""
        low = np.asarray(low, dtype=np.float64)
        high = np.asarray(high, dtype=np.float64)
        by_code = {f.code: f for f in self.fcfs}
        lo = list(low)
        hi = list(high)
        for c, i, j in self.plan:
            z_lo, z_hi = by_code[int(c)].bounds(low[i], high[i], low[j], high[j])
            lo.append(z_lo)
            hi.append(z_hi)
        return np.asarray(lo), np.asarray(hi)
