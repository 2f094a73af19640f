"""Decision-tree Q-learners of chapter 7: pCQI, CQI, CQI2 (CQI on FCF-expanded states), Pyeatt."""
from .cqi import CQIParams, CQITree
from .decision_tree import DecisionTree
from .fcf import THESIS_FCFS, FeatureCombination, StateExpander, expanded_size

__all__ = [
    "CQIParams",
    "CQITree",
    "DecisionTree",
    "FeatureCombination",
    "StateExpander",
    "THESIS_FCFS",
    "expanded_size",
]
