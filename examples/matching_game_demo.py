"""The thesis's headline demonstration (§4.1): one graph file, two very different robots.

Starts, through the project's process supervisor, the Pepper-like and Baxter-like simulators,
a simulated human partner for each, one primitive-library server per robot and the executor;
plays a full matching game with the Pepper-like robot; switches the executor's ``library``
parameter to the Baxter-like robot's server; plays again from the very same graph file
(whose SHA-256 is printed before and after); prints a summary table; writes pictures to
``out/``. Exits 0 only when both games finished.

    .venv/bin/python examples/matching_game_demo.py [--seed 3] [--pairs 6] [--out out]
"""
from __future__ import annotations

import argparse
import hashlib
import os
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GRAPH_FILE = ROOT / "config" / "graphs" / "matching_game.yaml"


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3, help="deals and coin tosses (default 3)")
    parser.add_argument("--pairs", type=int, default=0, help="card pairs (0: config, 6)")
    parser.add_argument("--out", default=str(ROOT / "out"), help="pictures and logs")
    parser.add_argument("--game-timeout", type=float, default=120.0,
                        help="seconds one game may take")
    parser.add_argument("--renderer", default="auto", choices=("auto", "egl", "tiny"))
    args = parser.parse_args(argv)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.pop("ROS_LOCALHOST_ONLY", None)
    sys.path.insert(0, str(ROOT))

    from sim_robots.baxter import BaxterGameLibrary
    from sim_robots.game_library import shared_primitives
    from sim_robots.game_runner import GameObserver, executor_spec, game_node_specs
    from sim_robots.matching_game_graph import reuse_count
    from sim_robots.pepper import PepperGameLibrary
    from taig_core import load_graph, render_graph
    from taig_ros.supervisor import Supervisor, SupervisorError

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    digest_before = sha256(GRAPH_FILE)
    graph = load_graph(GRAPH_FILE)
    reused, total_nodes = reuse_count(graph)
    print(f"graph file  {GRAPH_FILE.relative_to(ROOT)}  sha256 {digest_before}")
    print(f"            {total_nodes} nodes, {reused} use a primitive appearing more than once; "
          f"halt condition {graph.halt_condition.pid}")
    pictures = []
    for suffix in (".svg", ".png"):
        try:
            pictures.append(render_graph(graph, out / f"matching_game{suffix}",
                                         PepperGameLibrary()))
        except Exception as exc:  # noqa: BLE001 - a missing 'dot' only costs the picture
            print(f"note: graph not rendered to {suffix}: {exc}")
    shared, specific = shared_primitives(PepperGameLibrary(), BaxterGameLibrary())
    figure_shared = [p for p in shared if p != "is_game_abandoned"]

    results: dict[str, dict] = {}
    specs = [*game_node_specs("pepper", seed=args.seed, n_pairs=args.pairs, out_dir=str(out),
                              renderer=args.renderer),
             *game_node_specs("baxter", seed=args.seed, n_pairs=args.pairs, out_dir=str(out),
                              renderer=args.renderer),
             executor_spec("/pepper", str(GRAPH_FILE.parent))]
    print("\nequivalent commands on a ROS 2 Jazzy install:")
    for spec in specs:
        print("  " + spec.ros2_run_line())
    print()
    try:
        with Supervisor(out / "logs") as supervisor:
            for spec in specs:
                took = supervisor.wait_ready(supervisor.start(spec, wait=False))
                print(f"up  {spec.name:<14} {took:5.1f} s   log {out / 'logs' / (spec.name + '.log')}",
                      flush=True)
            observer = GameObserver()
            try:
                for robot in ("pepper", "baxter"):
                    target = "/" + robot
                    if robot != "pepper":
                        observer.set_library(target)
                        print(f"\nexecutor library parameter switched to {target}")
                        # Pepper's table is packed up: its simulator would otherwise keep
                        # rendering for Pepper's memory on a 2-core machine.
                        for name in ("pepper_server", "pepper_human", "pepper_sim"):
                            supervisor.stop(name, forget=True)
                    observer.wait_status(lambda s, t=target: s.robot == t and s.state == "idle",
                                         60.0)
                    print(f"playing matching_game on the {robot}-like robot ...", flush=True)
                    t0 = time.monotonic()
                    snapshot_done = False
                    box: dict = {}

                    def run(robot=robot, box=box):
                        try:
                            box["status"] = observer.run_graph("matching_game", args.game_timeout)
                        except Exception as exc:  # noqa: BLE001
                            box["error"] = exc

                    worker = threading.Thread(target=run, daemon=True)
                    worker.start()
                    while worker.is_alive():
                        supervisor.check()
                        if not snapshot_done and observer.scores[robot].first_two_up:
                            pictures += observer.snapshot(robot)
                            snapshot_done = True
                        worker.join(0.2)
                    if "error" in box:
                        raise box["error"]
                    status = box["status"]
                    if not snapshot_done:
                        pictures += observer.snapshot(robot)
                    score = observer.scores[robot]
                    if status.last_outcome == "completed":
                        observer.wait_game_over(robot)
                    results[robot] = {"outcome": status.last_outcome, "error": status.last_error,
                                      "wall": time.monotonic() - t0, "final": score.final,
                                      "accuracy": score.accuracy, "readings": score.readings}
                    print(f"  {robot}: {status.last_outcome} in {results[robot]['wall']:.1f} s"
                          + (f" ({status.last_error})" if status.last_error else ""))
            finally:
                observer.close()
    except (SupervisorError, TimeoutError, RuntimeError) as exc:
        print(f"\nerror: {exc}", file=sys.stderr)
    except KeyboardInterrupt:
        print("\ninterrupted", file=sys.stderr)
        return 130

    digest_after = sha256(GRAPH_FILE)
    print(f"\ngraph file sha256 before {digest_before}")
    print(f"graph file sha256 after  {digest_after}  "
          f"({'unchanged' if digest_after == digest_before else 'CHANGED'})")
    print()
    header = (f"{'robot':<8} {'outcome':<10} {'turns':>5} {'robot pairs':>11} "
              f"{'human pairs':>11} {'winner':<7} {'recognition':>11} {'wall s':>7}")
    print(header)
    print("-" * len(header))
    finished = 0
    for robot in ("pepper", "baxter"):
        res = results.get(robot)
        if res is None:
            print(f"{robot:<8} {'not run':<10}")
            continue
        final = res["final"]
        pairs = final.get("pairs", {})
        acc = res["accuracy"]
        acc_text = f"{100 * acc:.2f}%" if acc is not None else "n/a"
        done = res["outcome"] == "completed" and final.get("over")
        finished += bool(done)
        print(f"{robot:<8} {res['outcome'] or '?':<10} {final.get('turns', 0):>5} "
              f"{pairs.get('robot', 0):>11} {pairs.get('human', 0):>11} "
              f"{str(final.get('winner')):<7} {acc_text:>11} {res['wall']:>7.1f}")
    print(f"\nshared primitives: {len(figure_shared)} of {len(figure_shared) + len(specific)} "
          f"of Figure 4.1a ({len(shared)} of {len(shared) + len(specific)} with the halt "
          f"condition); robot-specific: {', '.join(specific)}")
    print(f"pictures: {', '.join(str(p) for p in pictures)}")
    print(f"total wall time {time.monotonic() - started:.1f} s")
    ok = finished == 2 and digest_after == digest_before
    print("both games finished" if ok else "FAILED: not every game finished")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
