"""Chapter 6: decision-tree policies over human-defined conditions, from tabular Q-learning.

- :func:`q_learning` — tabular Q-learning on a transition model (section 6.2.2).
- :func:`check_sufficiency` — Algorithm 1, reporting the mixed groups.
- :func:`q_table_to_tree` — Algorithm 2 (scikit-learn, entropy criterion = ID3 on booleans).
- :func:`learn_tree_with_conditions` — Algorithm 3.
- ``python -m cqi_learning.tabular`` prints the Taxi figures of sections 6.2.2 and 6.3.2.
"""
from cqi_learning.tabular.prespecified import (
    AbstractStates,
    PrespecifiedResult,
    abstract_states,
    learn_tree_with_conditions,
)
from cqi_learning.tabular.q_learning import (
    QLearningResult,
    evaluate_policy,
    greedy_actions,
    q_learning,
)
from cqi_learning.tabular.sufficiency import SufficiencyResult, check_sufficiency
from cqi_learning.tabular.transform import ConditionTree, fit_condition_tree, q_table_to_tree

__all__ = [
    "AbstractStates",
    "ConditionTree",
    "PrespecifiedResult",
    "QLearningResult",
    "SufficiencyResult",
    "abstract_states",
    "check_sufficiency",
    "evaluate_policy",
    "fit_condition_tree",
    "greedy_actions",
    "learn_tree_with_conditions",
    "q_learning",
    "q_table_to_tree",
]
