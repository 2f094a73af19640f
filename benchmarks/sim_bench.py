"""Simulation throughput: physics steps/s and camera images/s per robot.

Two measurements in the same run, so the figures can be compared:

1. *bare*: one robot's world in this process, no ROS — stepping as fast as it goes, and
   rendering its camera as fast as it goes, with each renderer that loads;
2. *in the game*: both robots' ``robot_sim`` nodes under the supervisor while the matching game
   is played on each in turn (smaller deck); rates are taken from the nodes' ``sim/status``
   over each game (a node steps in real time at its ``sim_rate_hz`` and renders at its camera
   rate while someone subscribes).

    .venv/bin/python benchmarks/sim_bench.py [--pairs 3] [--seed 5]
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


def bare(robot: str, renderer: str, steps: int = 500, images: int = 15) -> tuple[float, float]:
    """(steps/s, images/s) of one world in this process."""
    from sim_robots.config import RobotConfig
    from sim_robots.world import World

    with World(RobotConfig.load(robot), renderer=renderer) as world:
        if world.renderer.name != renderer:
            raise RuntimeError(f"{renderer} did not load")
        t0 = time.perf_counter()
        world.step(steps)
        step_rate = steps / (time.perf_counter() - t0)
        world.render_robot_camera()
        t0 = time.perf_counter()
        for _ in range(images):
            world.render_robot_camera()
        image_rate = images / (time.perf_counter() - t0)
    return step_rate, image_rate


def in_game(pairs: int, seed: int) -> dict[str, tuple[float, float, float, str]]:
    """Per robot: (steps/s, images/s, game seconds, renderer) while its game runs."""
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from sim_robots.game_runner import GameObserver, executor_spec, game_node_specs
    from taig_ros.supervisor import Supervisor

    out = Path(tempfile.mkdtemp(prefix="sim_bench_"))
    specs = [*game_node_specs("pepper", seed=seed, n_pairs=pairs, reaction_s=0.1,
                              out_dir=str(out)),
             *game_node_specs("baxter", seed=seed, n_pairs=pairs, reaction_s=0.1,
                              out_dir=str(out)),
             executor_spec("/pepper", str(ROOT / "config" / "graphs"))]
    results = {}
    with Supervisor(out / "logs") as supervisor:
        supervisor.start_all(specs)
        observer = GameObserver()
        latest: dict[str, dict] = {}
        lock = threading.Lock()

        def keep(robot, msg):
            with lock:
                latest[robot] = json.loads(msg.data)

        latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
        for robot in ("pepper", "baxter"):
            observer.node.create_subscription(String, f"/{robot}/sim/status",
                                              lambda m, r=robot: keep(r, m), latched)
        try:
            for robot in ("pepper", "baxter"):
                if robot == "baxter":
                    observer.set_library("/baxter")
                time.sleep(1.0)
                with lock:
                    start = dict(latest[robot])
                t0 = time.monotonic()
                status = observer.run_graph("matching_game", timeout=180.0)
                time.sleep(1.0)  # one more status
                with lock:
                    end = dict(latest[robot])
                wall = time.monotonic() - t0
                span = max(1e-6, wall + 1.0)
                if status.last_outcome != "completed":
                    print(f"warning: {robot} game {status.last_outcome}: {status.last_error}")
                results[robot] = ((end["sim_steps"] - start["sim_steps"]) / span,
                                  (end["images"] - start["images"]) / span, wall,
                                  end["renderer"])
        finally:
            observer.close()
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=3)
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args(argv)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    from sim_robots.config import RobotConfig

    print(f"{'robot':<8} {'camera':<14} {'renderer':<9} {'steps/s':>9} {'images/s':>9}")
    bare_rates = {}
    for robot in ("pepper", "baxter"):
        cam = RobotConfig.load(robot).camera
        for renderer in ("egl", "tiny"):
            try:
                steps, images = bare(robot, renderer)
            except RuntimeError as exc:
                print(f"{robot:<8} {'':<14} {renderer:<9} ({exc})")
                continue
            bare_rates[(robot, renderer)] = (steps, images)
            print(f"{robot:<8} {cam.width}x{cam.height} {cam.encoding:<6} {renderer:<9} "
                  f"{steps:>9.0f} {images:>9.1f}   bare, this process")
    for robot, (steps, images, wall, renderer) in in_game(args.pairs, args.seed).items():
        cam = RobotConfig.load(robot).camera
        peer = bare_rates.get((robot, renderer), (0.0, 0.0))[1]
        ratio = f"{images / peer:.2f} of bare" if peer else ""
        print(f"{robot:<8} {cam.width}x{cam.height} {cam.encoding:<6} {renderer:<9} "
              f"{steps:>9.0f} {images:>9.1f}   in its {wall:.0f} s game via ROS "
              f"(target {RobotConfig.load(robot).sim_rate_hz:.0f} steps/s, "
              f"{cam.rate_hz:.0f} images/s; {ratio})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
