"""Simulation throughput: real-time factor, physics steps/s and camera images/s per robot.

Two measurements in the same run, so the figures can be compared:

1. *bare*: one robot's world in this process, no ROS — stepping as fast as it goes, and
   rendering its camera as fast as it goes (every image drawn anew), with each renderer
   that loads: the peer the game figures are divided by (``images/s``, the camera's own
   path, which the simulator uses), beside the renderer's general path (``general``: with
   textures in view, so EGL draws its shadow-map pass too);
2. *in the game*: every robot's nodes (simulator, human partner, primitive server) and the
   executor under the supervisor, the whole fleet running while the matching game is played on
   each robot in turn (smaller deck). Rates come from the simulators' ``sim/status``, whose
   ``time`` is the node's own clock, over each game: the real-time factor (simulated seconds
   per second; 1.0 is real time), physics steps/s (the target is the robot's ``sim_rate_hz``),
   camera images/s published while the camera streams, and how many of them were rendered
   (a still scene reuses its last image), the camera's duty cycle (``busy``: the share of
   the time the simulator spent producing images; the rest is the camera's headroom),
   plus the largest physics lag and what the *other*
   robots' simulators rendered meanwhile (work nobody looks at), and the card recognition
   accuracy of the game (slot readings that matched the simulator's truth).

    .venv/bin/python benchmarks/sim_bench.py [--pairs 3] [--seed 5] [--robots pepper,baxter,tiago]

``--robots`` defaults to every registered robot (:func:`sim_robots.robots.profiles.robot_names`).

The figures depend on the machine and on what else runs on it: compare the ratios to the
bare renderer measured in the same run.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy  # noqa: F401 - pybullet's wheel needs numpy first

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def bare(robot: str, renderer: str, steps: int = 500,
         images: int = 15) -> tuple[float, float, float]:
    """(steps/s, images/s, images/s of the renderer's general path) of one world in this
    process, every image rendered: the robot camera's own path
    (:meth:`~sim_robots.world.world.World.render_robot_camera`, which the game uses) and
    :meth:`~sim_robots.world.world.Renderer.render` with textures in view (EGL's shadow-map pass
    included)."""
    from sim_robots.world.config import RobotConfig
    from sim_robots.world.world import World

    with World(RobotConfig.load(robot), renderer=renderer) as world:
        if world.renderer.name != renderer:
            raise RuntimeError(f"{renderer} did not load")
        t0 = time.perf_counter()
        world.step(steps)
        step_rate = steps / (time.perf_counter() - t0)
        rates = []
        camera, view = world.robot.config.camera, world.robot.camera_view()
        for draw in (lambda: world.render_robot_camera(reuse=False),
                     lambda: world.renderer.render(camera, view, world.light)):
            draw()
            t0 = time.perf_counter()
            for _ in range(images):
                draw()
            rates.append(images / (time.perf_counter() - t0))
    return step_rate, rates[0], rates[1]


def window_rates(statuses: list[dict], start: float, end: float) -> dict[str, float] | None:
    """Rates over the statuses stamped (by the node's own clock) within [start, end] of this
    process's monotonic clock; None with fewer than two."""
    inside = [s for s in statuses if start <= s["_received"] <= end]
    if len(inside) < 2:
        return None
    first, last = inside[0], inside[-1]
    span = max(1e-6, last["time"] - first["time"])
    streaming = next((s for s in inside if s["images"] > first["images"]), None)
    camera_span = last["time"] - streaming["time"] if streaming is not None else 0.0
    images = last["images"] - streaming["images"] if streaming is not None else 0
    renders = last["renders"] - streaming["renders"] if streaming is not None else 0
    busy = last["camera_busy_s"] - streaming["camera_busy_s"] if streaming is not None else 0.0
    return {"rtf": (last["sim_time"] - first["sim_time"]) / span,
            "steps": (last["sim_steps"] - first["sim_steps"]) / span,
            "images": images / camera_span if camera_span > 0 else 0.0,
            "rendered": renders / camera_span if camera_span > 0 else 0.0,
            "camera_busy": busy / camera_span if camera_span > 0 else 0.0,
            "idle_renders": (last["renders"] - first["renders"]) / span,
            "lag": max(s["lag_max_s"] for s in inside[1:]), "span": span,
            "renderer": last["renderer"]}


def in_game(robots: list[str], pairs: int, seed: int) -> dict[str, dict]:
    """Per robot: its simulator's rates during its own game, and the others' meanwhile."""
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from sim_robots.tasks.matching_game.runner import GameObserver, executor_spec, game_node_specs
    from taig_core import Outcome
    from taig_ros.tools.supervisor import Supervisor

    out = Path(tempfile.mkdtemp(prefix="sim_bench_"))
    specs = [spec for robot in robots
             for spec in game_node_specs(robot, seed=seed, n_pairs=pairs, reaction_s=0.1,
                                         out_dir=str(out))]
    specs.append(executor_spec(f"/{robots[0]}", str(ROOT / "config" / "graphs")))
    results: dict[str, dict] = {}
    with Supervisor(out / "logs") as supervisor:
        supervisor.start_all(specs)
        observer = GameObserver(tuple(robots))
        statuses: dict[str, list[dict]] = {robot: [] for robot in robots}
        lock = threading.Lock()

        def keep(robot: str, msg) -> None:
            status = json.loads(msg.data)
            status["_received"] = time.monotonic()
            with lock:
                statuses[robot].append(status)

        latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
        for robot in robots:
            observer.node.create_subscription(String, f"/{robot}/sim/status",
                                              lambda m, r=robot: keep(r, m), latched)
        try:
            for index, robot in enumerate(robots):
                if index:
                    observer.set_library(f"/{robot}")
                time.sleep(1.0)
                t0 = time.monotonic()
                status = observer.run_graph("matching_game", timeout=300.0)
                wall = time.monotonic() - t0
                time.sleep(0.6)  # the status of the game's last moments
                if status.last_outcome != Outcome.COMPLETED:
                    print(f"warning: {robot} game {status.last_outcome}: {status.last_error}")
                with lock:
                    rates = {other: window_rates(list(statuses[other]), t0, t0 + wall + 0.6)
                             for other in robots}
                results[robot] = {"wall": wall, "own": rates[robot],
                                  "accuracy": observer.scores[robot].accuracy,
                                  "others": {o: r for o, r in rates.items() if o != robot}}
        finally:
            observer.close()
    return results


def main(argv: list[str] | None = None) -> int:
    from sim_robots.robots.profiles import robot_names
    from sim_robots.world.config import RobotConfig

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=3)
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--robots", default=",".join(robot_names()),
                        help="comma-separated; every robot's nodes run, the games in this order")
    args = parser.parse_args(argv)
    robots = [r.strip() for r in args.robots.split(",") if r.strip()]
    from taig_ros.runtime import choose_domain

    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_LOCALHOST_ONLY", None)
    choose_domain()

    print(f"{'robot':<8} {'camera':<16} {'renderer':<9} {'steps/s':>8} {'images/s':>9} "
          f"{'general':>8}")
    bare_rates = {}
    for robot in robots:
        cam = RobotConfig.load(robot).camera
        for renderer in ("egl", "tiny"):
            try:
                steps, images, general = bare(robot, renderer)
            except Exception as exc:  # noqa: BLE001 - a renderer that does not load is reported
                print(f"{robot:<8} {'':<16} {renderer:<9} ({exc})")
                continue
            bare_rates[(robot, renderer)] = images
            print(f"{robot:<8} {cam.width}x{cam.height} {cam.encoding:<7} {renderer:<9} "
                  f"{steps:>8.0f} {images:>9.1f} {general:>8.1f}   bare, this process")
    print()
    print(f"{'robot':<8} {'game s':>6} {'RTF':>5} {'steps/s':>8} {'images/s':>9} "
          f"{'rendered/s':>10} {'of bare':>7} {'busy':>5} {'max lag':>8} {'recog':>6}   "
          f"others' renders/s meanwhile")
    for robot, result in in_game(robots, args.pairs, args.seed).items():
        config = RobotConfig.load(robot)
        own = result["own"]
        if own is None:
            print(f"{robot:<8} {result['wall']:>6.0f}   (too few sim/status messages)")
            continue
        peer = bare_rates.get((robot, own["renderer"]))
        ratio = f"{own['images'] / peer:>7.2f}" if peer else f"{'-':>7}"
        accuracy = "-" if result["accuracy"] is None else f"{result['accuracy']:.1%}"
        others = ", ".join(f"{o} {r['idle_renders']:.1f}" for o, r in result["others"].items()
                           if r is not None)
        print(f"{robot:<8} {result['wall']:>6.0f} {own['rtf']:>5.2f} {own['steps']:>8.1f} "
              f"{own['images']:>9.1f} {own['rendered']:>10.1f} {ratio} "
              f"{own['camera_busy']:>5.0%} "
              f"{1000 * own['lag']:>6.0f}ms {accuracy:>6}   {others}")
        print(f"{'':<8} target {config.sim_rate_hz:.0f} steps/s (RTF 1.00), camera "
              f"{config.camera.rate_hz:.0f} images/s; bare {own['renderer']} renderer "
              f"{peer or 0:.1f} images/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
