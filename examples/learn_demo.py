"""Learn a TAIG and run it on a simulated robot (issue 21 item 6; thesis chapter 8 on a robot).

1. Trains CQI on the three-stage Robot Navigation variant ``RobotNavigationKeyDoor-v0`` (fetch
   the key, open the door in the wall, reach the goal; ``cqi_learning/envs/key_door.py``).
2. Exports the tree as a TAIG with ``taig-learn export-taig``: three WHILE loops, one per
   stage, rendered to SVG.
3. Starts, through the project's supervisor, the Pepper-like robot in the empty PyBullet room,
   a primitive server whose key-door library maps the TAIG's moves onto the robot's base
   (``sim_robots/tasks/key_door/``: one field unit is 0.3 m of floor) and an executor, and runs
   the TAIG there over ROS.
4. Draws the robot's path on the field (``path.png``) and says whether it reached the goal.

    .venv/bin/python examples/learn_demo.py [--out out/learn_demo] [--steps 200000] [--seed 3]

``--policy FILE`` skips the training (e.g. ``results/key_door_robot/policy.json``). Exits 0
when the robot reached the goal.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ENV = "RobotNavigationKeyDoor-v0"


def stage(text: str, started: float) -> None:
    print(f"[{time.monotonic() - started:6.1f} s] {text}", flush=True)


def learn(args, out: Path, started: float) -> Path:
    if args.policy:
        stage(f"policy {args.policy} (no training)", started)
        return Path(args.policy)
    policy = out / "policy.json"
    stage(f"training CQI on {ENV}: {args.steps} steps, seed {args.seed}", started)
    cmd = ["nice", "-n", "10", str(Path(sys.executable).parent / "taig-learn"), "train",
           "--env", ENV, "--method", "cqi", "--steps", str(args.steps), "--alpha", "0.05",
           "--gamma", "0.95", "--n-S", "8", "--seed", str(args.seed), "--eval-steps", "5000",
           "--no-progress", "--out", str(policy)]
    print("  " + " ".join(cmd[3:]), flush=True)
    subprocess.run(cmd, check=True)
    return policy


def export(policy: Path, out: Path, started: float) -> Path:
    from cqi_learning.cli import main as taig_learn

    taig_dir = out / "taig"
    stage("exporting the TAIG (taig-learn export-taig --svg)", started)
    code = taig_learn(["export-taig", str(policy), "--out-dir", str(taig_dir), "--episodes", "30",
                       "--max-steps", "100", "--validation-episodes", "10", "--require-stages",
                       *(["--svg"] if shutil.which("dot") else [])])
    if code != 0:
        raise SystemExit(f"export-taig failed ({code})")
    print((taig_dir / "learned_taig.txt").read_text(), flush=True)
    return taig_dir


def run_on_robot(taig_dir: Path, out: Path, started: float, timeout: float) -> dict:
    from taig_ros.runtime import choose_domain, configure_environment

    configure_environment()
    domain = choose_domain()
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from sim_robots.tasks.key_door.runner import NAMESPACE, key_door_node_specs
    from taig_ros.testing.probe import Probe
    from taig_ros.testing.waiting import wait_for
    from taig_ros.tools.supervisor import Supervisor

    graph_dir = out / "graphs"
    graph_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy(taig_dir / "learned_taig.yaml", graph_dir / "learned_taig.yaml")
    specs = key_door_node_specs(str(graph_dir), str(out))
    print(f"equivalent commands on a ROS 2 Jazzy install (ROS_DOMAIN_ID={domain}):")
    for spec in specs:
        print("  " + spec.ros2_run_line())
    reports: list[dict] = []
    changed = threading.Condition()

    def on_report(msg) -> None:
        with changed:
            reports.append(json.loads(msg.data))
            changed.notify_all()

    with Supervisor(out / "logs") as supervisor:
        stage("starting the simulated Pepper, its key-door primitive server and the executor",
              started)
        supervisor.start_all(specs)
        probe = Probe(domain, NAMESPACE)
        probe.node.create_subscription(
            String, f"{NAMESPACE}/key_door/episode", on_report,
            QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL),
            callback_group=probe.group)
        try:
            running = probe.start("learned_taig", 60.0)
            if running is None:
                raise SystemExit(f"the executor did not start the TAIG: {probe.latest_status()}")
            stage("running the learned TAIG on the robot", started)
            status = probe.wait_outcome(run_id=running.run_id, timeout=timeout)
            stage(f"run ended: {status.last_outcome if status else 'no outcome in time'}",
                  started)
            final = wait_for(lambda: next((r for r in reversed(reports) if r["done"]), None),
                             10.0, lambda: reports[-1:], changed=changed)
        finally:
            probe.close()
    return final


def draw(final: dict, path_png: Path) -> None:
    import matplotlib  # deferred: only for the picture

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    from sim_robots.tasks.key_door.field import KeyDoorLayout

    lay = KeyDoorLayout.load()
    m = lay.metres_per_unit
    (x0, y0) = final["path"][0]
    xs = [(x - x0) / m + lay.start[0] for x, _ in final["path"]]
    ys = [(y - y0) / m + lay.start[1] for _, y in final["path"]]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot([0, lay.door_x - lay.door_half_width], [lay.wall_y] * 2, "k-", lw=4)
    ax.plot([lay.door_x + lay.door_half_width, lay.side], [lay.wall_y] * 2, "k-", lw=4)
    ax.plot([lay.door_x - lay.door_half_width, lay.door_x + lay.door_half_width],
            [lay.wall_y] * 2, color="tab:brown", lw=2, ls=":")
    ax.add_patch(Circle(lay.goal, lay.goal_radius, color="tab:green", alpha=0.4))
    ax.plot(*lay.key, marker="*", ms=16, color="gold", mec="k")
    ax.plot(xs, ys, "o-", color="tab:blue", ms=3, label="Pepper's base (odometry)")
    ax.set_xlim(0, lay.side)
    ax.set_ylim(0, lay.side)
    ax.set_aspect("equal")
    ax.set_title(f"learned TAIG on the simulated Pepper: goal "
                 f"{'reached' if final['reached_goal'] else 'NOT reached'}, {final['steps']} moves")
    ax.legend(loc="lower right", fontsize=8)
    fig.savefig(path_png, dpi=100, bbox_inches="tight")
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out" / "learn_demo"))
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--policy", help="a policy file to use instead of training one")
    parser.add_argument("--run-timeout", type=float, default=120.0)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import cqi_learning  # noqa: F401  (registers the environments)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    policy = learn(args, out, started)
    taig_dir = export(policy, out, started)
    final = run_on_robot(taig_dir, out, started, args.run_timeout)
    draw(final, out / "path.png")
    (out / "episode.json").write_text(json.dumps(final, indent=1) + "\n")
    ok = bool(final["reached_goal"] and not final["collided"])
    stage(f"key taken: {final['has_key']}, door opened: {final['door_open']}, goal reached: "
          f"{final['reached_goal']}, in {final['steps']} moves", started)
    written = [taig_dir / "learned_taig.yaml", taig_dir / "learned_taig.txt"]
    if (taig_dir / "learned_taig.svg").exists():
        written.append(taig_dir / "learned_taig.svg")
    written += [out / "path.png", out / "episode.json"]
    print("written: " + ", ".join(str(p) for p in written))
    print("learn demo finished" if ok else "FAILED: the robot did not reach the goal")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
