"""``taig-learn``: train, evaluate and export decision-tree policies; reproduce and sweep.

Sub-commands::

    taig-learn train --env rn-a --method cqi [--config FILE] [--alpha ...] --out policy.json
    taig-learn train --env CartPole-v1 --method viper [--oracle FILE] [--max-leaves 8]
    taig-learn evaluate policy.json [--steps 50000] [--epsilon 0.05]
    taig-learn export-tree policy.json -o tree.svg           (--format svg|png|dot|py|json|txt)
    taig-learn export-taig policy.json --out-dir DIR         (graph YAML + listing + run file)
    taig-learn reproduce table-7.1|table-8.1|size-control [--full] [--out-dir results/...]
    taig-learn reproduce interpretable [--envs CartPole-v1 ...] [--trials 5]  (CQI vs VIPER)
    taig-learn sweep --env vi --method cqi2 [--address ray://...] [--backend serial]

Bad input is a one-line error with exit status 2, found before any training starts: every
number has a range (:data:`MAX_STEPS` steps, :data:`MAX_NUM_ENVS` copies,
:data:`MAX_WARMUP_STEPS` warm-up steps, :data:`MAX_LEAVES` leaves, seeds below 2**32 — the
same bounds hold for values from a ``--config`` file), environment settings are tried on the
environment, output paths must be writable files (or, for ``--out-dir``, directories), and
names stay inside their directory.
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

from taig_core import TaigError, normalize_graph_name

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED = 130  # as a shell reports a process ended by SIGINT

MAX_STEPS = 10**9
"""Steps of any kind (training, evaluation, decay, episodes' limits): hours even for the numba
kernels, and far past the thesis's longest run."""
MAX_NUM_ENVS = 1024
"""Copies of a gymnasium task stepped together."""
MAX_WARMUP_STEPS = 10**7
"""Random steps that bound a gymnasium task's unbounded observations."""
MAX_LEAVES = 10**6
"""A leaf budget (the kernels keep it as a 64-bit number; trees learned are thousands)."""
MAX_SEED = 2**32 - 1
"""Seeds, as numpy's generators take them."""
MAX_N_SPLITS = 1000
"""n_S: candidate splits per dimension kept by every leaf."""


class UsageError(ValueError):
    """Bad input found after the flags were parsed (a path, a name, a setting): exit 2."""


def _number(kind, low=None, high=None, low_open=False, high_open=False, zero_ok=False,
            most=None):
    """An argparse ``type`` that parses ``kind`` (int or float) and checks its range, so that a
    bad value is a usage error naming the flag and the range (``zero_ok``: 0 is also allowed;
    ``most``: an upper bound beside the lower one — "must be >= 1", "must be at most 1,000")."""
    lo = "(" if low_open else "["
    hi = ")" if high_open else "]"
    what = "an integer" if kind is int else "a number"
    if low is not None and high is not None:
        rng = f"in {lo}{low}, {high}{hi}"
    elif low is not None:
        rng = f"{'>' if low_open else '>='} {low}"
    else:
        rng = f"{'<' if high_open else '<='} {high}"
    rng += " (or 0)" if zero_ok else ""
    expected = rng if most is None else f"{rng}, at most {most:,}"

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what} {expected}, got {text!r}") \
                from None
        if kind is float and value != value:
            raise argparse.ArgumentTypeError(f"expected {what} {expected}, got {text!r}")
        if most is not None and value > most:
            raise argparse.ArgumentTypeError(f"must be at most {most:,}, got {text}")
        if zero_ok and value == 0:
            return value
        if (low is not None and (value < low or (low_open and value == low))) or \
                (high is not None and (value > high or (high_open and value == high))):
            raise argparse.ArgumentTypeError(f"must be {rng}, got {text}")
        return value

    parse.__name__ = kind.__name__  # argparse names the type in some messages
    return parse


POSITIVE_INT = _number(int, 1, most=MAX_STEPS)
COUNT = _number(int, 0, most=MAX_STEPS)
SEED = _number(int, 0, most=MAX_SEED)
NUM_ENVS = _number(int, 1, most=MAX_NUM_ENVS)
WARMUP = _number(int, 0, most=MAX_WARMUP_STEPS)
PROBABILITY = _number(float, 0.0, 1.0)
RATE = _number(float, 0.0, 1.0, low_open=True)  # α, D: (0, 1]
DECAY = _number(float, 0.0, 1.0, low_open=True, high_open=True)
POSITIVE = _number(float, 0.0, low_open=True)
NON_NEGATIVE = _number(float, 0.0)
N_SPLITS = _number(int, 2, most=MAX_N_SPLITS)
LEAF_BUDGET = _number(int, 2, zero_ok=True, most=MAX_LEAVES)
SCALE = _number(float, 0.0, 10.0, low_open=True)


TRAIN_KEYS = ("alpha", "gamma", "split_threshold_max", "n_splits", "visit_decay",
              "split_threshold_decay", "history_min", "significance", "eps_min", "eps_decay_steps",
              "max_episode_steps", "steps", "seed", "num_envs", "warmup_steps")

SIZE_KEYS = ("max_leaves", "size_penalty")
#: Adaptive CQI (beyond the thesis; gymnasium path): cqi_learning/trees/cqi_adaptive.py.
ADAPTIVE_KEYS = ("data_thresholds", "undo_below")

#: The range check of each integer setting, whether it comes from a flag or a --config file.
INT_SETTINGS = {"steps": POSITIVE_INT, "seed": SEED, "num_envs": NUM_ENVS,
                "warmup_steps": WARMUP, "history_min": POSITIVE_INT,
                "eps_decay_steps": POSITIVE_INT, "max_episode_steps": COUNT,
                "max_leaves": LEAF_BUDGET, "n_splits": N_SPLITS}


def _check_int_settings(cfg: dict, source: str) -> None:
    """Refuse an integer setting of ``cfg`` outside its flag's range (UsageError)."""
    for key, parse in INT_SETTINGS.items():
        value = cfg.get(key)
        if value is None:
            continue
        if isinstance(value, float) and value.is_integer() and abs(value) < 2**63:
            value = int(value)  # 1.0e+6 in a YAML file
        try:
            cfg[key] = parse(str(value)) if type(value) is int else parse(repr(value))
        except argparse.ArgumentTypeError as exc:
            raise UsageError(f"{source}: {key}: {exc}") from None


def _writable_file(path: str, flag: str) -> None:
    """Check, before any work is done for it, that ``path`` can be written as a file (the
    directories missing on the way made when it is saved); UsageError when not."""
    if os.path.isdir(path):
        raise UsageError(f"{flag} {path} is a directory; give a file name")
    if os.path.lexists(path) and not os.path.isfile(path):
        raise UsageError(f"{flag} {path} exists and is not a regular file")
    _probe_directory(os.path.dirname(os.path.abspath(path)), f"{flag} {path}")


def _writable_dir(path: str, flag: str) -> None:
    """Check that files can be written in directory ``path`` (made when written to)."""
    if os.path.lexists(path) and not os.path.isdir(path):
        raise UsageError(f"{flag} {path} exists and is not a directory")
    _probe_directory(os.path.abspath(path), f"{flag} {path}")


def _probe_directory(directory: str, what: str) -> None:
    """Write and remove a file in ``directory``, or in the nearest ancestor that exists (the
    rest is made at the save): nothing is left behind, not even a directory."""
    existing = directory
    while not os.path.lexists(existing) and os.path.dirname(existing) != existing:
        existing = os.path.dirname(existing)
    if not os.path.isdir(existing):
        raise UsageError(f"{what}: {existing} is not a directory")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".taig-learn-check-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"{what}: cannot write there ({exc.strerror or exc})") from None


def _policy_input(path: str) -> None:
    """A policy argument must be a file (a missing one is load_policy's error)."""
    if os.path.isdir(path):
        raise UsageError(f"{path} is a directory, not a policy file")
    if os.path.exists(path) and not os.path.isfile(path):
        raise UsageError(f"{path} is not a regular file, not a policy file")


def _safe_name(name: str) -> str:
    """``--name`` as a graph name that stays inside ``--out-dir`` (UsageError otherwise)."""
    try:
        return normalize_graph_name(name)
    except TaigError as exc:
        raise UsageError(f"--name: {exc}") from None


def _train_config(args):
    from .training import TrainConfig  # deferred: start-up time

    cfg: dict = {}
    if args.entry and not args.config:
        raise ValueError("--entry needs --config (a table file such as config/learning/table_d3.yaml)")
    if args.config:
        from .training.hyperparameters import entry, load_config_file  # deferred: start-up time

        data = load_config_file(args.config)
        if args.entry:
            data = entry(data, args.entry)
        known = set(TRAIN_KEYS) | set(SIZE_KEYS) | set(ADAPTIVE_KEYS) | {"reference_bugs", "method", "env", "env_settings", "fcfs", "label", "notes"}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"{args.config}: unknown setting(s) {sorted(unknown)}")
        cfg.update({k: v for k, v in data.items() if k not in ("label", "notes")})
        _check_int_settings(cfg, args.config)
    for key in TRAIN_KEYS + SIZE_KEYS + ADAPTIVE_KEYS + ("method", "env"):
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
    if not args.config:
        _table_d3_defaults(cfg)
    return TrainConfig(**cfg)


#: Hyper-parameters a built-in environment's training takes from Table D.3 when not given.
D3_KEYS = ("alpha", "split_threshold_max", "n_splits", "history_min")


def _table_d3_defaults(cfg: dict) -> None:
    """Fill the hyper-parameters the command line left out from Table D.3's reward-optimised
    entry of the method (built-in environments only), and say so on stderr."""
    from .training.env_spec import is_builtin_env  # deferred: start-up time
    from .training.hyperparameters import table_d3_entry  # deferred: start-up time

    if not is_builtin_env(cfg["env"]):
        return
    entry = table_d3_entry(cfg["env"], cfg["method"])
    taken = {k: entry[k] for k in D3_KEYS if k in entry and k not in cfg}
    cfg.update(taken)
    if taken:
        text = ", ".join(f"{k} {v:g}" for k, v in taken.items())
        print(f"defaults from Table D.3 ({entry['env']}/{entry['label']}): {text}",
              file=sys.stderr)


#: ``train`` flags that set a CQI-family or Pyeatt hyper-parameter (not VIPER's).
TREE_Q_FLAGS = ("alpha", "gamma", "split_threshold_max", "n_splits", "visit_decay",
                "split_threshold_decay", "history_min", "significance", "eps_min",
                "eps_decay_steps", "steps", "num_envs", "warmup_steps", "size_penalty",
                "data_thresholds", "undo_below")


def cmd_train_viper(args) -> int:
    """``train --method viper``: distil a DQN oracle into a tree; the same policy file as CQI."""
    from .experiments.viper_train import viper_policy_document  # deferred: start-up time
    from .training.env_spec import is_builtin_env  # deferred: start-up time

    # deferred: start-up time
    from .training.policy_file import TreePolicy, evaluate_policy, save_policy, spec_of

    given = [f"--{k.replace('_', '-')}" for k in TREE_Q_FLAGS if getattr(args, k, None) is not None]
    if args.config or args.entry or given:
        raise UsageError(f"--method viper takes --env, --env-setting, --max-leaves, --oracle, "
                         f"--viper-iterations, --seed, --max-episode-steps, --eval-steps and "
                         f"--out; not {', '.join(given) or '--config/--entry'}")
    env = args.env or "CartPole-v1"
    if is_builtin_env(env):
        raise UsageError(f"--method viper runs on gymnasium tasks (CartPole-v1, MountainCar-v0, "
                         f"...), not the built-in {env}")
    if args.max_leaves is not None and args.max_leaves < 2:
        raise UsageError("--max-leaves must be >= 2 for VIPER (scikit-learn's max_leaf_nodes)")
    settings = {}
    for item in args.env_setting or []:
        k, sep, v = item.partition("=")
        if not sep:
            raise UsageError(f"--env-setting expects KEY=VALUE, got {item!r}")
        try:
            settings[k] = json.loads(v)
        except json.JSONDecodeError:
            settings[k] = v
    _writable_file(args.out, "--out")
    if args.oracle:
        _writable_file(args.oracle, "--oracle")
    try:
        doc = viper_policy_document(
            env, settings, oracle_path=args.oracle, seed=args.seed or 0,
            log=None if args.no_progress else (lambda m: print(m, file=sys.stderr, flush=True)),
            max_leaves=args.max_leaves, iterations=args.viper_iterations,
            max_episode_steps=args.max_episode_steps)
    except TypeError as exc:
        raise UsageError(f"--env {env}: {exc}") from None
    policy = TreePolicy.from_dict(doc["policy"])
    ev = evaluate_policy(policy, spec_of(doc), steps=args.eval_steps) if args.eval_steps else None
    doc["eval_avg_reward"] = ev.mean_return if ev else None
    doc["eval_steps"] = args.eval_steps if ev else 0
    save_policy(args.out, doc)
    line = (f"trained viper on {env}: {doc['leaves']} leaves ({doc['tree_size']} nodes) in "
            f"{doc['train_seconds']:.1f} s, best iteration {doc['best_iteration']}")
    if ev:
        line += f", avg reward {ev.mean_return:.3f} over {ev.n_episodes} evaluation episodes"
    print(line)
    print(f"policy written to {args.out}")
    return EXIT_OK


def cmd_train(args) -> int:
    from .training import evaluate, make_env_spec, train  # deferred: start-up time

    if args.method == "viper":
        return cmd_train_viper(args)
    from .training.policy_file import policy_document, save_policy  # deferred: start-up time

    config = _train_config(args)
    try:  # an unusable task or setting fails before the bar
        make_env_spec(config.env, **config.env_settings)
    except Exception as exc:  # noqa: BLE001 - whatever the task's constructor raises
        settings = " ".join(f"{k}={json.dumps(v)}" for k, v in config.env_settings.items())
        why = str(exc) if isinstance(exc, (TypeError, ValueError)) else \
            f"{type(exc).__name__}: {exc}"
        raise UsageError(f"--env {config.env}" + (f" with {settings}" if settings else "")
                         + f": {why}") from None
    _writable_file(args.out, "--out")  # before training, not at the first save
    bar = None if args.no_progress else _ProgressBar(config.steps,
                                                     f"{config.method} on {config.env}")
    state = {"saved": time.monotonic()}

    def save(res, ev=None) -> None:
        save_policy(args.out, policy_document(
            res.policy(), config.env, config.env_settings, config.method,
            config.hyper_parameters(), config.seed,
            extra={"train_seconds": res.seconds,
                   "train_steps_per_second": res.steady_steps_per_second or res.steps_per_second,
                   "train_steps_per_second_with_compiling": res.steps_per_second,
                   "first_chunk_seconds": res.first_chunk[1] if res.first_chunk else None,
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
        recent = res.episode_returns[-100:]
        bar.advance(done, tree=res.tree_size,
                    ret=f"{recent.mean():.1f}" if recent.size else "n/a")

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
            f"{res.seconds:.1f} s ({_rate_text(res)}), tree size {res.tree_size}")
    if ev:
        line += f", avg reward {ev.mean_return:.3f} over {ev.n_episodes} evaluation episodes"
    print(line)
    print(f"policy written to {args.out}")
    return EXIT_OK


def _rate_text(res) -> str:
    """The training rate without compiling (measured after the first chunk, as the progress bar
    does) beside the whole run's, which includes compiling or loading the numba kernels."""
    steady = res.steady_steps_per_second
    if steady is None:
        return f"{res.steps_per_second:,.0f} steps/s, compiling the kernels included"
    return (f"{steady:,.0f} steps/s after the first {res.first_chunk[0]:,}-step chunk, which "
            f"took {res.first_chunk[1]:.1f} s with compiling; {res.steps_per_second:,.0f} "
            f"steps/s overall")


class _ProgressBar:
    """tqdm bar whose rate and ETA are measured from the second chunk on.

    The first chunk includes compiling the numba kernels (seconds, against milliseconds for a
    chunk), which tqdm's own rate (an average of updates) keeps for most of a short run. So the
    bar shows its own figures: steps per second since the first chunk ended, and the time left
    at that rate; before that, "compiling".
    """

    FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} [{elapsed}{postfix}]"

    def __init__(self, total: int, desc: str):
        from tqdm import tqdm

        self.total = int(total)
        self.bar = tqdm(total=self.total, unit="step", unit_scale=True, dynamic_ncols=True,
                        desc=desc, file=sys.stderr, bar_format=self.FORMAT, mininterval=0.2)
        self.mark: tuple[int, float] | None = None  # (steps, time) when the first chunk ended

    def advance(self, done: int, tree: int, ret: str) -> None:
        now = time.monotonic()
        if self.mark is None:
            self.mark = (done, now)
            rate = None
        else:
            dt = now - self.mark[1]
            rate = (done - self.mark[0]) / dt if dt > 0 else None
        if rate:
            left = (self.total - done) / rate
            timing = f"ETA {self.bar.format_interval(left)}, {rate:,.0f} steps/s, "
        else:
            timing = "compiling, " if done < self.total else ""
        self.bar.set_postfix_str(f"{timing}tree={tree}, return={ret}", refresh=False)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        self.bar.close()


def cmd_evaluate(args) -> int:
    # deferred: start-up time
    from .training.policy_file import evaluate_policy, load_policy, spec_of

    _policy_input(args.policy)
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
    tmp = f"{path}.tmp{os.getpid()}"  # renamed into place only once dot has succeeded
    try:
        proc = subprocess.run([exe, f"-T{fmt}", "-o", tmp], input=dot_text.encode(),
                              capture_output=True, timeout=120, check=False)
        if proc.returncode != 0:
            raise RuntimeError(f"dot failed: {proc.stderr.decode(errors='replace').strip()}")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def cmd_export_tree(args) -> int:
    from taig_core import atomic_write_text  # deferred: start-up time

    from .training.policy_file import load_policy, spec_of  # deferred: start-up time

    # deferred: start-up time
    from .tree_export import FORMATS, leaf_notes, leaf_visits, tree_json, tree_to_python

    fmt = args.format or os.path.splitext(args.out)[1].lower().lstrip(".")
    if fmt not in FORMATS:
        raise ValueError(f"cannot tell the format from {args.out!r}: give --format "
                         f"{'|'.join(FORMATS)} or an output file ending in one of them")
    _policy_input(args.policy)
    _writable_file(args.out, "--out")
    policy, doc = load_policy(args.policy)
    tree = policy.tree.simplified() if args.simplify else policy.tree
    visits = None
    if args.visit_steps and fmt in ("svg", "png", "dot", "json"):
        visits = leaf_visits(type(policy)(tree, policy.expander), spec_of(doc).make_gym(),
                             steps=args.visit_steps)
    name = f"{doc['method']}_{doc['env']}"
    header = (f"{doc['method']} tree policy for {doc['env']} ({tree.n_nodes} nodes), exported "
              f"by taig-learn export-tree from {os.path.basename(args.policy)}.")
    if fmt == "txt":
        text = tree.to_text()
    elif fmt == "py":
        text = tree_to_python(tree, policy.expander, header=header)
    elif fmt == "json":
        text = json.dumps(tree_json(tree, visits, {"env": doc["env"], "method": doc["method"],
                                                   "simplified": bool(args.simplify),
                                                   "fcfs": policy.to_dict()["fcfs"]}),
                          indent=1) + "\n"
    else:
        text = tree.to_dot(name, leaf_notes(tree, visits))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    if fmt in ("svg", "png"):
        _render_dot(text, args.out, fmt)
    else:
        atomic_write_text(args.out, text)
    if not args.simplify:
        merged = ", as learned"
    elif tree.n_nodes < policy.n_nodes:
        merged = f", simplified from {policy.n_nodes}: redundant splits removed"
    else:
        merged = ", no redundant split to remove"
    print(f"tree ({tree.n_nodes} nodes{merged}) written to {args.out}")
    return EXIT_OK


def cmd_export_taig(args) -> int:
    from taig_core import graph_to_listing, render_graph, save_graph  # deferred: start-up time

    # deferred: start-up time
    from .taig_export import (
        learn_staged_taig,
        library_for,
        observed_states,
        readable_tree,
        taig_size,
        tree_to_graph,
    )
    from .training.policy_file import TreePolicy, load_policy, spec_of  # deferred: start-up time

    args.name = _safe_name(args.name)
    _policy_input(args.policy)
    _writable_dir(args.out_dir, "--out-dir")
    policy, doc = load_policy(args.policy)
    spec = spec_of(doc)
    env = spec.make_gym()
    library = library_for(policy, spec.action_names, args.condition_style)
    states = None
    if args.round:
        states = observed_states(policy, env, args.validation_episodes, seed=args.seed,
                                 max_steps=args.max_steps)
    readable = TreePolicy(readable_tree(policy.tree, states, args.simplify), policy.expander)
    taig = learn_staged_taig(readable, env, library.action_pids, episodes=args.episodes,
                             seed=args.seed, name=args.name,
                             condition_style=args.condition_style, max_steps=args.max_steps,
                             simplify=args.simplify, validation_states=states,
                             max_stages=args.max_stages)
    if taig is None:
        if args.require_stages:
            print("no two-stage feature found: the policy cannot be split into WHILE loops",
                  file=sys.stderr)
            return EXIT_ERROR
        graph = tree_to_graph(readable.tree, library.action_pids, args.name, args.condition_style)
        summary = {"transformed": False, "size": taig_size(graph)}
        print("no two-stage feature found; writing the single-loop TAIG (WHILE NOT done)")
    else:
        graph = taig.graph
        f = taig.feature
        summary = {"transformed": True, "stages": taig.stages, "dimension": f.dimension,
                   "comp": f.comp, "u": f.u, "size": taig.size,
                   "stage_features": [{"dimension": g.dimension,
                                       "name": policy.tree.feature_name(g.dimension),
                                       "comp": g.comp, "u": g.u, "initial": g.initial,
                                       "final": g.final} for g in taig.features],
                   **{f"stage{i + 1}_tree_size": t.n_nodes
                      for i, t in enumerate(taig.stage_trees)}}
        for i, g in enumerate(taig.features):
            print(f"stage feature {i + 1}: dimension {g.dimension} "
                  f"({policy.tree.feature_name(g.dimension)}), {g.initial:g} -> {g.final:g}, "
                  f"u_D = {g.u:g}")
        print(f"{taig.stages} stages, {taig.stages} WHILE loops; TAIG size {taig.size}")
    summary.update(tree_nodes=policy.n_nodes, readable_tree_nodes=readable.n_nodes,
                   simplified=bool(args.simplify), rounded=bool(args.round),
                   validation_states=0 if states is None else int(states.shape[0]),
                   condition_style=args.condition_style)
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
        json.dump({"policy": os.path.relpath(os.path.abspath(args.policy),
                                             os.path.abspath(args.out_dir)), **summary},
                  fh, indent=1)
    # deferred: start-up time
    from .taig_run import LIBRARY_SPEC, MEMORY_SPEC, RUN_ENV, write_run_file

    run_file = write_run_file(os.path.join(args.out_dir, f"{args.name}.run.json"), args.policy,
                              args.condition_style, args.max_steps, seed=args.seed)
    written.append(run_file)
    print("written: " + ", ".join(written))
    print("run it (one episode; TAIG_LEARN_SEED / TAIG_LEARN_EPSILON change seed and ε):")
    print(f"  {RUN_ENV}={shlex.quote(run_file)} " + shlex.join(
        ["taig", "run", yaml_path, "--library", LIBRARY_SPEC, "--memory", MEMORY_SPEC]))
    return EXIT_OK


def cmd_reproduce_interpretable(args) -> int:
    """CQI against VIPER on gymnasium tasks at matched leaf budgets."""
    from .experiments.interpretable import reproduce_interpretable  # deferred: start-up time

    unused = [flag for flag, value in (("--full", args.full), ("--labels", args.labels),
                                       ("--config", args.config), ("--address", args.address))
              if value]
    if unused or args.backend != "serial":
        raise ValueError(f"reproduce interpretable runs serially and takes --envs, --trials, "
                         f"--scale, --out-dir, --quiet; not {', '.join(unused) or '--backend'}")
    kwargs = {"out_dir": args.out_dir or os.path.join("results", "interpretable"),
              "seeds": args.trials or 5, "progress": not args.quiet}
    _writable_dir(kwargs["out_dir"], "--out-dir")
    if args.envs:
        kwargs["envs"] = args.envs
    if args.scale is not None:
        kwargs["scale"] = args.scale
    summary = reproduce_interpretable(**kwargs)
    print(summary["text"], end="")
    print("written: " + ", ".join(summary["paths"]))
    return EXIT_OK


def cmd_reproduce(args) -> int:
    if args.table == "interpretable":
        return cmd_reproduce_interpretable(args)
    # deferred: start-up time
    from .experiments.reproduce import reproduce_table_7_1, reproduce_table_8_1

    out_dir = args.out_dir or os.path.join("results", args.table.replace("-", "_").replace(".", "_")
                                           + ("_full" if args.full else "_reduced"))
    _writable_dir(out_dir, "--out-dir")
    kwargs = {"full": args.full, "out_dir": out_dir, "trials": args.trials,
              "backend": args.backend, "address": args.address, "progress": not args.quiet}
    if args.scale is not None:
        kwargs["scale"] = args.scale
    if args.variants and args.table != "size-control":
        raise ValueError("--variants applies to size-control only")
    if args.rerender:
        from .experiments.reproduce import rerender  # deferred: start-up time

        if not args.out_dir:
            raise ValueError("--rerender needs --out-dir (the directory of a finished run)")
        summary = rerender(args.table, args.out_dir)
    elif args.table == "size-control":
        if args.envs or args.config:
            raise ValueError("size-control runs Robot Navigation B's Table D.3 entries; --envs "
                             "and --config do not apply")
        from .experiments.reproduce import reproduce_size_control  # deferred: start-up time

        if args.labels:
            kwargs["labels"] = args.labels
        if args.variants:
            kwargs["variants"] = tuple(_size_variant(v) for v in args.variants)
        for key in ("backend", "address"):
            kwargs.pop(key)
        summary = reproduce_size_control(**kwargs)
    elif args.table == "table-7.1":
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


def _size_variant(text: str) -> dict:
    """``none``, ``max_leaves=N``, ``size_penalty=λ`` or both joined by a comma (a
    size-control variant of ``reproduce size-control``)."""
    if text == "none":
        return {}
    kinds = {"max_leaves": int, "size_penalty": float}
    out = {}
    for item in text.split(","):
        key, _, value = item.partition("=")
        if key not in kinds or not value:
            raise ValueError(f"a size-control variant is 'none', 'max_leaves=N', "
                             f"'size_penalty=LAMBDA' or both joined by ',', got {text!r}")
        try:
            out[key] = kinds[key](value)
        except ValueError:
            raise ValueError(f"{key} needs {'an integer' if kinds[key] is int else 'a number'}"
                             f", got {value!r}") from None
    return out


def cmd_sweep(args) -> int:
    from .experiments.sweep import grid_names, load_grids, run_sweep  # deferred: start-up time

    if args.list_grids:
        print("appendix-d: Tables D.1 / D.2 (the built-in environments; their default)")
        for name, g in load_grids(args.grids_file).items():
            values = ", ".join(f"{k} {v}" for k, v in g["values"].items())
            print(f"{name}: {g['description']} [{', '.join(g['methods'])}]: {values}")
        return EXIT_OK
    if not args.env or not args.method:
        raise UsageError("--env and --method are required (or --list-grids)")
    if args.grid is not None and args.grid not in grid_names(args.grids_file):
        raise UsageError(f"--grid: unknown grid {args.grid!r}; known: "
                         f"{', '.join(grid_names(args.grids_file))}")
    backend = args.backend or ("ray" if args.address else "serial")
    if args.address and backend != "ray":
        raise UsageError("--address names a Ray cluster: it needs --backend ray (the default "
                         "when --address is given)")
    fixed = {}
    for item in args.fix or []:
        if "=" not in item:
            raise UsageError(f"--fix expects NAME=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        try:
            fixed[k] = json.loads(v)
        except json.JSONDecodeError:
            raise UsageError(f"--fix {k}: {v!r} is not a JSON value") from None
    _writable_dir(args.out_dir, "--out-dir")
    out = run_sweep(args.env, args.method, args.out_dir, seeds=range(args.seeds),
                    scale=args.scale, backend=backend, address=args.address,
                    eval_steps=args.eval_steps, limit=args.limit, fixed=fixed or None,
                    grid_name=args.grid, grids_file=args.grids_file, steps=args.steps,
                    on_result=None if args.quiet else
                    lambda r: print(f"  seed {r['seed']}: size {r['tree_size']}, reward "
                                    f"{r['avg_reward']:.2f}", file=sys.stderr))
    shown = [k for k in ("alpha", "split_threshold_max", "n_splits", "history_min")
             if out["grid"] == "appendix-d"] or out["grid_keys"]
    print(f"grid {out['grid']}: {len(out['summaries'])} points x {args.seeds} seed(s), "
          f"{backend} backend")
    for key in ("R", "S"):
        b = out["best"][key]
        hp = {k: b[k] for k in shown if k in b}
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
    t.add_argument("--num-envs", type=NUM_ENVS,
                   help="gymnasium tasks: copies stepped together by gymnasium.vector (default 8, "
                        f"at most {MAX_NUM_ENVS})")
    t.add_argument("--warmup-steps", type=WARMUP,
                   help="gymnasium tasks: random steps whose observed range bounds the unbounded "
                        f"observation dimensions (default 10000, at most {MAX_WARMUP_STEPS:,})")
    t.add_argument("--method", choices=("pcqi", "cqi", "cqi2", "pyeatt", "viper"),
                   help="learner (default cqi); pyeatt is the Pyeatt Method baseline; viper "
                        "distils a DQN oracle into a scikit-learn tree (gymnasium tasks)")
    t.add_argument("--oracle", metavar="FILE",
                   help="viper: the DQN oracle's JSON file (read if it exists, else trained and "
                        "written there; e.g. results/interpretable/oracles/CartPole-v1.json)")
    t.add_argument("--viper-iterations", type=_number(int, 1, most=1000),
                   help="viper: DAgger iterations (default 8)")
    t.add_argument("--steps", type=POSITIVE_INT,
                   help="training steps (default: the thesis's for the environment; at most "
                        f"{MAX_STEPS:,})")
    t.add_argument("--seed", type=SEED, help="seed of the environment and the agent (default 0)")
    t.add_argument("--alpha", type=RATE, help="learning rate α in (0, 1]; unset hyper-parameters "
                   "of a built-in environment come from Table D.3's (R) entry of the method")
    t.add_argument("--gamma", type=PROBABILITY, help="discount factor γ in [0, 1]")
    t.add_argument("--split-threshold-max", "--H-S", dest="split_threshold_max", type=POSITIVE,
                   help="H_S: the split threshold at the start (CQI family), > 0")
    t.add_argument("--n-splits", "--n-S", dest="n_splits", type=N_SPLITS,
                   help="n_S: n_S - 1 candidate splits per dimension (pCQI: 2; CQI: >= 3)")
    t.add_argument("--visit-decay", type=DECAY, help="decay of the leaves' visit counts, in (0, 1)")
    t.add_argument("--split-threshold-decay", type=RATE,
                   help="H_S's decay per step, in (0, 1]")
    t.add_argument("--history-min", type=POSITIVE_INT,
                   help="Pyeatt Method: entries a leaf's history list holds before its split "
                        "test (>= 4)")
    t.add_argument("--significance", type=DECAY,
                   help="Pyeatt Method: the split test's significance level, in (0, 1)")
    t.add_argument("--eps-min", type=PROBABILITY, help="exploration ε after its decay")
    t.add_argument("--eps-decay-steps", type=POSITIVE_INT,
                   help="steps over which ε falls linearly from 1 to --eps-min")
    t.add_argument("--max-episode-steps", type=COUNT, help="0: the environment's own limit")
    t.add_argument("--max-leaves", type=LEAF_BUDGET,
                   help=f"CQI family: stop splitting at this many leaves (0: no budget; at "
                        f"most {MAX_LEAVES:,})")
    t.add_argument("--size-penalty", type=NON_NEGATIVE,
                   help="CQI family: λ of the size-regularised split value (thesis §9.2): a "
                        "split must be worth 2λ more than the threshold")
    t.add_argument("--data-thresholds", type=COUNT, metavar="B",
                   help="CQI family, gymnasium tasks: once a leaf has seen B states, add the "
                        "quantiles of their values to its box-fraction candidates (0: off)")
    t.add_argument("--undo-below", type=NON_NEGATIVE, metavar="VALUE",
                   help="CQI family, gymnasium tasks: merge back a split whose current value "
                        "fell to at most VALUE (0: off)")
    t.add_argument("--env-setting", action="append", metavar="KEY=VALUE",
                   help="environment setting (JSON value), repeatable")
    t.add_argument("--eval-steps", type=COUNT, default=50_000,
                   help="evaluation steps after training (0 to skip)")
    t.add_argument("--out", default="policy.json", help="policy file to write (default policy.json)")
    t.add_argument("--checkpoint-seconds", type=NON_NEGATIVE, default=60.0,
                   help="write the policy learned so far to --out this often (0: only at the "
                        "end); Ctrl-C also writes it")
    t.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    t.set_defaults(fn=cmd_train)

    e = sub.add_parser("evaluate", help="evaluate a saved policy")
    e.add_argument("policy", help="policy file written by train")
    e.add_argument("--steps", type=POSITIVE_INT, default=50_000,
                   help="environment steps to run (default 50000); the mean is over the episodes")
    e.add_argument("--epsilon", type=PROBABILITY, default=0.05,
                   help="ε of the ε-greedy evaluation (default 0.05, the thesis's; 0: greedy)")
    e.add_argument("--seed", type=SEED, default=1_000_003, help="seed of the first episode")
    e.add_argument("--max-episode-steps", type=COUNT, default=0,
                   help="0: the environment's own limit")
    e.add_argument("--json", action="store_true", help="print one JSON object")
    e.set_defaults(fn=cmd_evaluate)

    x = sub.add_parser("export-tree", help="write a policy's tree as a picture (SVG, PNG, DOT), "
                       "importable Python, JSON or text")
    x.add_argument("policy")
    x.add_argument("-o", "--out", required=True, help="output file")
    x.add_argument("--format", choices=("svg", "png", "dot", "py", "json", "txt"),
                   help="default: from the output file's extension")
    x.add_argument("--simplify", action=argparse.BooleanOptionalAction, default=True,
                   help="remove redundant splits (same-action sibling leaves, same-feature "
                        "chains that keep one action): the same policy with fewer nodes (default; --no-simplify writes the tree as learned)")
    x.add_argument("--visit-steps", type=COUNT, default=10_000,
                   help="steps run to measure each leaf's visit share for the picture and JSON "
                        "(0: Q-gaps only)")
    x.set_defaults(fn=cmd_export_tree)

    g = sub.add_parser("export-taig", help="transform a policy into a TAIG (chapter 8)")
    g.add_argument("policy")
    g.add_argument("--out-dir", required=True)
    g.add_argument("--name", default="learned_taig")
    g.add_argument("--episodes", type=POSITIVE_INT, default=100,
                   help="runs observed by FindSubtaskFeature")
    g.add_argument("--max-steps", type=POSITIVE_INT, default=500)
    g.add_argument("--seed", type=SEED, default=0)
    g.add_argument("--condition-style", choices=("named", "dimension", "per_dimension"),
                   default="named",
                   help="named (default): one condition per feature, named after it "
                        "(pole_angle_less_than [u]); dimension: the thesis's "
                        "dimension_less_than [d, u]; per_dimension: s<d>_less_than [u]")
    g.add_argument("--simplify", action=argparse.BooleanOptionalAction, default=True,
                   help="merge redundant IFs (as export-tree does) in the tree and in each "
                        "stage's tree (default; --no-simplify: as learned)")
    g.add_argument("--round", action=argparse.BooleanOptionalAction, default=True,
                   help="round thresholds to the fewest significant digits that keep every "
                        "action the same on the validation episodes (default; --no-round: "
                        "full precision)")
    g.add_argument("--validation-episodes", type=POSITIVE_INT, default=50,
                   help="greedy and ε-greedy episodes (each) whose observations the rounded "
                        "thresholds are checked on (seeds --seed, --seed + 1, ...)")
    g.add_argument("--max-stages", type=_number(int, 2, most=100),
                   help="at most this many stages (default: as many as the stage features "
                        "found; 2: the thesis's two loops)")
    g.add_argument("--require-stages", action="store_true",
                   help="fail instead of writing a single-loop TAIG when no stage feature is found")
    g.add_argument("--svg", action="store_true", help="also render the graph (needs dot)")
    g.set_defaults(fn=cmd_export_taig)

    r = sub.add_parser("reproduce", help="reproduce Table 7.1 or Table 8.1, the size-control "
                       "measurements, or compare CQI with VIPER (interpretable)")
    r.add_argument("table", choices=("table-7.1", "table-8.1", "size-control", "interpretable"))
    r.add_argument("--full", action="store_true", help="the thesis's scale (steps, 10 trials)")
    r.add_argument("--scale", type=SCALE, help="override the step scale (default 0.1, full 1.0)")
    r.add_argument("--trials", type=POSITIVE_INT)
    r.add_argument("--envs", nargs="+",
                   help="environments to run: Table 7.1's (table-7.1), or gymnasium tasks "
                        "(interpretable: CartPole-v1 MountainCar-v0 Acrobot-v1 by default, "
                        "LunarLander-v3 when named)")
    r.add_argument("--labels", nargs="+", metavar="LABEL",
                   help="Table 7.1 entries to run, e.g. 'CQI2 (R)' (default: all)")
    r.add_argument("--variants", nargs="+", metavar="VARIANT",
                   help="size-control variants: none, max_leaves=N, size_penalty=LAMBDA "
                        "(default: a leaf-budget and a penalty series)")
    r.add_argument("--config", metavar="FILE",
                   help="Table 7.1 hyper-parameters: a Table-D.3-style YAML file, or the name of "
                        "one in config/learning (default: table_d3 with --full, else "
                        "reduced_scale)")
    r.add_argument("--out-dir")
    r.add_argument("--backend", choices=("serial", "ray"), default="serial")
    r.add_argument("--address", help="Ray cluster address (with --backend ray)")
    r.add_argument("--quiet", action="store_true")
    r.add_argument("--rerender", action="store_true",
                   help="rewrite --out-dir's table (thesis figures, claimed orderings) and "
                        "figures from its JSON files, without training")
    r.set_defaults(fn=cmd_reproduce)

    s = sub.add_parser("sweep", help="grid search over hyper-parameters: Appendix D's grids or "
                       "named ones, on any environment; serial, or on Ray (--address: a cluster)")
    s.add_argument("--env", help="a built-in environment (rn-a, rn-b, vi), any registered "
                   "gymnasium id such as CartPole-v1, or module:Class")
    s.add_argument("--method", choices=("pcqi", "cqi", "cqi2", "pyeatt"))
    s.add_argument("--grid", help="appendix-d (Tables D.1 / D.2, the built-in environments' "
                   "default) or a grid of --grids-file (a gymnasium task's default: the first "
                   "one for the method); --list-grids shows them")
    s.add_argument("--grids-file", help="YAML file of named grids (default "
                   "config/learning/sweep_grids.yaml)")
    s.add_argument("--list-grids", action="store_true", help="print the grids and exit")
    s.add_argument("--backend", choices=("serial", "ray"),
                   help="serial (default: trials one after another in this process) or ray "
                        "(a local Ray cluster, or the one at --address)")
    s.add_argument("--address", help="Ray cluster address (e.g. ray://head:10001 or auto), for "
                   "more than one machine; implies --backend ray")
    s.add_argument("--seeds", type=POSITIVE_INT, default=2, help="trials per grid point")
    s.add_argument("--scale", type=SCALE, help="built-in environments: step scale relative to "
                   "the thesis (default 0.1)")
    s.add_argument("--steps", type=POSITIVE_INT, help="training steps per trial (gymnasium "
                   "tasks: default 200000)")
    s.add_argument("--eval-steps", type=POSITIVE_INT, default=10_000)
    s.add_argument("--limit", type=POSITIVE_INT, help="only the first N grid points")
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
    except UsageError as exc:
        print(f"taig-learn {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"taig-learn {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
