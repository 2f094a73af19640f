"""``taig-learn reproduce interpretable``: CQI against VIPER on gymnasium tasks, at matched leaves.

For each task and seed, CQI trains a tree (:data:`CQI_SETUPS`); VIPER then distils a DQN oracle
into a scikit-learn tree whose leaf budget is the CQI tree's leaf count for that seed. Both are
evaluated greedily on the same evaluation episodes. The oracle is trained once per task
(seed 0; :data:`~cqi_learning.baselines.qnet.DQN_SETTINGS`) and kept in ``<out>/oracles`` so a
re-run distils from the same network; the seeds vary VIPER's roll-outs, resampling and tree.

Design: per-seed matched budgets were chosen over a fixed budget list, so each VIPER tree gets
exactly the leaves its CQI twin used; a fixed list would hide how CQI's own size varies by seed.
The verdict per task is computed, not written: a method "wins" only when its mean return is
ahead by more than two standard errors of the difference.
"""
from __future__ import annotations

import json
import os
import time

import numpy as np

from taig_core import atomic_write_text

from ..baselines.qnet import DQN_SETTINGS, QNetwork, train_dqn
from ..baselines.viper import viper
from ..envs.gym_adapter import make_gym_spec, rollouts
from ..training import TrainConfig, evaluate, train

#: CQI's settings per task, picked on seed 0's greedy return by a small grid (CartPole and
#: MountainCar: α ∈ {0.01, 0.05, 0.2} × H_S ∈ {0.01, 0.1, 1, 10}; Acrobot: α ∈ {0.05, 0.2} ×
#: H_S ∈ {0.1, 1}; LunarLander: three settings, results/lunarlander/README.md; n_S = 4).
CQI_SETUPS = {
    "CartPole-v1": {"method": "cqi", "n_splits": 4, "alpha": 0.01, "split_threshold_max": 0.1,
                    "steps": 100_000},
    "MountainCar-v0": {"method": "cqi", "n_splits": 4, "alpha": 0.2, "split_threshold_max": 0.1,
                       "steps": 200_000},
    "Acrobot-v1": {"method": "cqi", "n_splits": 4, "alpha": 0.2, "split_threshold_max": 1.0,
                   "steps": 200_000},
    "LunarLander-v3": {"method": "cqi", "n_splits": 4, "alpha": 0.01, "split_threshold_max": 10.0,
                       "steps": 200_000},
}
#: VIPER's settings (the paper's defaults are 80 iterations of 20 roll-outs; cut for time).
VIPER_SETTINGS = {"iterations": 8, "episodes_per_iteration": 10, "max_samples": 20_000,
                  "validation_episodes": 10}
EVAL_EPISODES = 20
#: Fixed leaf budgets at which VIPER also runs, to show the smallest tree that holds its return.
FIXED_BUDGETS = (2, 4, 8)
EVAL_SEED = 20_260_000
ORACLE_SEED = 0


def _box2d_available() -> bool:
    try:
        import Box2D  # noqa: F401
    except ImportError:
        return False
    return True


#: The tasks run by default. LunarLander-v3 (needs Box2D) runs when named with ``--envs``: its
#: DQN oracle and CQI runs cost more than a shared 2-core machine affords in a default run.
DEFAULT_ENVS = ("CartPole-v1", "MountainCar-v0", "Acrobot-v1")


def default_envs() -> list[str]:
    """:data:`DEFAULT_ENVS`."""
    return list(DEFAULT_ENVS)


def oracle_path(out_dir: str, env: str) -> str:
    return os.path.join(out_dir, "oracles", f"{env}.json")


def load_or_train_oracle(env: str, out_dir: str, log=None) -> tuple[QNetwork, dict]:
    """The task's DQN oracle from ``<out_dir>/oracles/<env>.json``, trained and saved if absent."""
    path = oracle_path(out_dir, env)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
        return QNetwork.from_dict(doc["net"]), doc
    spec = make_gym_spec(env)
    if log:
        log(f"{env}: training the DQN oracle ({DQN_SETTINGS[env].steps} steps)")
    res = train_dqn(spec, DQN_SETTINGS[env], seed=ORACLE_SEED)
    ret = rollouts(spec, res.net.act, episodes=EVAL_EPISODES, seed=EVAL_SEED)[0]
    doc = {"env": env, "seed": ORACLE_SEED, "dqn": res.info(),
           "eval_return_mean": float(ret.mean()), "eval_return_sd": float(ret.std()),
           "net": res.net.to_dict()}
    atomic_write_text(path, json.dumps(doc))
    return res.net, doc


def _stats(values) -> dict:
    v = np.asarray(values, dtype=np.float64)
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0,
            "values": v.tolist()}


def verdict(cqi_returns, viper_returns) -> str:
    """Which method earns more, by more than two standard errors of the difference of means."""
    a, b = np.asarray(cqi_returns, float), np.asarray(viper_returns, float)
    se = np.sqrt(a.var(ddof=1) / a.size + b.var(ddof=1) / b.size) if min(a.size, b.size) > 1 \
        else 0.0
    diff = a.mean() - b.mean()
    if abs(diff) <= 2 * se or diff == 0:
        return f"tie (difference {diff:+.1f} within 2 s.e. {2 * se:.1f})"
    return (f"{'CQI' if diff > 0 else 'VIPER'} earns more at matched leaves, by {abs(diff):.1f} "
            f"(2 s.e. {2 * se:.1f})")


def leaves_verdict(summary: dict) -> str:
    """The other half of the comparison: the smallest fixed VIPER budget whose mean return is at
    least CQI's, against CQI's mean leaf count (VIPER holding CQI's return with fewer leaves)."""
    cqi_ret = summary["cqi"]["return"]["mean"]
    cqi_leaves = summary["cqi"]["leaves"]["mean"]
    fixed = summary.get("fixed_budgets") or {}
    holding = [int(b) for b, f in fixed.items() if f["return"]["mean"] >= cqi_ret]
    if not fixed:
        return "no fixed-budget VIPER runs"
    if not holding:
        return (f"no VIPER tree of {'/'.join(fixed)} leaves reaches CQI's return "
                f"({cqi_ret:.1f} with {cqi_leaves:.1f} leaves)")
    b = min(holding)
    who = "VIPER wins" if b < cqi_leaves else "CQI wins" if b > cqi_leaves else "tie"
    return (f"at fewer leaves: {who} (VIPER reaches CQI's {cqi_ret:.1f} with {b} leaves; "
            f"CQI used {cqi_leaves:.1f})")


def run_path(out_dir: str, env: str) -> str:
    return os.path.join(out_dir, "runs", f"{env}.json")


def run_env(env: str, seeds: int, out_dir: str, scale: float = 1.0,
            eval_episodes: int = EVAL_EPISODES, viper_settings: dict | None = None,
            log=None, command: str = "") -> dict:
    """CQI and VIPER on one task over ``seeds`` seeds (see the module docstring).

    The summary is also written to ``<out_dir>/runs/<env>.json`` with the command that made it;
    a later call with the same settings reuses that file instead of running again (so tasks can
    run in separate processes and one command then assembles the table)."""
    setup = dict(CQI_SETUPS[env])
    setup["steps"] = max(1_000, int(setup["steps"] * scale))
    vs = {**VIPER_SETTINGS, **(viper_settings or {})}
    key = {"seeds": seeds, "cqi_setup": setup, "viper_settings": vs,
           "eval_episodes": eval_episodes}
    path = run_path(out_dir, env)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as fh:
            done = json.load(fh)
        if all(done.get(k) == v for k, v in key.items()):
            if log:
                log(f"{env}: reusing {path} (same settings)")
            if list(done.get("fixed_budgets", {})) != [str(b) for b in FIXED_BUDGETS]:
                done["fixed_budgets"] = _fixed_budgets(env, out_dir, seeds, vs, eval_episodes,
                                                       log)
                atomic_write_text(path, json.dumps(done, indent=1) + "\n")
            return done
    spec = make_gym_spec(env)
    oracle, odoc = load_or_train_oracle(env, out_dir, log)
    rows = {"cqi": [], "viper": []}
    for seed in range(seeds):
        t = time.perf_counter()
        res = train(TrainConfig(env=env, seed=seed, **setup))
        ev = evaluate(res, episodes=eval_episodes, epsilon=0.0, seed=EVAL_SEED)
        cqi_wall = time.perf_counter() - t
        leaves = (res.tree_size + 1) // 2
        rows["cqi"].append({"seed": seed, "return": ev.mean_return, "leaves": leaves,
                            "nodes": res.tree_size, "seconds": cqi_wall,
                            "train_steps_per_second": res.steady_steps_per_second
                            or res.steps_per_second})
        t = time.perf_counter()
        vr = viper(spec, oracle, max_leaves=max(2, leaves), seed=seed, **vs)
        ret = rollouts(spec, vr.act, episodes=eval_episodes, seed=EVAL_SEED)[0]
        rows["viper"].append({"seed": seed, "return": float(ret.mean()), "leaves": vr.n_leaves,
                              "nodes": vr.n_nodes, "budget": max(2, leaves),
                              "seconds": time.perf_counter() - t,
                              "best_iteration": vr.best_iteration,
                              "iterations": vr.iterations})
        if log:
            log(f"{env} seed {seed}: CQI {ev.mean_return:.1f} ({leaves} leaves, {cqi_wall:.1f} s)"
                f"; VIPER {ret.mean():.1f} ({vr.n_leaves} leaves, "
                f"{rows['viper'][-1]['seconds']:.1f} s)")
    summary = {"env": env, **key, "command": command,
               "oracle": {k: odoc[k] for k in ("seed", "dqn", "eval_return_mean",
                                                "eval_return_sd")},
               "runs": rows}
    for m in ("cqi", "viper"):
        summary[m] = {k: _stats([r[k] for r in rows[m]]) for k in ("return", "leaves", "nodes",
                                                                    "seconds")}
    summary["verdict"] = verdict(summary["cqi"]["return"]["values"],
                                 summary["viper"]["return"]["values"])
    summary["fixed_budgets"] = _fixed_budgets(env, out_dir, seeds, vs, eval_episodes, log)
    atomic_write_text(path, json.dumps(summary, indent=1) + "\n")
    return summary


def _fixed_budgets(env, out_dir, seeds, vs, eval_episodes, log) -> dict:
    """VIPER at each of :data:`FIXED_BUDGETS` leaves over the same seeds: return and wall time."""
    spec = make_gym_spec(env)
    oracle, _ = load_or_train_oracle(env, out_dir, log)
    out = {}
    for budget in FIXED_BUDGETS:
        rets, secs, leaves = [], [], []
        for seed in range(seeds):
            t = time.perf_counter()
            vr = viper(spec, oracle, max_leaves=budget, seed=seed, **vs)
            rets.append(float(rollouts(spec, vr.act, episodes=eval_episodes,
                                       seed=EVAL_SEED)[0].mean()))
            secs.append(time.perf_counter() - t)
            leaves.append(vr.n_leaves)
        out[str(budget)] = {"return": _stats(rets), "leaves": _stats(leaves),
                            "seconds": _stats(secs)}
        if log:
            log(f"{env}: VIPER at {budget} leaves: {np.mean(rets):.1f} ± "
                f"{np.std(rets, ddof=1):.1f}")
    return out


def format_table(summaries: list[dict], command: str) -> str:
    """The comparison as plain text (also the body of the committed results file)."""
    def ms(s, f=".1f"):
        return f"{s['mean']:{f}} ± {s['sd']:{f}}"

    lines = [f"CQI vs VIPER at matched leaf budgets ({summaries[0]['seeds']} seeds, "
             f"{summaries[0]['eval_episodes']} greedy evaluation episodes each)",
             f"Made by: {command}", "",
             f"{'task':16s} {'method':6s} {'return':>17s} {'leaves':>13s} {'nodes':>13s} "
             f"{'wall s/seed':>12s}"]
    for s in summaries:
        for m, name in (("cqi", "CQI"), ("viper", "VIPER")):
            lines.append(f"{s['env']:16s} {name:6s} {ms(s[m]['return']):>17s} "
                         f"{ms(s[m]['leaves']):>13s} {ms(s[m]['nodes']):>13s} "
                         f"{s[m]['seconds']['mean']:12.1f}")
        o = s["oracle"]
        lines.append(f"{'':16s} {'oracle':6s} {o['eval_return_mean']:8.1f} ± "
                     f"{o['eval_return_sd']:<6.1f}  DQN {o['dqn']['config']['hidden']}, trained "
                     f"once in {o['dqn']['seconds']:.0f} s (not in VIPER's wall time)")
        fixed = s.get("fixed_budgets", {})
        if fixed:
            lines.append(f"{'':16s} VIPER at fixed budgets: " + "; ".join(
                f"{b} leaves {ms(f['return'])} ({f['seconds']['mean']:.1f} s)"
                for b, f in fixed.items()))
        lines.append(f"{'':16s} verdict: {s['verdict']}")
        lines.append(f"{'':16s}          {leaves_verdict(s)}")
    return "\n".join(lines) + "\n"


def reproduce_interpretable(envs=None, seeds: int = 5, out_dir: str = "results/interpretable",
                            scale: float = 1.0, eval_episodes: int = EVAL_EPISODES,
                            progress: bool = True, command: str | None = None,
                            viper_settings: dict | None = None) -> dict:
    """Run :func:`run_env` for every task, write ``comparison.txt``/``.json``; returns the text."""
    import sys

    envs = list(envs) if envs else default_envs()
    for e in envs:
        if e not in CQI_SETUPS:
            raise ValueError(f"no CQI setup for {e!r}; known: {sorted(CQI_SETUPS)}")
        if e == "LunarLander-v3" and not _box2d_available():
            raise ValueError("LunarLander-v3 needs Box2D: pip install 'gymnasium[box2d]'")
    if seeds < 2:
        raise ValueError(f"seeds must be >= 2 (a standard deviation needs two), got {seeds}")
    log = (lambda m: print(m, file=sys.stderr, flush=True)) if progress else None
    command = command or (f"taig-learn reproduce interpretable --trials {seeds} --envs "
                          f"{' '.join(envs)} --out-dir {out_dir}"
                          + (f" --scale {scale:g}" if scale != 1.0 else ""))
    summaries = []
    for e in envs:
        one = (f"taig-learn reproduce interpretable --trials {seeds} --envs {e} --out-dir "
               f"{out_dir}" + (f" --scale {scale:g}" if scale != 1.0 else ""))
        s = run_env(e, seeds, out_dir, scale, eval_episodes, viper_settings, log, one)
        s["verdict"] = verdict(s["cqi"]["return"]["values"], s["viper"]["return"]["values"])
        summaries.append(s)
    text = format_table(summaries, command)
    text += ("Wall times are per seed, on the machine that ran each task; each task's run file "
             "in runs/ names the command that made it.\n")
    paths = [os.path.join(out_dir, "comparison.txt"), os.path.join(out_dir, "comparison.json")]
    atomic_write_text(paths[0], text)
    atomic_write_text(paths[1], json.dumps({"command": command, "summaries": summaries}, indent=1) + "\n")
    return {"text": text, "paths": paths + [run_path(out_dir, e) for e in envs],
            "summaries": summaries}
