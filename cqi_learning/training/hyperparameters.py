"""Hyper-parameter files under ``config/learning/`` (Table D.3, Table 8.1, reduced scale).

In training, not experiments: a CQI run's default ``n_S`` is Table D.3's value.
"""
from __future__ import annotations

import os
import sys

from taig_core.errors import GraphFormatError
from taig_core.safe_yaml import read_yaml_file

from .env_spec import canonical_env_name

_HERE = os.path.dirname(os.path.abspath(__file__))
_CANDIDATES = (
    os.path.join(_HERE, "..", "..", "config", "learning"),  # source checkout
    os.path.join(sys.prefix, "share", "taig_ros", "config", "learning"),  # installed data
)


def config_dir() -> str:
    """The ``config/learning`` directory (source tree first, then the installed share dir)."""
    for d in _CANDIDATES:
        if os.path.isdir(d):
            return os.path.abspath(d)
    raise FileNotFoundError("config/learning not found in the source tree or the installed share")


def load_config_file(name_or_path: str) -> dict:
    """A YAML file of ``config/learning`` by name (``table_d3``) or any path."""
    path = name_or_path
    if not os.path.exists(path):
        path = os.path.join(config_dir(), name_or_path if name_or_path.endswith(".yaml")
                            else f"{name_or_path}.yaml")

    if not os.path.exists(path):
        raise FileNotFoundError(f"no hyper-parameter file {name_or_path!r} (looked at {path})")
    try:
        data = read_yaml_file(path)  # the graph files' safe loader: no aliases, size limited
    except GraphFormatError as exc:
        raise ValueError(str(exc)) from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping at the top level")
    return data


def table_entries(data: dict, env: str | None = None) -> dict[str, dict[str, dict]]:
    """``{env: {label: train-config dict}}`` from a Table-D.3-style file (``common`` and per-env
    ``env_settings`` merged into each entry)."""
    common = dict(data.get("common") or {})
    out: dict[str, dict[str, dict]] = {}
    for key, entries in data.items():
        if key == "common" or not isinstance(entries, dict):
            continue
        e = canonical_env_name(key)
        if env is not None and e != canonical_env_name(env):
            continue
        settings = entries.get("env_settings") or {}
        out[e] = {}
        for label, hp in entries.items():
            if label == "env_settings":
                continue
            if not isinstance(hp, dict) or "method" not in hp:
                raise ValueError(f"entry {key}/{label} needs a mapping with a 'method'")
            cfg = {**common, **hp, "env": e}
            if cfg["method"] != "cqi2":
                cfg.pop("fcfs", None)
            if settings:
                cfg["env_settings"] = dict(settings)
            out[e][label] = cfg
    return out


def entry(data: dict, spec: str) -> dict:
    """One entry by ``"<env>/<label>"`` (e.g. ``RobotNavigationA-v0/CQI (R)``)."""
    if "/" not in spec:
        raise ValueError(f"an entry is named '<env>/<label>', got {spec!r}")
    env, label = spec.split("/", 1)
    table = table_entries(data, env)
    try:
        return dict(table[canonical_env_name(env)][label])
    except KeyError:
        known = [f"{e}/{lbl}" for e, rows in table_entries(data).items() for lbl in rows]
        raise ValueError(f"no entry {spec!r}; known: {known}") from None


#: The Table D.3 entry whose hyper-parameters a method gets by default: the reward-optimised one.
DEFAULT_LABELS = {"pyeatt": "PM", "pcqi": "pCQI (R)", "cqi": "CQI (R)", "cqi2": "CQI2 (R)"}


def table_d3_entry(env: str, method: str) -> dict:
    """Table D.3's reward-optimised entry of ``method`` on the built-in environment ``env``
    (``config/learning/table_d3.yaml``), e.g. ``CQI (R)`` of Robot Navigation B."""
    if method not in DEFAULT_LABELS:
        raise ValueError(f"unknown method {method!r}; known: {sorted(DEFAULT_LABELS)}")
    env = canonical_env_name(env)
    return {**table_entries(load_config_file("table_d3"), env)[env][DEFAULT_LABELS[method]],
            "label": DEFAULT_LABELS[method]}
