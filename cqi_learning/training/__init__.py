"""Fast training and evaluation of the tree learners on the environments' numba kernels."""
from .env_spec import ENV_DEFAULTS, EnvSpec, canonical_env_name, make_env_spec
from .runner import (
    METHODS,
    Evaluation,
    TrainConfig,
    TrainResult,
    TreePolicy,
    evaluate,
    random_step_rate,
    train,
    versions,
)

__all__ = [
    "ENV_DEFAULTS",
    "METHODS",
    "EnvSpec",
    "Evaluation",
    "TrainConfig",
    "TrainResult",
    "TreePolicy",
    "canonical_env_name",
    "evaluate",
    "make_env_spec",
    "random_step_rate",
    "train",
    "versions",
]
