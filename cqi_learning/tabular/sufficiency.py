"""Algorithm 1: is a set of boolean conditions "sufficient" to express a tabular policy?

Start with one group holding every state; for each condition in turn split every remaining group
into the states where the condition holds and those where it does not, then drop empty groups
and groups whose states all share one best action. The conditions are sufficient when no group
remains. Whatever remains are the *mixed groups*: states that every condition used puts together
although the table gives them different best actions — where a human should look for a new
condition.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["SufficiencyResult", "check_sufficiency"]


@dataclass(frozen=True)
class SufficiencyResult:
    """Outcome of Algorithm 1.

    ``mixed_groups`` are sorted arrays of state indices (into the rows given), ordered by their
    smallest state; ``conditions_used`` are the condition indices drawn, in order (the loop stops
    early once no group is mixed).
    """

    sufficient: bool
    mixed_groups: tuple[np.ndarray, ...]
    conditions_used: tuple[int, ...]

    @property
    def n_mixed_groups(self) -> int:
        return len(self.mixed_groups)

    def describe(self, best_actions: np.ndarray | None = None, state_ids: Sequence[int] | None = None,
                 limit: int = 10) -> str:
        """Readable summary; with ``best_actions`` each listed state shows its best action."""
        head = "sufficient" if self.sufficient else f"insufficient: {self.n_mixed_groups} mixed groups"
        lines = [f"conditions {head} (used {len(self.conditions_used)} conditions)"]
        for group in self.mixed_groups[:limit]:
            ids = [int(state_ids[i]) if state_ids is not None else int(i) for i in group]
            if best_actions is not None:
                items = ", ".join(f"{s}:{int(best_actions[i])}" for s, i in zip(ids, group))
            else:
                items = ", ".join(str(s) for s in ids)
            lines.append(f"  [{items}]")
        if self.n_mixed_groups > limit:
            lines.append(f"  ... {self.n_mixed_groups - limit} more")
        return "\n".join(lines)


def check_sufficiency(features: np.ndarray, best_actions: np.ndarray,
                      order: Sequence[int] | None = None) -> SufficiencyResult:
    """Run Algorithm 1.

    Args:
        features: ``bool[n_states, n_conditions]``, condition ``j`` evaluated on state ``i``.
        best_actions: ``int[n_states]``, the Q-table's best action per state.
        order: the order in which conditions are drawn from D (default: their index order).
    """
    f = np.asarray(features, dtype=bool)
    labels = np.asarray(best_actions)
    if f.ndim != 2 or labels.ndim != 1 or f.shape[0] != labels.shape[0]:
        raise ValueError(
            f"need features [n_states, n_conditions] and best_actions [n_states], got {f.shape} and {labels.shape}"
        )
    remaining = list(range(f.shape[1]) if order is None else order)
    bad = [c for c in remaining if not 0 <= int(c) < f.shape[1]]
    if bad:
        raise ValueError(f"condition indices out of range: {bad}")

    def mixed(group: np.ndarray) -> bool:
        return group.size > 0 and bool((labels[group] != labels[group[0]]).any())

    everything = np.arange(f.shape[0])
    groups = [everything]  # line 7: mixed_groups <- [{S}]
    used: list[int] = []
    while groups and remaining:
        c = int(remaining.pop(0))
        used.append(c)
        split = []
        for g in groups:
            holds = f[g, c]
            split += [g[holds], g[~holds]]
        groups = [g for g in split if mixed(g)]
    groups.sort(key=lambda g: int(g[0]))
    return SufficiencyResult(not groups, tuple(groups), tuple(used))
