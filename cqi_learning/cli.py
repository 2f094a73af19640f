"""``taig-learn``: train, evaluate and export decision-tree policies; reproduce and sweep.

Sub-commands::

    taig-learn train --env rn-a --method cqi [--config FILE] [--alpha ...] --out policy.json
    taig-learn evaluate policy.json [--steps 50000] [--epsilon 0.05]
    taig-learn export-tree policy.json --out tree.svg        (.dot, .svg, .png or .txt)
    taig-learn export-taig policy.json --out-dir DIR         (graph YAML + listing [+ SVG])
    taig-learn reproduce table-7.1|table-8.1 [--full] [--out-dir results/...]
    taig-learn sweep --env vi --method cqi2 [--address ray://...] [--backend serial]
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED = 130  # as a shell reports a process ended by SIGINT


TRAIN_KEYS = ("alpha", "gamma", "split_threshold_max", "n_splits", "visit_decay",
              "split_threshold_decay", "history_min", "significance", "eps_min", "eps_decay_steps",
              "max_episode_steps", "steps", "seed", "num_envs", "warmup_steps")


def _train_config(args):
    from .training import TrainConfig

    cfg: dict = {}
    if args.entry and not args.config:
        raise ValueError("--entry needs --config (a table file such as config/learning/table_d3.yaml)")
    if args.config:
        from .experiments.configs import entry, load_config_file

        data = load_config_file(args.config)
        if args.entry:
            data = entry(data, args.entry)
        known = set(TRAIN_KEYS) | {"method", "env", "env_settings", "fcfs", "label", "notes"}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"{args.config}: unknown setting(s) {sorted(unknown)}")
        cfg.update({k: v for k, v in data.items() if k not in ("label", "notes")})
    for key in TRAIN_KEYS + ("method", "env"):
        value = getattr(args, key, None)
        if value is not None:
            cfg[key] = value
    if args.env_setting:
        settings = dict(cfg.get("env_settings") or {})
        for item in args.env_setting:
            if "=" not in item:
                raise ValueError(f"--env-setting expects KEY=VALUE, got {item!r}")
            k, v = item.split("=", 1)
            try:
                settings[k] = json.loads(v)
            except json.JSONDecodeError:
                settings[k] = v
        cfg["env_settings"] = settings
    cfg.setdefault("method", "cqi")
    cfg.setdefault("env", "RobotNavigationA-v0")
    return TrainConfig(**cfg)


def cmd_train(args) -> int:
    from .training import evaluate, train
    from .training.policy_file import policy_document, save_policy

    config = _train_config(args)
    bar = None
    if not args.no_progress:
        from tqdm import tqdm

        bar = tqdm(total=config.steps, unit="step", unit_scale=True, dynamic_ncols=True,
                   desc=f"{config.method} on {config.env}", file=sys.stderr)
    state = {"done": 0, "saved": time.monotonic()}

    def save(res, ev=None) -> None:
        save_policy(args.out, policy_document(
            res.policy(), config.env, config.env_settings, config.method,
            config.hyper_parameters(), config.seed,
            extra={"train_seconds": res.seconds, "train_steps_per_second": res.steps_per_second,
                   "steps_done": res.steps_done, "complete": res.steps_done >= config.steps,
                   "eval_avg_reward": ev.mean_return if ev else None,
                   "eval_steps": args.eval_steps if ev else 0}))

    def progress(done, res):
        if args.checkpoint_seconds > 0 and done < config.steps and \
                time.monotonic() - state["saved"] >= args.checkpoint_seconds:
            save(res)  # a checkpoint: a crash or a kill loses at most this much training
            state["saved"] = time.monotonic()
        if bar is None:
            return
        bar.update(done - state["done"])
        state["done"] = done
        recent = res.episode_returns[-100:]
        rate = done / max(1e-9, res.seconds)
        bar.set_postfix({"steps/s": f"{rate:,.0f}", "tree": res.tree_size,
                         "return": f"{recent.mean():.1f}" if recent.size else "n/a"})

    res = train(config, progress=progress, chunk_steps=max(1000, min(50_000, config.steps // 50 or 1)))
    if bar is not None:
        bar.close()
    if res.interrupted:
        save(res)
        print(f"interrupted after {res.steps_done} of {config.steps} steps (tree size "
              f"{res.tree_size}); the policy learned so far is in {args.out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    ev = evaluate(res, steps=args.eval_steps) if args.eval_steps > 0 else None
    save(res, ev)
    line = (f"trained {config.method} on {config.env}: {config.steps} steps in "
            f"{res.seconds:.1f} s ({res.steps_per_second:,.0f} steps/s), tree size {res.tree_size}")
    if ev:
        line += f", avg reward {ev.mean_return:.3f} over {ev.n_episodes} evaluation episodes"
    print(line)
    print(f"policy written to {args.out}")
    return EXIT_OK


def cmd_evaluate(args) -> int:
    from .training.policy_file import evaluate_policy, load_policy, spec_of

    policy, doc = load_policy(args.policy)
    ev = evaluate_policy(policy, spec_of(doc), steps=args.steps, seed=args.seed,
                         epsilon=args.epsilon, max_episode_steps=args.max_episode_steps)
    out = {"policy": args.policy, "env": doc["env"], "tree_size": policy.n_nodes,
           "avg_reward": ev.mean_return, "episodes": ev.n_episodes, "steps": args.steps,
           "epsilon": args.epsilon, "seed": args.seed}
    print(json.dumps(out) if args.json else
          f"{doc['env']}: tree size {policy.n_nodes}, avg reward {ev.mean_return:.3f} over "
          f"{ev.n_episodes} episodes ({args.steps} steps, ε = {args.epsilon})")
    return EXIT_OK


def _render_dot(dot_text: str, path: str, fmt: str) -> None:
    exe = shutil.which("dot")
    if exe is None:
        raise RuntimeError(f"writing .{fmt} needs Graphviz's 'dot' program; install graphviz or "
                           f"write .dot instead")
    proc = subprocess.run([exe, f"-T{fmt}", "-o", path], input=dot_text.encode(),
                          capture_output=True, timeout=120, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"dot failed: {proc.stderr.decode(errors='replace').strip()}")


def cmd_export_tree(args) -> int:
    from .training.policy_file import load_policy

    policy, doc = load_policy(args.policy)
    ext = os.path.splitext(args.out)[1].lower().lstrip(".")
    if ext not in ("dot", "svg", "png", "txt"):
        raise ValueError(f"--out must end in .dot, .svg, .png or .txt, got {args.out!r}")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    name = f"{doc['method']}_{doc['env']}"
    if ext == "txt":
        text = policy.tree.to_text()
    else:
        text = policy.tree.to_dot(name)
    if ext in ("dot", "txt"):
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        _render_dot(text, args.out, ext)
    print(f"tree ({policy.n_nodes} nodes) written to {args.out}")
    return EXIT_OK


def cmd_export_taig(args) -> int:
    from taig_core import graph_to_listing, render_graph, save_graph

    from .taig_export import learn_taig, library_for, taig_size, tree_to_graph
    from .training.policy_file import load_policy, spec_of

    policy, doc = load_policy(args.policy)
    spec = spec_of(doc)
    env = spec.make_gym()
    library = library_for(policy, spec.action_names, args.condition_style)
    taig = learn_taig(policy, env, library.action_pids, episodes=args.episodes, seed=args.seed,
                      name=args.name, condition_style=args.condition_style,
                      max_steps=args.max_steps)
    if taig is None:
        if args.require_stages:
            print("no two-stage feature found: the policy cannot be split into WHILE loops",
                  file=sys.stderr)
            return EXIT_ERROR
        graph = tree_to_graph(policy.tree, library.action_pids, args.name, args.condition_style)
        summary = {"transformed": False, "size": taig_size(graph)}
        print("no two-stage feature found; writing the single-loop TAIG (WHILE NOT done)")
    else:
        graph = taig.graph
        f = taig.feature
        summary = {"transformed": True, "dimension": f.dimension, "comp": f.comp, "u": f.u,
                   "size": taig.size, "stage1_tree_size": taig.tree_stage1.n_nodes,
                   "stage2_tree_size": taig.tree_stage2.n_nodes}
        print(f"stage feature: dimension {f.dimension} ({policy.tree.feature_name(f.dimension)}),"
              f" {f.initial:g} -> {f.final:g}, u_D = {f.u:g}; TAIG size {taig.size}")
    os.makedirs(args.out_dir, exist_ok=True)
    yaml_path = os.path.join(args.out_dir, f"{args.name}.yaml")
    listing_path = os.path.join(args.out_dir, f"{args.name}.txt")
    save_graph(yaml_path, graph)
    with open(listing_path, "w", encoding="utf-8") as fh:
        fh.write(graph_to_listing(graph))
    written = [yaml_path, listing_path]
    if args.svg:
        svg = os.path.join(args.out_dir, f"{args.name}.svg")
        render_graph(graph, svg)
        written.append(svg)
    with open(os.path.join(args.out_dir, f"{args.name}.json"), "w", encoding="utf-8") as fh:
        json.dump({"policy": args.policy, **summary}, fh, indent=1)
    print("written: " + ", ".join(written))
    return EXIT_OK


def cmd_reproduce(args) -> int:
    from .experiments.reproduce import reproduce_table_7_1, reproduce_table_8_1

    out_dir = args.out_dir or os.path.join("results", args.table.replace("-", "_").replace(".", "_")
                                           + ("_full" if args.full else "_reduced"))
    kwargs = {"full": args.full, "out_dir": out_dir, "trials": args.trials,
              "backend": args.backend, "address": args.address, "progress": not args.quiet}
    if args.scale is not None:
        kwargs["scale"] = args.scale
    if args.table == "table-7.1":
        if args.envs:
            kwargs["envs"] = args.envs
        if args.labels:
            kwargs["labels"] = args.labels
        if args.config:
            kwargs["config_file"] = args.config
        summary = reproduce_table_7_1(**kwargs)
    elif args.labels or args.config:
        raise ValueError("--labels and --config apply to table-7.1 only")
    else:
        summary = reproduce_table_8_1(**kwargs)
    print(summary["text"])
    print("written: " + ", ".join(summary["paths"]))
    return EXIT_OK


def cmd_sweep(args) -> int:
    from .experiments.sweep import run_sweep

    fixed = {}
    for item in args.fix or []:
        if "=" not in item:
            raise ValueError(f"--fix expects NAME=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        fixed[k] = json.loads(v)
    out = run_sweep(args.env, args.method, args.out_dir, seeds=range(args.seeds),
                    scale=args.scale, backend=args.backend, address=args.address,
                    eval_steps=args.eval_steps, limit=args.limit, fixed=fixed or None,
                    on_result=None if args.quiet else
                    lambda r: print(f"  seed {r['seed']}: size {r['tree_size']}, reward "
                                    f"{r['avg_reward']:.2f}", file=sys.stderr))
    for key in ("R", "S"):
        b = out["best"][key]
        hp = {k: b[k] for k in ("alpha", "split_threshold_max", "n_splits", "history_min") if k in b}
        print(f"best ({key}): {hp} size {b['size_mean']:.1f} ± {b['size_std']:.1f}, reward "
              f"{b['reward_mean']:.3f} ± {b['reward_std']:.3f}")
    print("written: " + ", ".join(out["paths"]))
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="taig-learn", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)

    t = sub.add_parser("train", help="train a tree policy and save it as JSON")
    t.add_argument("--config", help="YAML file of settings, or a table file with --entry")
    t.add_argument("--entry", help='entry of a table file, e.g. "RobotNavigationA-v0/CQI (R)"')
    t.add_argument("--env", help="RobotNavigationA-v0 / RobotNavigationB-v0 / VehicleIntersection-v0 "
                   "or rn-a / rn-b / vi (numba kernels), any registered gymnasium id such as "
                   "CartPole-v1, or module:Class for your own environment")
    t.add_argument("--num-envs", type=int,
                   help="gymnasium tasks: copies stepped together by gymnasium.vector (default 8)")
    t.add_argument("--warmup-steps", type=int,
                   help="gymnasium tasks: random steps whose observed range bounds the unbounded "
                        "observation dimensions (default 10000)")
    t.add_argument("--method", choices=("pcqi", "cqi", "cqi2", "pyeatt"))
    t.add_argument("--steps", type=int)
    t.add_argument("--seed", type=int)
    t.add_argument("--alpha", type=float)
    t.add_argument("--gamma", type=float)
    t.add_argument("--split-threshold-max", "--H-S", dest="split_threshold_max", type=float)
    t.add_argument("--n-splits", "--n-S", dest="n_splits", type=int)
    t.add_argument("--visit-decay", type=float)
    t.add_argument("--split-threshold-decay", type=float)
    t.add_argument("--history-min", type=int)
    t.add_argument("--significance", type=float)
    t.add_argument("--eps-min", type=float)
    t.add_argument("--eps-decay-steps", type=int)
    t.add_argument("--max-episode-steps", type=int)
    t.add_argument("--env-setting", action="append", metavar="KEY=VALUE",
                   help="environment setting (JSON value), repeatable")
    t.add_argument("--eval-steps", type=int, default=50_000,
                   help="evaluation steps after training (0 to skip)")
    t.add_argument("--out", default="policy.json")
    t.add_argument("--checkpoint-seconds", type=float, default=60.0,
                   help="write the policy learned so far to --out this often (0: only at the "
                        "end); Ctrl-C also writes it")
    t.add_argument("--no-progress", action="store_true")
    t.set_defaults(fn=cmd_train)

    e = sub.add_parser("evaluate", help="evaluate a saved policy")
    e.add_argument("policy")
    e.add_argument("--steps", type=int, default=50_000)
    e.add_argument("--epsilon", type=float, default=0.05)
    e.add_argument("--seed", type=int, default=1_000_003)
    e.add_argument("--max-episode-steps", type=int, default=0)
    e.add_argument("--json", action="store_true")
    e.set_defaults(fn=cmd_evaluate)

    x = sub.add_parser("export-tree", help="write a policy's tree as DOT, SVG, PNG or text")
    x.add_argument("policy")
    x.add_argument("--out", required=True)
    x.set_defaults(fn=cmd_export_tree)

    g = sub.add_parser("export-taig", help="transform a policy into a TAIG (chapter 8)")
    g.add_argument("policy")
    g.add_argument("--out-dir", required=True)
    g.add_argument("--name", default="learned_taig")
    g.add_argument("--episodes", type=int, default=100, help="runs observed by FindSubtaskFeature")
    g.add_argument("--max-steps", type=int, default=500)
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--condition-style", choices=("dimension", "per_dimension"), default="dimension")
    g.add_argument("--require-stages", action="store_true",
                   help="fail instead of writing a single-loop TAIG when no stage feature is found")
    g.add_argument("--svg", action="store_true", help="also render the graph (needs dot)")
    g.set_defaults(fn=cmd_export_taig)

    r = sub.add_parser("reproduce", help="reproduce Table 7.1 or Table 8.1")
    r.add_argument("table", choices=("table-7.1", "table-8.1"))
    r.add_argument("--full", action="store_true", help="the thesis's scale (steps, 10 trials)")
    r.add_argument("--scale", type=float, help="override the step scale (default 0.1, full 1.0)")
    r.add_argument("--trials", type=int)
    r.add_argument("--envs", nargs="+", help="Table 7.1 environments to run")
    r.add_argument("--labels", nargs="+", metavar="LABEL",
                   help="Table 7.1 entries to run, e.g. 'CQI2 (R)' (default: all)")
    r.add_argument("--config", metavar="FILE",
                   help="Table 7.1 hyper-parameters: a Table-D.3-style YAML file, or the name of "
                        "one in config/learning (default: table_d3 with --full, else "
                        "reduced_scale)")
    r.add_argument("--out-dir")
    r.add_argument("--backend", choices=("serial", "ray"), default="serial")
    r.add_argument("--address", help="Ray cluster address (with --backend ray)")
    r.add_argument("--quiet", action="store_true")
    r.set_defaults(fn=cmd_reproduce)

    s = sub.add_parser("sweep", help="grid search of Table D.1 / D.2 on Ray (local by default)")
    s.add_argument("--env", required=True)
    s.add_argument("--method", required=True, choices=("pcqi", "cqi", "cqi2", "pyeatt"))
    s.add_argument("--address", help="Ray cluster address; default: start Ray on this machine")
    s.add_argument("--backend", choices=("ray", "serial"), default="ray")
    s.add_argument("--seeds", type=int, default=2, help="trials per grid point")
    s.add_argument("--scale", type=float, default=0.1, help="step scale relative to the thesis")
    s.add_argument("--eval-steps", type=int, default=10_000)
    s.add_argument("--limit", type=int, help="only the first N grid points")
    s.add_argument("--fix", action="append", metavar="NAME=VALUE", help="pin a hyper-parameter")
    s.add_argument("--out-dir", default="results/sweeps")
    s.add_argument("--quiet", action="store_true")
    s.set_defaults(fn=cmd_sweep)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.fn(args)
    except (ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"taig-learn {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
