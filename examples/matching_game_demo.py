"""The thesis's headline demonstration (§4.1): one graph file, three very different robots.

Starts, through the project's process supervisor, the simulator of every registered robot (the
Pepper-like, Baxter-like and TIAGo-like robots of :mod:`sim_robots.robots.profiles`), a simulated
human partner for each, one primitive-library server per robot and the executor; plays a full
matching game on the first robot; switches the executor's ``library`` parameter to the next
robot's server and plays again from the very same graph file (whose SHA-256 is printed before
and after), and so on; prints a summary table and the primitive reuse across the robots; writes
pictures to ``out/``. Exits 0 only when every game finished.

    .venv/bin/python examples/matching_game_demo.py [--seed 3] [--pairs 6] [--out out]
"""
from __future__ import annotations

import argparse
import hashlib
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
    parser.add_argument("--inspector-port", type=int, default=8080,
                        help="port of the inspector page (0: any free port)")
    parser.add_argument("--keep-inspector", action="store_true",
                        help="keep the inspector (and the nodes) up after the games, until Ctrl-C")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from taig_ros.runtime import choose_domain, configure_environment

    configure_environment()
    domain = choose_domain()

    from sim_robots.robots.profiles import profile, robot_names
    from sim_robots.tasks.matching_game.graph import reuse_count
    from sim_robots.tasks.matching_game.library import shared_primitives
    from sim_robots.tasks.matching_game.runner import GameObserver, executor_spec, game_node_specs
    from sim_robots.world.config import RobotConfig
    from taig_core import Outcome, load_graph, render_graph
    from taig_ros.tools.inspector.demo import inspector_spec, inspector_url, keep_up
    from taig_ros.tools.supervisor import Supervisor, SupervisorError

    robots = robot_names()
    libraries = {robot: profile(robot).make_library() for robot in robots}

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
                                         libraries[robots[0]]))
        except Exception as exc:  # noqa: BLE001 - a missing 'dot' only costs the picture
            print(f"note: graph not rendered to {suffix}: {exc}")
    shared, specific = shared_primitives(*libraries.values())
    figure_shared = [p for p in shared if p != "is_game_abandoned"]

    results: dict[str, dict] = {}
    specs = [spec for robot in robots
             for spec in game_node_specs(robot, seed=args.seed, n_pairs=args.pairs,
                                         out_dir=str(out), renderer=args.renderer)]
    specs.append(executor_spec("/" + robots[0], str(GRAPH_FILE.parent)))
    specs.append(inspector_spec("/", GRAPH_FILE.parent, out, args.inspector_port))  # MCAP per game
    print(f"\nequivalent commands on a ROS 2 Jazzy install (ROS_DOMAIN_ID={domain}):")
    for spec in specs:
        print("  " + spec.ros2_run_line())
    print()
    try:
        with Supervisor(out / "logs") as supervisor:
            for spec in specs:
                took = supervisor.wait_ready(supervisor.start(spec, wait=False))
                print(f"up  {spec.name:<14} {took:5.1f} s   log {out / 'logs' / (spec.name + '.log')}",
                      flush=True)
            url = inspector_url(supervisor.processes["inspector"])
            print(f"\ninspector: open {url} to watch the games (every run is recorded to "
                  f"{out}/<run_id>.mcap)", flush=True)
            observer = GameObserver()
            try:
                for previous, robot in zip((None, *robots), robots):
                    target = "/" + robot
                    if previous is not None:
                        observer.set_library(target)
                        print(f"\nexecutor library parameter switched to {target}")
                        # The previous table is packed up: its simulator would otherwise keep
                        # rendering for that robot's memory on a 2-core machine.
                        for name in ("server", "human", "sim"):
                            supervisor.stop(f"{previous}_{name}", forget=True)
                    observer.wait_status(lambda s, t=target: s.robot == t and s.state == "idle",
                                         60.0)
                    print(f"playing matching_game on the {profile(robot).title} robot ...",
                          flush=True)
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
                    if status.last_outcome == Outcome.COMPLETED:
                        observer.wait_game_over(robot)
                    results[robot] = {"outcome": status.last_outcome, "error": status.last_error,
                                      "wall": time.monotonic() - t0, "final": score.final,
                                      "accuracy": score.accuracy, "readings": score.readings}
                    print(f"  {robot}: {status.last_outcome} in {results[robot]['wall']:.1f} s"
                          + (f" ({status.last_error})" if status.last_error else ""))
            finally:
                observer.close()
            if args.keep_inspector:
                keep_up(supervisor, url)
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
    header = (f"{'robot':<8} {'camera':<14} {'talks on':<20} {'outcome':<10} {'turns':>5} {'robot pairs':>11} "
              f"{'human pairs':>11} {'winner':<7} {'recognition':>11} {'wall s':>7}")
    print(header)
    print("-" * len(header))
    finished = 0
    for robot in robots:
        camera = RobotConfig.load(robot).camera
        robot_profile = profile(robot)
        talks = (f"speaker {robot_profile.speaker.topic}" if robot_profile.speaker
                 else f"screen {robot_profile.screen.text_topic}")
        about = f"{robot:<8} {f'{camera.width}x{camera.height} {camera.encoding}':<14} {talks:<20}"
        res = results.get(robot)
        if res is None:
            print(f"{about} {'not run':<10}")
            continue
        final = res["final"]
        pairs = final.get("pairs", {})
        acc = res["accuracy"]
        acc_text = f"{100 * acc:.2f}%" if acc is not None else "n/a"
        done = res["outcome"] == Outcome.COMPLETED and final.get("over")
        finished += bool(done)
        print(f"{about} {res['outcome'] or '?':<10} "
              f"{final.get('turns', 0):>5} {pairs.get('robot', 0):>11} "
              f"{pairs.get('human', 0):>11} {str(final.get('winner')):<7} {acc_text:>11} "
              f"{res['wall']:>7.1f}")
    print(f"\nprimitive reuse across {len(robots)} robots: {len(figure_shared)} of "
          f"{len(figure_shared) + len(specific)} primitives of Figure 4.1a are one function for "
          f"all ({len(shared)} of {len(shared) + len(specific)} with the halt condition)")
    functions = {robot: {p.pid: p.fn for p in lib.primitives()} for robot, lib in libraries.items()}
    width = max(len(pid) for pid in functions[robots[0]]) + 2
    print(f"{'primitive':<{width}}" + "".join(f"{robot:<24}" for robot in robots).rstrip())
    for pid in [*specific, *shared]:
        names = [f"{fn.__module__.rsplit('.', 1)[-1]}.{fn.__name__}"
                 for fn in (functions[robot][pid] for robot in robots)]
        row = ("".join(f"{name:<24}" for name in names) if pid in specific
               else f"{names[0]}, on all {len(robots)}")
        print(f"{pid:<{width}}{row}".rstrip())
    print(f"pictures: {', '.join(str(p) for p in pictures)}")
    print(f"total wall time {time.monotonic() - started:.1f} s")
    ok = finished == len(robots) and digest_after == digest_before
    print(f"all {len(robots)} games finished" if ok else "FAILED: not every game finished")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
