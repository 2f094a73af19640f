"""Reproductions of Table 7.1 (with Figures 7.5–7.6) and Table 8.1.

Scales:

* ``full=True`` — the thesis's protocol: Table D.3's hyper-parameters, the thesis's training steps
  and ε-decay per environment, 10 trials, 50,000 evaluation steps.
* default (reduced) — every number of steps (training steps, ε-decay length ``d``, the Pyeatt
  Method's history list minimum) times ``scale`` (0.1), 10 trials, 10,000 evaluation steps, with
  the hyper-parameters of ``config/learning/reduced_scale.yaml``: Table D.3's where they still
  work at this scale, otherwise the best of a small grid search at this scale (the file says
  which, and how they were found).
"""
from __future__ import annotations

import os
import shlex
import sys
import time
from dataclasses import asdict

import numpy as np

from taig_core import Executor, graph_to_listing, save_graph

from ..taig_export import (
    EnvMemory,
    learn_taig,
    library_for,
    run_taig_episode,
    run_tree_episode,
)
from ..training import TrainConfig, canonical_env_name, train
from ..training.hyperparameters import load_config_file, table_entries
from .claims import claims_block_7_1, claims_block_8_1, thesis_values
from .plots import plot_size_reward_curves
from .results import run_metadata, write_csv, write_json, write_rows
from .sweep import run_trials
from .trials import (
    FULL_EVAL_STEPS,
    FULL_TRIALS,
    REDUCED_EVAL_STEPS,
    REDUCED_SCALE,
    REDUCED_TRIALS,
    run_trial,
    scaled_budget,
    summarize,
)

ENVS = ("RobotNavigationA-v0", "RobotNavigationB-v0", "VehicleIntersection-v0")


def _log(progress: bool, text: str) -> None:
    if progress:
        print(text, file=sys.stderr, flush=True)


def trial_configs(cfg: dict, scale: float, trials: int, seed0: int = 0) -> list[dict]:
    """Trial configs of one table entry at ``scale`` (steps, d and history_min scaled)."""
    base = {**cfg, **scaled_budget(cfg["env"], scale)}
    if base["method"] == "pyeatt" and "history_min" in base:
        base["history_min"] = max(60, int(round(base["history_min"] * scale)))
    return [{**base, "seed": seed0 + i} for i in range(trials)]


def _thesis_cell(pair, digits: int) -> str:
    """``avg ± sd`` of a thesis figure, ``?`` for an illegible part."""
    avg, sd = pair
    a = "?" if avg is None else f"{avg:.{digits}f}"
    return a if sd is None and avg is None else f"{a} ± {'?' if sd is None else f'{sd:.2f}'}"


def format_table(summaries: list[dict], title: str) -> str:
    """The measured Table 7.1 with the thesis's figures beside each row, then the block of
    claimed orderings (:func:`.claims.claims_block_7_1`)."""
    thesis = thesis_values()["table_7_1"]
    lines = [title, "",
             f"| {'Env':24s} | {'Method':18s} | {'Size avg':>10s} | {'Size sd':>8s} | "
             f"{'Reward avg':>11s} | {'Reward sd':>9s} | {'Thesis size':>18s} | "
             f"{'Thesis reward':>18s} |",
             "|" + "-" * 26 + "|" + "-" * 20 + "|" + "-" * 12 + "|" + "-" * 10 + "|"
             + "-" * 13 + "|" + "-" * 11 + "|" + "-" * 20 + "|" + "-" * 20 + "|"]
    for s in summaries:
        t = thesis.get(s["env"], {}).get(s["label"])
        ts = _thesis_cell(t["size"], 1) if t else "n/a"
        tr = _thesis_cell(t["reward"], 3) if t else "n/a"
        lines.append(f"| {s['env']:24s} | {s['label']:18s} | {s['size_mean']:10.1f} | "
                     f"{s['size_std']:8.2f} | {s['reward_mean']:11.3f} | {s['reward_std']:9.2f} | "
                     f"{ts:>18s} | {tr:>18s} |")
    return "\n".join(lines) + "\n\n" + claims_block_7_1(summaries)


def reproduce_table_7_1(full: bool = False, out_dir: str = "results/table_7_1_reduced",
                        trials: int | None = None, scale: float | None = None,
                        envs=ENVS, labels=None, backend: str = "serial",
                        address: str | None = None, progress: bool = True,
                        config_file: str | None = None) -> dict:
    """Run every entry of Table 7.1; write CSV/JSON, the table as Markdown, and the figures."""
    scale = (1.0 if full else REDUCED_SCALE) if scale is None else scale
    default_trials = FULL_TRIALS if full else REDUCED_TRIALS
    default_config = "table_d3" if full else "reduced_scale"
    trials = default_trials if trials is None else trials
    eval_steps = FULL_EVAL_STEPS if full else REDUCED_EVAL_STEPS
    config_file = config_file or default_config
    table = table_entries(load_config_file(config_file))
    envs = [canonical_env_name(e) for e in envs]
    if labels is not None:
        known = {label for env in envs for label in table.get(env, {})}
        unknown = sorted(set(labels) - known)
        if unknown:
            raise ValueError(f"no Table 7.1 entry {unknown} for {envs} in {config_file!r}; "
                             f"known: {sorted(known)}")
    t0 = time.perf_counter()
    all_rows, summaries = [], []
    for env in envs:
        for label, cfg in table.get(env, {}).items():
            if labels is not None and label not in labels:
                continue
            configs = trial_configs(cfg, scale, trials)
            _log(progress, f"[table 7.1] {env} {label}: {trials} trials of {configs[0]['steps']} "
                           f"steps")
            rows = run_trials(configs, backend=backend, address=address, eval_steps=eval_steps)
            for r in rows:
                r["label"] = label
            all_rows.extend(rows)
            s = {"env": env, "label": label, "method": cfg["method"],
                 **{k: v for k, v in cfg.items() if k not in ("env", "method", "env_settings")},
                 **summarize(rows)}
            summaries.append(s)
            _log(progress, f"    size {s['size_mean']:.1f} ± {s['size_std']:.1f}, reward "
                           f"{s['reward_mean']:.3f} ± {s['reward_std']:.3f}")
    title = (f"Table 7.1 ({'thesis scale' if full else f'reduced scale {scale:g}'}; {trials} "
             f"trials; evaluation {eval_steps} steps at ε = 0.05)")
    text = format_table(summaries, title)
    command = "taig-learn reproduce table-7.1" + (" --full" if full else "") + \
        ("" if scale in (1.0, REDUCED_SCALE) else f" --scale {scale:g}") + \
        ("" if trials == default_trials else f" --trials {trials}") + \
        ("" if envs == list(ENVS) else " --envs " + " ".join(envs)) + \
        ("" if labels is None else " --labels " + " ".join(shlex.quote(x) for x in labels)) + \
        ("" if config_file == default_config else f" --config {shlex.quote(config_file)}") + \
        f" --out-dir {shlex.quote(out_dir)}"
    meta = {"command": command, "full": full, "scale": scale, "trials": trials,
            "eval_steps": eval_steps, "config_file": config_file, "envs": envs, "title": title,
            "seconds": round(time.perf_counter() - t0, 1)}
    paths = _write_table(out_dir, "table_7_1", all_rows, summaries, meta, text)
    paths.extend(_figures(all_rows, out_dir))
    return {"summaries": summaries, "rows": all_rows, "text": text, "paths": paths}


def _figures(rows: list[dict], out_dir: str) -> list[str]:
    """Figures 7.5/7.6 (and the same view for the Robot Navigation environments): the first
    trial's reward-vs-size curve of every method."""
    paths = []
    for env in sorted({r["env"] for r in rows}):
        curves = {}
        for r in rows:
            if r["env"] == env and r["label"] not in curves:
                curves[r["label"]] = r.get("curve", [])
        if env == "VehicleIntersection-v0":
            sel = {k: v for k, v in curves.items() if k.startswith(("pCQI (R)", "CQI2 (R)"))}
            if sel:
                paths.append(plot_size_reward_curves(
                    sel, os.path.join(out_dir, "figure_7_5_vi_pcqi_vs_cqi2.png"),
                    "Figure 7.5: pCQI vs CQI2 on Vehicle Intersection"))
            paths.append(plot_size_reward_curves(
                curves, os.path.join(out_dir, "figure_7_6_vi_methods.png"),
                "Figure 7.6: reward vs size during training on Vehicle Intersection"))
        else:
            paths.append(plot_size_reward_curves(
                curves, os.path.join(out_dir, f"size_reward_{env}.png"),
                f"Reward vs size during training on {env}"))
    return paths


# --------------------------------------------------------------------------------------------
# Table 8.1
# --------------------------------------------------------------------------------------------


def taig_trial(config: dict, eval_episodes: int | None = None, observe_episodes: int = 100,
               max_steps: int = 500, epsilon: float = 0.05, stage_dimension: int | None = 4,
               eval_steps: int | None = None) -> dict:
    """One Table 8.1 trial: train CQI2, FindSubtaskFeature, Algorithm 7, evaluate tree and TAIG
    on the same seeds (ε-greedy, at most ``max_steps`` steps an episode): ``eval_episodes``
    episodes, or as many as the tree needs to use up ``eval_steps`` steps (the thesis: 50,000)."""
    if (eval_episodes is None) == (eval_steps is None):
        raise ValueError("give exactly one of eval_episodes and eval_steps")

    cfg = TrainConfig(**config)
    res = train(cfg)
    policy = res.policy()
    env = res.spec.make_gym()
    library = library_for(policy, res.spec.action_names)
    seeds, tree_returns, used = [], [], 0
    while (len(seeds) < eval_episodes) if eval_episodes is not None else (used < eval_steps):
        seed = 2_000_000 + 100_000 * cfg.seed + len(seeds)
        ep = run_tree_episode(policy, env, seed, max_steps, epsilon)
        seeds.append(seed)
        tree_returns.append(ep["return"])
        used += ep["steps"]
    row = {"seed": cfg.seed, "size": res.tree_size, "reward": float(np.mean(tree_returns)),
           "tree_returns": tree_returns, "transformed": False}
    taig = learn_taig(policy, env, library.action_pids, episodes=observe_episodes,
                      seed=3_000_000 + 1000 * cfg.seed, max_steps=max_steps, epsilon=epsilon)
    if taig is None:
        return row
    memory = EnvMemory(env, policy, max_steps=max_steps, epsilon=epsilon)
    executor = Executor(library, memory)
    taig_returns = [run_taig_episode(taig.graph, library, memory, s, executor)["return"]
                    for s in seeds]
    row.update({
        "transformed": True,
        "dimension": taig.feature.dimension,
        "feature": asdict(taig.feature),
        "stage_feature_found": stage_dimension is None or taig.feature.dimension == stage_dimension,
        "t1_size": taig.tree_stage1.n_nodes,
        "t2_size": taig.tree_stage2.n_nodes,
        "taig_size": taig.size,
        "taig_reward": float(np.mean(taig_returns)),
        "taig_returns": taig_returns,
        "same_return_episodes": int(sum(a == b for a, b in zip(tree_returns, taig_returns))),
        "graph": taig.graph,
    })
    return row


def summarize_taig(rows: list[dict]) -> dict:
    t = [r for r in rows if r["transformed"]]

    def ms(key, rs):
        v = np.array([r[key] for r in rs], dtype=float)
        return (float(v.mean()), float(v.std())) if len(v) else (float("nan"), float("nan"))

    out = {"trials": len(rows), "transform_pct": 100.0 * len(t) / max(1, len(rows)),
           "stage_feature_pct": 100.0 * sum(bool(r.get("stage_feature_found")) for r in t)
           / max(1, len(rows))}
    for key, rs in (("size", rows), ("reward", rows), ("t1_size", t), ("t2_size", t),
                    ("taig_size", t), ("taig_reward", t)):
        out[f"{key}_mean"], out[f"{key}_std"] = ms(key, rs)
    out["taig_reward_values"] = [float(r["taig_reward"]) for r in t]
    return out


def reproduce_table_8_1(full: bool = False, out_dir: str = "results/table_8_1_reduced",
                        trials: int | None = None, scale: float | None = None,
                        backend: str = "serial", address: str | None = None,
                        progress: bool = True, eval_episodes: int | None = None) -> dict:
    """Run the rows of Table 8.1 (``config/learning/table_8_1.yaml``)."""
    scale = (1.0 if full else REDUCED_SCALE) if scale is None else scale
    trials = (FULL_TRIALS if full else REDUCED_TRIALS) if trials is None else trials
    # the thesis evaluates 50,000 steps (full); the reduced scale uses 100 episodes
    eval_steps = 50_000 if full and eval_episodes is None else None
    eval_episodes = None if eval_steps else (eval_episodes or 100)
    data = load_config_file("table_8_1")
    env = canonical_env_name(data["env"])
    t0 = time.perf_counter()
    summaries, all_rows = [], []
    for row_cfg in data["rows"]:
        hp = {k: v for k, v in row_cfg.items() if k != "label"}
        base = {"method": data["method"], "env": env, **hp, **scaled_budget(env, scale)}
        _log(progress, f"[table 8.1] {row_cfg['label']}: {hp} × {trials} trials")
        rows = [taig_trial({**base, "seed": i}, eval_episodes, eval_steps=eval_steps)
                for i in range(trials)]
        for r in rows:
            r["label"] = row_cfg["label"]
            r.update({f"hp_{k}": v for k, v in hp.items()})
        all_rows.extend(rows)
        s = {"label": row_cfg["label"], **hp, **summarize_taig(rows)}
        summaries.append(s)
        _log(progress, f"    transformed {s['transform_pct']:.0f}%, tree {s['reward_mean']:.2f} "
                       f"± {s['reward_std']:.2f}, TAIG {s['taig_reward_mean']:.2f} ± "
                       f"{s['taig_reward_std']:.2f}, TAIG size {s['taig_size_mean']:.1f}")
    budget = f"{eval_steps} evaluation steps" if eval_steps else f"{eval_episodes} evaluation episodes"
    title = (f"Table 8.1 ({'thesis scale' if full else f'reduced scale {scale:g}'}; {trials} "
             f"trials; {budget} at ε = 0.05, same seeds for tree and TAIG)")
    text = format_table_8_1(summaries, title)
    command = "taig-learn reproduce table-8.1" + (" --full" if full else "") + \
        ("" if scale in (1.0, REDUCED_SCALE) else f" --scale {scale:g}") + \
        ("" if trials == (FULL_TRIALS if full else REDUCED_TRIALS) else f" --trials {trials}") + \
        f" --out-dir {shlex.quote(out_dir)}"
    meta = {"command": command, "full": full, "scale": scale, "trials": trials,
            "eval_episodes": eval_episodes, "eval_steps": eval_steps, "title": title,
            "seconds": round(time.perf_counter() - t0, 1)}
    clean = [{k: v for k, v in r.items() if k != "graph"} for r in all_rows]
    paths = _write_table(out_dir, "table_8_1", clean, summaries, meta, text)
    example = next((r for r in all_rows if r.get("transformed")), None)
    if example is not None:
        save_graph(os.path.join(out_dir, "example_learned_taig.yaml"), example["graph"])
        with open(os.path.join(out_dir, "example_learned_taig.txt"), "w", encoding="utf-8") as fh:
            fh.write(graph_to_listing(example["graph"]))
        paths += [os.path.join(out_dir, "example_learned_taig.yaml"),
                  os.path.join(out_dir, "example_learned_taig.txt")]
    return {"summaries": summaries, "rows": all_rows, "text": text, "paths": paths}


def format_table_8_1(summaries: list[dict], title: str) -> str:
    """The measured Table 8.1, the thesis's figure in parentheses in each cell, then the block
    of claimed orderings (:func:`.claims.claims_block_8_1`)."""
    lines = [title, "",
             "| α | H_S | n_S | % transform | % stage=past | π0 size | π0 reward | π_t1 size | "
             "π_t2 size | TAIG size | TAIG reward |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    thesis = thesis_values()["table_8_1"]
    for i, s in enumerate(summaries):
        t = thesis[i] if i < len(thesis) else None

        def cell(key, digits, t=t, s=s):
            own = f"{s[key + '_mean']:.{digits}f} ± {s[key + '_std']:.{digits}f}"
            return own if t is None else f"{own} ({t[key][0]:.{digits}f})"

        pct = f"{s['transform_pct']:.0f}%" + (f" ({t['transform_pct']}%)" if t else "")
        lines.append(
            f"| {s['alpha']} | {s['split_threshold_max']} | {s['n_splits']} | {pct} | "
            f"{s['stage_feature_pct']:.0f}% | {cell('size', 1)} | {cell('reward', 2)} | "
            f"{cell('t1_size', 1)} | {cell('t2_size', 1)} | {cell('taig_size', 1)} | "
            f"{cell('taig_reward', 2)} |")
    return ("\n".join(lines) + "\n\nIn parentheses: the thesis's figure.\n\n"
            + claims_block_8_1(summaries))


def _write_table(out_dir: str, name: str, rows: list[dict], summaries: list[dict], meta: dict,
                 text: str) -> list[str]:
    """Per-trial rows, the summary as CSV/JSON, and the Markdown table with the command that
    made it (``meta["command"]``); the paths written."""
    paths = write_rows(out_dir, f"{name}_trials", rows, meta)
    paths.append(write_csv(os.path.join(out_dir, f"{name}.csv"), summaries))
    paths.append(write_json(os.path.join(out_dir, f"{name}.json"),
                            {"meta": run_metadata(meta), "summaries": summaries}))
    md = os.path.join(out_dir, f"{name}.md")
    with open(md, "w", encoding="utf-8") as fh:
        fh.write(text + f"\nMade by: `{meta['command']}`\n")
    paths.append(md)
    return paths


# --------------------------------------------------------------------------------------------
# Size control on Robot Navigation B (beyond the thesis: a leaf budget, §9.2's size penalty)
# --------------------------------------------------------------------------------------------

#: The variants measured: none, leaf budgets, size penalties λ (CQIParams), on Table D.3's entry.
SIZE_CONTROL_VARIANTS = ({}, {"max_leaves": 4}, {"max_leaves": 8}, {"max_leaves": 16},
                         {"max_leaves": 32}, {"size_penalty": 0.0003}, {"size_penalty": 0.001},
                         {"size_penalty": 0.003}, {"size_penalty": 0.01}, {"size_penalty": 0.03})
SIZE_CONTROL_LABELS = ("CQI (R)", "CQI2 (R)")


def _variant_name(variant: dict) -> str:
    if not variant:
        return "none"
    return ", ".join(f"{k} {v:g}" for k, v in variant.items())


def reproduce_size_control(full: bool = False, out_dir: str = "results/size_control_rn_b_reduced",
                           trials: int | None = None, scale: float | None = None,
                           labels=SIZE_CONTROL_LABELS, variants=SIZE_CONTROL_VARIANTS,
                           progress: bool = True) -> dict:
    """Table D.3's RN-B entries (``labels``) trained with each size-control ``variant``: tree
    size before and after removing redundant splits (:meth:`DecisionTree.simplified`,
    which leaves the greedy policy and so the reward unchanged), and reward."""
    scale = (1.0 if full else REDUCED_SCALE) if scale is None else scale
    trials = (FULL_TRIALS if full else REDUCED_TRIALS) if trials is None else trials
    eval_steps = FULL_EVAL_STEPS if full else REDUCED_EVAL_STEPS
    env = "RobotNavigationB-v0"
    table = table_entries(load_config_file("table_d3"), env)[env]
    unknown = sorted(set(labels) - set(table))
    if unknown:
        raise ValueError(f"no Table D.3 entry {unknown} for {env}; known: {sorted(table)}")
    t0 = time.perf_counter()
    rows, summaries = [], []
    for label in labels:
        for variant in variants:
            configs = trial_configs({**table[label], **variant}, scale, trials)
            out = []
            for c in configs:
                r = run_trial(c, eval_steps, keep_policy=True)
                r["simplified_size"] = r.pop("policy").tree.simplified().n_nodes
                r.update(label=label, variant=_variant_name(variant))
                r.pop("curve", None)
                out.append(r)
            s = {"label": label, "variant": _variant_name(variant), **summarize(out),
                 "simplified_size_mean": float(np.mean([r["simplified_size"] for r in out])),
                 "seconds_mean": float(np.mean([r["train_seconds"] for r in out]))}
            summaries.append(s)
            rows.extend(out)
            _log(progress, f"[size control] {label} {s['variant']}: size {s['size_mean']:.1f} "
                           f"(simplified {s['simplified_size_mean']:.1f}), reward "
                           f"{s['reward_mean']:.2f} ± {s['reward_std']:.2f}")
    lines = [f"Size control on {env} ({'thesis scale' if full else f'scale {scale:g}'}; {trials} "
             f"trials; evaluation {eval_steps} steps at ε = 0.05; Table D.3 hyper-parameters)", "",
             "| Entry | Size control | Size avg ± sd | Simplified size | Reward avg ± sd | "
             "Train s |", "|---|---|---|---|---|---|"]
    for s in summaries:
        lines.append(f"| {s['label']} | {s['variant']} | {s['size_mean']:.1f} ± "
                     f"{s['size_std']:.1f} | {s['simplified_size_mean']:.1f} | "
                     f"{s['reward_mean']:.2f} ± {s['reward_std']:.2f} | {s['seconds_mean']:.1f} |")
    text = "\n".join(lines) + "\n"
    command = ("taig-learn reproduce size-control" + (" --full" if full else "")
               + ("" if scale in (1.0, REDUCED_SCALE) else f" --scale {scale:g}")
               + ("" if trials == (FULL_TRIALS if full else REDUCED_TRIALS)
                  else f" --trials {trials}")
               + ("" if tuple(labels) == SIZE_CONTROL_LABELS
                  else " --labels " + " ".join(shlex.quote(x) for x in labels))
               + ("" if tuple(variants) == SIZE_CONTROL_VARIANTS else " --variants " + " ".join(
                   "none" if not v else ",".join(f"{k}={x:g}" for k, x in v.items())
                   for v in variants))
               + f" --out-dir {shlex.quote(out_dir)}")
    meta = {"command": command, "full": full, "scale": scale, "trials": trials,
            "eval_steps": eval_steps, "seconds": round(time.perf_counter() - t0, 1)}
    paths = _write_table(out_dir, "size_control", rows, summaries, meta, text)
    return {"summaries": summaries, "rows": rows, "text": text, "paths": paths}


def rerender(table: str, out_dir: str, figures: bool = True) -> dict:
    """Rewrite a finished reproduction's Markdown table (with the thesis's figures and the
    claimed-orderings block) and, for Table 7.1, its figures, from the JSON files it wrote;
    nothing is trained. The ``Made by`` line keeps the command that produced the numbers."""
    import json

    name = {"table-7.1": "table_7_1", "table-8.1": "table_8_1"}.get(table)
    if name is None:
        raise ValueError(f"--rerender applies to table-7.1 and table-8.1, not {table!r}")
    path = os.path.join(out_dir, f"{name}.json")
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        raise FileNotFoundError(f"no {name}.json in {out_dir}: nothing to re-render") from None
    meta, summaries = data["meta"], data["summaries"]
    _attach_trial_values(name, out_dir, summaries)
    title = meta.get("title") or _title_from_meta(name, meta)
    fmt = format_table if name == "table_7_1" else format_table_8_1
    text = fmt(summaries, title)
    md = os.path.join(out_dir, f"{name}.md")
    with open(md, "w", encoding="utf-8") as fh:
        fh.write(text + f"\nMade by: `{meta['command']}`\n")
    paths = [md]
    if name == "table_7_1" and figures:
        with open(os.path.join(out_dir, f"{name}_trials.json"), encoding="utf-8") as fh:
            rows = json.load(fh)["rows"]
        paths.extend(_figures(rows, out_dir))
    return {"summaries": summaries, "text": text, "paths": paths}


def _attach_trial_values(name: str, out_dir: str, summaries: list[dict]) -> None:
    """Give summaries written before the trials' values were kept those values, from the
    run's ``<name>_trials.json`` (what the claimed orderings are tested on)."""
    import json

    path = os.path.join(out_dir, f"{name}_trials.json")
    if not os.path.exists(path):
        return
    with open(path, encoding="utf-8") as fh:
        rows = json.load(fh)["rows"]
    for s in summaries:
        if name == "table_7_1":
            mine = [r for r in rows if r.get("env") == s["env"] and r.get("label") == s["label"]]
            s.setdefault("size_values", [float(r["tree_size"]) for r in mine])
            s.setdefault("reward_values", [float(r["avg_reward"]) for r in mine])
        else:
            mine = [r for r in rows if r.get("label") == s["label"] and r.get("transformed")]
            s.setdefault("taig_reward_values", [float(r["taig_reward"]) for r in mine])


def _title_from_meta(name: str, meta: dict) -> str:
    scale = "thesis scale" if meta.get("full") else f"reduced scale {meta.get('scale', 0.1):g}"
    if name == "table_7_1":
        return (f"Table 7.1 ({scale}; {meta['trials']} trials; evaluation {meta['eval_steps']} "
                f"steps at ε = 0.05)")
    budget = (f"{meta['eval_steps']} evaluation steps" if meta.get("eval_steps") else
              f"{meta.get('eval_episodes')} evaluation episodes")
    return (f"Table 8.1 ({scale}; {meta['trials']} trials; {budget} at ε = 0.05, same seeds for "
            f"tree and TAIG)")
