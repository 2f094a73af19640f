"""The library and memory that let the ``taig`` command run an exported TAIG in its environment.

``taig-learn export-taig`` writes the graph and, beside it, a *run file* (``<name>.run.json``:
the policy file's path relative to the run file, the condition style, the episode's seed, ε and
step limit), and prints the one
command that runs it::

    TAIG_LEARN_RUN=out/learned_taig.run.json taig run out/learned_taig.yaml \\
        --library cqi_learning.taig_run:Library --memory cqi_learning.taig_run:Memory

``taig run`` builds the library and the memory with no arguments, so both read the run file
named by ``TAIG_LEARN_RUN``. :class:`Memory` makes the policy's gymnasium environment (the
"robot"), resets it with the seed (``TAIG_LEARN_SEED`` overrides the file's, ``TAIG_LEARN_EPSILON``
its ε) and prints the episode's return when the episode ends, which the graph's halt condition
``task_is_done`` turns into the end of the run. Design note: an environment variable naming one
file was chosen over generating an adapter module per export (which would need ``PYTHONPATH``)
and over new ``taig run`` options (the core knows nothing of learning).
"""
from __future__ import annotations

import json
import os

from taig_core import atomic_write_text

from .taig_export import EnvMemory, EnvPrimitiveLibrary, library_args
from .training.policy_file import load_policy, spec_of

RUN_ENV, SEED_ENV, EPSILON_ENV = "TAIG_LEARN_RUN", "TAIG_LEARN_SEED", "TAIG_LEARN_EPSILON"
LIBRARY_SPEC = "cqi_learning.taig_run:Library"
MEMORY_SPEC = "cqi_learning.taig_run:Memory"


def write_run_file(path: str, policy_path: str, condition_style: str, max_steps: int,
                   seed: int = 0, epsilon: float = 0.0) -> str:
    """Write the run file (atomically) that :func:`run_settings` reads. The policy's path is
    stored relative to the run file's directory, so the two can move together."""
    here = os.path.dirname(os.path.abspath(path))
    data = {"format": "cqi_learning.taig_run", "version": 1,
            "policy": os.path.relpath(os.path.abspath(policy_path), here),
            "condition_style": condition_style,
            "max_steps": int(max_steps), "seed": int(seed), "epsilon": float(epsilon)}
    atomic_write_text(path, json.dumps(data, indent=1) + "\n")
    return path


def _env_number(name: str, kind, default):
    text = os.environ.get(name)
    if text is None or text == "":
        return default
    try:
        return kind(text)
    except ValueError:
        raise ValueError(f"{name} must be {'an integer' if kind is int else 'a number'}, "
                         f"got {text!r}") from None


def run_settings() -> dict:
    """The run file named by ``TAIG_LEARN_RUN``, with the seed and ε overrides applied."""
    path = os.environ.get(RUN_ENV)
    if not path:
        raise RuntimeError(f"set {RUN_ENV} to the run file taig-learn export-taig wrote "
                           f"(<out-dir>/<name>.run.json)")
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise RuntimeError(f"{RUN_ENV}: no run file at {path}") from None
    except json.JSONDecodeError as exc:
        raise RuntimeError(f"{RUN_ENV}: {path} is not JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != "cqi_learning.taig_run":
        raise RuntimeError(f"{RUN_ENV}: {path} is not a taig-learn run file")
    policy = data.get("policy")
    if not isinstance(policy, str) or not policy:
        raise RuntimeError(f"{RUN_ENV}: {path} names no policy file")
    # relative paths are relative to the run file (older run files hold absolute ones)
    data["policy"] = os.path.join(os.path.dirname(os.path.abspath(path)), policy)
    data["seed"] = _env_number(SEED_ENV, int, data["seed"])
    data["epsilon"] = _env_number(EPSILON_ENV, float, data["epsilon"])
    if not 0.0 <= data["epsilon"] <= 1.0:
        raise ValueError(f"{EPSILON_ENV} must be in [0, 1], got {data['epsilon']}")
    return data


def _policy(settings: dict):
    policy, doc = load_policy(settings["policy"])
    return policy, spec_of(doc)


class Library(EnvPrimitiveLibrary):
    """:class:`EnvPrimitiveLibrary` for the policy of the run file (its actions and conditions)."""

    def __init__(self):
        settings = run_settings()
        policy, spec = _policy(settings)
        super().__init__(**library_args(policy, spec.action_names, settings["condition_style"]))


class Memory(EnvMemory):
    """:class:`EnvMemory` in the run file's environment, reset with its seed; prints
    ``episode return R in N steps (seed S)`` when the episode ends."""

    def __init__(self):
        settings = run_settings()
        policy, spec = _policy(settings)
        super().__init__(spec.make_gym(), policy, max_steps=settings["max_steps"],
                         epsilon=settings["epsilon"])
        self.seed = settings["seed"]
        self.reset(self.seed)

    def memory_name(self) -> str:
        return "taig_learn_env_memory"

    def step(self, action: int) -> None:
        was_done = self.done
        super().step(action)
        if self.done and not was_done:
            print(f"episode return {self.total_reward!r} in {self.steps} steps (seed "
                  f"{self.seed})", flush=True)
