"""Grid searches (Appendix D) run as many independent trials, on Ray or in this process.

Ray is used the ordinary way: ``ray.init()`` starts a local cluster on this machine (the default)
or ``ray.init(address=...)`` joins an existing one; each trial is one remote task. The
``serial`` backend runs the same trials in this process (tests, debugging, machines without Ray).
"""
from __future__ import annotations

import itertools
import json
import os
from collections.abc import Callable, Iterable

from ..training import canonical_env_name
from .grid import grid
from .plots import plot_sensitivity
from .results import write_rows
from .trials import REDUCED_EVAL_STEPS, run_trial, scaled_budget, summarize


def sweep_configs(env: str, method: str, seeds: Iterable[int], scale: float,
                  limit: int | None = None, fixed: dict | None = None) -> list[dict]:
    """Trial configs of the grid search: grid point × seed, with the scaled step budget.

    ``fixed`` pins hyper-parameters (e.g. ``{"n_splits": 9}``), removing duplicates;
    ``limit`` keeps the first ``limit`` grid points (for quick looks).
    """
    env = canonical_env_name(env)
    points = grid(env, method, scale)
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
    budget = scaled_budget(env, scale)
    return [{"method": method, "env": env, "seed": int(s), **budget, **p}
            for p, s in itertools.product(points, list(seeds))]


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


def run_sweep(env: str, method: str, out_dir: str, seeds: Iterable[int] = (0, 1),
              scale: float = 0.1, backend: str = "ray", address: str | None = None,
              eval_steps: int = REDUCED_EVAL_STEPS, limit: int | None = None,
              fixed: dict | None = None, on_result=None, plot: bool = True) -> dict:
    """Run one grid search and write ``<out_dir>/sweep_<env>_<method>.{csv,json}`` (+ plots)."""
    configs = sweep_configs(env, method, seeds, scale, limit, fixed)
    rows = run_trials(configs, backend, address, eval_steps, on_result=on_result)
    summaries = group_rows(rows)
    best = best_settings(summaries)
    stem = f"sweep_{canonical_env_name(env)}_{method}"
    meta = {"command": "sweep", "env": canonical_env_name(env), "method": method,
            "seeds": list(seeds), "scale": scale, "eval_steps": eval_steps, "backend": backend,
            "grid_points": len(configs) // max(1, len(list(seeds)))}
    paths = write_rows(out_dir, stem, rows, meta, extra={"summaries": summaries, "best": best},
                       curves=False)
    if plot and method != "pyeatt" and len(summaries) > 1:
        for param in ("n_splits", "split_threshold_max"):
            if len({s[param] for s in summaries}) > 1:
                paths.append(plot_sensitivity(summaries, param,
                                              os.path.join(out_dir, f"{stem}_{param}.png")))
    return {"rows": rows, "summaries": summaries, "best": best, "paths": paths}
