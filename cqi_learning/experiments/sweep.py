"""Grid searches run as many independent trials, in this process or on Ray.

Grids: ``appendix-d`` is Tables D.1 / D.2 (:mod:`.grid`, the built-in environments only); any
other name is a grid of ``config/learning/sweep_grids.yaml`` (or of the file given), which
applies to every environment, gymnasium tasks included: the methods it is meant for and the
values of each hyper-parameter, whose product the sweep runs. Every trial's config is checked
(:class:`~cqi_learning.training.TrainConfig`) before the first one starts, so a grid point a
method refuses is an error up front, not after an hour. Budgets: a built-in environment's steps
are ``scale`` × the thesis's; a gymnasium task's are ``steps`` (default ``train``'s, 200,000).

The ``serial`` backend (the default) runs the trials one after another in this process. Ray is
used the ordinary way: ``ray.init()`` starts a local cluster on this machine, or
``ray.init(address=...)`` joins an existing one (several machines); each trial is one remote
task. A ``module:Class`` environment must be importable on every Ray worker.
"""
from __future__ import annotations

import itertools
import json
import os
import re
from collections.abc import Callable, Iterable

from ..training import ENV_DEFAULTS, TrainConfig
from ..training.env_spec import GYM_DEFAULTS, env_defaults, is_builtin_env
from ..training.hyperparameters import load_config_file
from .grid import grid
from .plots import plot_sensitivity
from .results import write_rows
from .trials import REDUCED_EVAL_STEPS, run_trial, scaled_budget, summarize

#: The name of Tables D.1 / D.2's grids (built-in environments only).
APPENDIX_D = "appendix-d"
GRIDS_FILE = "sweep_grids"
#: What a named grid may vary: TrainConfig's hyper-parameters.
GRID_KEYS = ("alpha", "gamma", "split_threshold_max", "n_splits", "visit_decay",
             "split_threshold_decay", "history_min", "significance", "eps_min", "eps_decay_steps",
             "max_episode_steps", "max_leaves", "size_penalty", "num_envs", "warmup_steps",
             "steps")
METHOD_NAMES = ("pcqi", "cqi", "cqi2", "pyeatt")


def load_grids(path: str | None = None) -> dict[str, dict]:
    """The named grids of ``path`` (default ``config/learning/sweep_grids.yaml``), checked:
    ``{name: {"description", "methods", "values": {hyper-parameter: [values]}}}``."""
    data = load_config_file(path or GRIDS_FILE)
    where = path or f"config/learning/{GRIDS_FILE}.yaml"
    out = {}
    for name, g in data.items():
        if name == APPENDIX_D:
            raise ValueError(f"{where}: the name {APPENDIX_D!r} is Appendix D's grids")
        if not isinstance(g, dict) or not isinstance(g.get("values"), dict) or not g["values"]:
            raise ValueError(f"{where}: grid {name!r} needs a non-empty 'values' mapping")
        methods = g.get("methods", list(METHOD_NAMES))
        if not isinstance(methods, list) or not set(methods) <= set(METHOD_NAMES):
            raise ValueError(f"{where}: grid {name!r}: methods must be a list of "
                             f"{list(METHOD_NAMES)}, got {methods!r}")
        for key, values in g["values"].items():
            if key not in GRID_KEYS:
                raise ValueError(f"{where}: grid {name!r} varies {key!r}, which is not a "
                                 f"hyper-parameter; known: {', '.join(GRID_KEYS)}")
            if not isinstance(values, list) or not values:
                raise ValueError(f"{where}: grid {name!r}: {key} needs a non-empty list of "
                                 f"values, got {values!r}")
        out[str(name)] = {"description": str(g.get("description", "")),
                          "methods": list(methods), "values": dict(g["values"])}
    return out


def grid_names(path: str | None = None) -> list[str]:
    """Every grid name ``--grid`` takes: Appendix D's and the file's."""
    return [APPENDIX_D, *load_grids(path)]


def default_grid(env: str, method: str, path: str | None = None) -> str:
    """Appendix D for a built-in environment, else the file's first grid for ``method``."""
    if is_builtin_env(env):
        return APPENDIX_D
    for name, g in load_grids(path).items():
        if method in g["methods"]:
            return name
    raise ValueError(f"no grid for method {method!r} in {path or GRIDS_FILE}; name one with "
                     f"--grid")


def grid_points(env: str, method: str, grid_name: str, scale: float = 1.0,
                path: str | None = None) -> list[dict]:
    """The hyper-parameter combinations of the named grid for ``method`` on ``env``."""
    if grid_name == APPENDIX_D:
        if not is_builtin_env(env):
            raise ValueError(f"the {APPENDIX_D} grids (Tables D.1 / D.2) cover only the built-in "
                             f"environments, not {env!r}; name a grid with --grid: "
                             f"{', '.join(load_grids(path))}")
        return grid(env, method, scale)
    grids = load_grids(path)
    if grid_name not in grids:
        raise ValueError(f"unknown grid {grid_name!r}; known: {', '.join(grid_names(path))}")
    g = grids[grid_name]
    if method not in g["methods"]:
        raise ValueError(f"grid {grid_name!r} is for {', '.join(g['methods'])}, not {method!r}")
    keys = list(g["values"])
    return [dict(zip(keys, combo)) for combo in itertools.product(*(g["values"][k] for k in keys))]


def builtin_scale(env: str, scale: float | None = None, steps: int | None = None) -> float:
    """A built-in environment's step scale: ``scale``, else ``steps`` over the thesis's, else
    the reduced scale 0.1."""
    if scale is not None:
        return float(scale)
    if steps is not None:
        return int(steps) / ENV_DEFAULTS[env]["steps"]
    return 0.1


def trial_budget(env: str, scale: float | None = None, steps: int | None = None) -> dict:
    """Steps and ε-decay length of one trial. A built-in environment: ``steps`` if given (ε
    decaying over the thesis's share of them), else ``scale`` × the thesis's (default 0.1). A
    gymnasium task: ``steps`` (default 200,000, ``train``'s), ε decaying over the first fifth;
    ``scale`` is refused there, since the task has no thesis budget to scale."""
    if is_builtin_env(env):
        if scale is not None and steps is not None:
            raise ValueError("give --scale or --steps, not both")
        budget = scaled_budget(env, builtin_scale(env, scale, steps))
        if steps is not None:
            budget["steps"] = int(steps)
        return budget
    if scale is not None:
        raise ValueError(f"--scale scales the thesis's step budgets of the built-in environments;"
                         f" give a gymnasium task such as {env!r} its budget with --steps")
    n = GYM_DEFAULTS["steps"] if steps is None else int(steps)
    return {"steps": n, "eps_decay_steps": max(1, n // 5)}


def sweep_configs(env: str, method: str, seeds: Iterable[int], scale: float | None = 0.1,
                  limit: int | None = None, fixed: dict | None = None,
                  grid_name: str | None = None, grids_file: str | None = None,
                  steps: int | None = None) -> list[dict]:
    """Trial configs of the grid search: grid point × seed, with the trial budget.

    ``grid_name`` picks the grid (default: :func:`default_grid`); ``fixed`` pins
    hyper-parameters (e.g. ``{"n_splits": 9}``), removing duplicates; ``limit`` keeps the first
    ``limit`` grid points (for quick looks). Every config is checked as a
    :class:`~cqi_learning.training.TrainConfig` here, before any trial runs.
    """
    if method not in METHOD_NAMES:
        raise ValueError(f"unknown method {method!r}; known: {', '.join(METHOD_NAMES)}")
    env = env_defaults(env)[0]  # canonical name, or a checked gymnasium task
    grid_name = grid_name or default_grid(env, method, grids_file)
    budget = trial_budget(env, scale, steps)
    points = grid_points(env, method, grid_name,
                         builtin_scale(env, scale, steps) if is_builtin_env(env) else 1.0,
                         grids_file)
    if fixed:
        unknown = set(fixed) - set(points[0])
        if unknown:
            raise ValueError(f"cannot fix {sorted(unknown)} for {method}; its grid has {sorted(points[0])}")
        seen, pinned = set(), []
        for p in points:
            q = {**p, **fixed}
            key = tuple(sorted(q.items()))
            if key not in seen:
                seen.add(key)
                pinned.append(q)
        points = pinned
    if limit is not None:
        points = points[: int(limit)]
    seeds = list(seeds)
    if not seeds:
        raise ValueError("a sweep needs at least one seed")
    configs = [{"method": method, "env": env, "seed": int(s), **budget, **p}
               for p, s in itertools.product(points, seeds)]
    for c in configs[:: len(seeds)]:
        try:
            TrainConfig(**c)
        except (TypeError, ValueError) as exc:
            point = {k: v for k, v in c.items() if k not in ("method", "env", "seed")}
            raise ValueError(f"grid {grid_name!r}, point {point}: {exc}") from None
    return configs


def run_trials(configs: list[dict], backend: str = "ray", address: str | None = None,
               eval_steps: int = REDUCED_EVAL_STEPS, num_cpus: int | None = None,
               on_result: Callable[[dict], None] | None = None) -> list[dict]:
    """Run every trial config; rows come back in the order of ``configs``."""
    if backend == "serial":
        rows = []
        for c in configs:
            rows.append(run_trial(c, eval_steps))
            if on_result:
                on_result(rows[-1])
        return rows
    if backend != "ray":
        raise ValueError(f"unknown backend {backend!r}; use 'ray' or 'serial'")
    try:
        import ray
    except ImportError as exc:  # pragma: no cover - ray is in the learn extra
        raise RuntimeError("the ray backend needs the 'ray' package (pip install -e .[learn])") from exc
    started = False
    if not ray.is_initialized():
        kwargs = {"address": address} if address else {"num_cpus": num_cpus or os.cpu_count()}
        ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
        started = True
    try:
        remote = ray.remote(num_cpus=1)(run_trial)
        refs = [remote.remote(c, eval_steps) for c in configs]
        pending = {r: i for i, r in enumerate(refs)}
        out: list[dict | None] = [None] * len(refs)
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=600)
            if not done:
                raise TimeoutError("no trial finished within 10 minutes")
            for r in done:
                i = pending.pop(r)
                out[i] = ray.get(r)
                if on_result:
                    on_result(out[i])
        return out  # type: ignore[return-value]
    finally:
        if started:
            ray.shutdown()


def group_rows(rows: list[dict]) -> list[dict]:
    """Summaries per hyper-parameter setting (over seeds), with the setting's values."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        key = tuple(sorted((k, json.dumps(v)) for k, v in r.items() if k.startswith("hp_")))
        groups.setdefault((r["env"], r["method"], key), []).append(r)
    out = []
    for (env, method, key), rs in groups.items():
        hp = {k[3:]: json.loads(v) for k, v in key}
        out.append({"env": env, "method": method, **hp, **summarize(rs),
                    "seeds": [r["seed"] for r in rs]})
    return out


def best_settings(summaries: list[dict], reward_floor: float | None = None) -> dict:
    """The thesis's two optima: ``R`` = highest mean reward; ``S`` = smallest mean tree whose mean
    reward exceeds ``reward_floor`` (default: the median reward of the sweep)."""
    if not summaries:
        raise ValueError("no results to choose from")
    best_r = max(summaries, key=lambda s: s["reward_mean"])
    if reward_floor is None:
        rewards = sorted(s["reward_mean"] for s in summaries)
        reward_floor = rewards[len(rewards) // 2]
    ok = [s for s in summaries if s["reward_mean"] > reward_floor] or [best_r]
    best_s = min(ok, key=lambda s: (s["size_mean"], -s["reward_mean"]))
    return {"R": best_r, "S": best_s, "reward_floor": reward_floor}


def sweep_stem(env: str, method: str, grid_name: str) -> str:
    """File stem of a sweep's results: ``sweep_<env>_<method>`` for Appendix D (as before),
    ``sweep_<env>_<method>_<grid>`` for a named grid; characters a file name should not hold
    (``module:Class``) become ``_``."""
    stem = f"sweep_{env}_{method}" + ("" if grid_name == APPENDIX_D else f"_{grid_name}")
    return re.sub(r"[^0-9A-Za-z._-]+", "_", stem)


def run_sweep(env: str, method: str, out_dir: str, seeds: Iterable[int] = (0, 1),
              scale: float | None = 0.1, backend: str = "serial", address: str | None = None,
              eval_steps: int = REDUCED_EVAL_STEPS, limit: int | None = None,
              fixed: dict | None = None, on_result=None, plot: bool = True,
              grid_name: str | None = None, grids_file: str | None = None,
              steps: int | None = None) -> dict:
    """Run one grid search and write ``<out_dir>/<stem>.{csv,json}`` (+ plots); see
    :func:`sweep_configs` for the grid and budget, :func:`run_trials` for the backends."""
    seeds = list(seeds)
    if backend == "serial" and address:
        raise ValueError("--address names a Ray cluster: it needs the ray backend")
    env = env_defaults(env)[0]
    grid_name = grid_name or default_grid(env, method, grids_file)
    configs = sweep_configs(env, method, seeds, scale, limit, fixed, grid_name, grids_file,
                            steps)
    rows = run_trials(configs, backend, address, eval_steps, on_result=on_result)
    summaries = group_rows(rows)
    best = best_settings(summaries)
    stem = sweep_stem(env, method, grid_name)
    meta = {"command": "sweep", "env": env, "method": method, "grid": grid_name,
            "grid_keys": sorted(set(configs[0]) - {"method", "env", "seed", "steps",
                                                   "eps_decay_steps"}),
            "seeds": seeds, "scale": scale, "steps": configs[0]["steps"],
            "eval_steps": eval_steps, "backend": backend,
            "grid_points": len(configs) // max(1, len(seeds))}
    paths = write_rows(out_dir, stem, rows, meta, extra={"summaries": summaries, "best": best},
                       curves=False)
    if plot and method != "pyeatt" and len(summaries) > 1:
        for param in ("n_splits", "split_threshold_max"):
            if len({s[param] for s in summaries}) > 1:
                paths.append(plot_sensitivity(summaries, param,
                                              os.path.join(out_dir, f"{stem}_{param}.png")))
    return {"rows": rows, "summaries": summaries, "best": best, "paths": paths,
            "grid": grid_name, "grid_keys": meta["grid_keys"]}
