"""GPSR in simulation, one seeded episode (thesis §4.2): ``make gpsr``.

The Pepper-like robot in the PyBullet house (config/gpsr/map.yaml, a scenario of
config/gpsr/scenarios/) serves three commands from the arena's generator (seeded) and one
scripted stuck case: a guide command whose start nobody tells it, so the robot waits for an
answer until the scripted operator presses Stop Subtask and the parent goes on. For each
command it prints the command, its frame, the subtask graph, the outcome and the referee's
score; it writes ``gpsr_map.png`` (the house from above with the robot's path) and
``gpsr_camera.png`` (the robot camera's final views, four headings) to ``--out``.

In process, headless, no ROS: the house's ROS bridge (cmd_vel, camera, speech and tablet
topics) is issue 12's next step. Exit status 0 only when all four commands finished (done,
stopped or explained), 1 otherwise.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")  # nothing here uses DDS

import numpy as np  # noqa: E402
import pybullet as p  # noqa: E402
from PIL import Image, ImageDraw  # noqa: E402

from sim_robots.gpsr import FrameParser, load_arena  # noqa: E402
from sim_robots.gpsr.generator import CommandGenerator  # noqa: E402
from sim_robots.gpsr_task.episode import CommandResult, run_commands  # noqa: E402
from sim_robots.gpsr_task.house import HouseWorld, wall_segments  # noqa: E402
from sim_robots.gpsr_task.house_map import load_house_map  # noqa: E402
from sim_robots.gpsr_task.house_robot import HouseRobotWorld  # noqa: E402
from sim_robots.gpsr_task.scenario import load_scenario  # noqa: E402
from sim_robots.gpsr_task.store import gpsr_store  # noqa: E402

STUCK_COMMAND = "guide Robert to the bed"
"""The scripted stuck case: guidenostart asks the operator where Robert is; nobody says."""
SCALE = 60
"""Pixels per metre of the map picture."""


def _print_result(index: int, result: CommandResult, store) -> None:
    v = result.verdict
    score = ("SUCCESS" if v.success else "FAIL") if v.scored else "unscored"
    frame = result.frame
    print(f"\n--- command {index}: {result.command!r}")
    print(f"    frame:   {frame.frame} {dict(frame.parameters)}"
          + (f" missing {list(frame.missing)}" if frame.missing else ""))
    graph = store.load(result.subtask_graph) if store.exists(result.subtask_graph) else None
    steps = f" ({len(graph.nodes)} top-level nodes)" if graph is not None else ""
    print(f"    subtask graph: {result.subtask_graph}{steps}")
    for line in result.said:
        print(f"      robot: {line}")
    print(f"    outcome: {result.outcome}")
    print(f"    score:   {score}: {v.why}", flush=True)


def _map_picture(house: HouseWorld, world: HouseRobotWorld, path: Path) -> None:
    rooms = house.map.rooms.values()
    x0, y0 = min(r.x0 for r in rooms) - 0.5, min(r.y0 for r in rooms) - 0.5
    x1, y1 = max(r.x1 for r in rooms) + 0.5, max(r.y1 for r in rooms) + 0.5
    size = (int((x1 - x0) * SCALE), int((y1 - y0) * SCALE))
    to_px = lambda x, y: ((x - x0) * SCALE, (y1 - y) * SCALE)  # noqa: E731
    image = Image.new("RGB", size, (250, 250, 245))
    draw = ImageDraw.Draw(image)
    for r in rooms:
        draw.text(to_px(r.x0 + 0.15, r.y1 - 0.15), r.name, fill=(90, 90, 90))
    for place in house.map.places.values():
        if place.furniture:
            draw.polygon([to_px(*c) for c in place.corners()], fill=(200, 170, 130),
                         outline=(120, 90, 60))
    for (ax, ay), (bx, by) in wall_segments(house.map):
        draw.line([to_px(ax, ay), to_px(bx, by)], fill=(40, 40, 40), width=4)
    for body, entry in house.bodies.items():
        if entry.kind in ("object", "person"):
            x, y, _ = house.position(body)
            u, v = to_px(x, y)
            r = 4 if entry.kind == "object" else 7
            colour = (30, 110, 200) if entry.kind == "object" else (200, 40, 140)
            draw.ellipse([u - r, v - r, u + r, v + r], fill=colour)
            if entry.kind == "person":
                draw.text((u + 8, v - 6), entry.name, fill=colour)
    trail = [to_px(x, y) for x, y in world.trace]
    if len(trail) > 1:
        draw.line(trail, fill=(220, 60, 20), width=2)
    u, v = trail[-1]
    draw.rectangle([u - 5, v - 5, u + 5, v + 5], outline=(220, 60, 20), width=2)
    image.save(path)


def _camera_picture(house: HouseWorld, world: HouseRobotWorld, path: Path) -> None:
    detector = world.detector
    spec = detector.camera
    x, y, yaw = world.robot.pose[0], world.robot.pose[1], world.robot.pose[2]
    views = []
    for k in range(4):
        heading = yaw + k * math.pi / 2
        eye = [x + math.cos(heading) * detector.ahead, y + math.sin(heading) * detector.ahead,
               detector.height]
        pitch = spec.pitch_rad
        target = [eye[0] + math.cos(heading) * math.cos(pitch),
                  eye[1] + math.sin(heading) * math.cos(pitch), eye[2] + math.sin(pitch)]
        view = p.computeViewMatrix(eye, target, [0, 0, 1])
        views.append(house.renderer.render(spec, view, house.light))
    Image.fromarray(np.concatenate(views, axis=1)).save(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"))
    ap.add_argument("--seed", type=int, default=3, help="seed of the generated commands")
    ap.add_argument("--scenario", default="episode_2")
    ap.add_argument("--generated", type=int, default=3,
                    help="how many generated commands besides the stuck case (default 3)")
    ap.add_argument("--stuck-after", type=float, default=3.0,
                    help="wall seconds without progress before Stop Subtask is pressed")
    args = ap.parse_args(argv)
    arena = load_arena()
    parser = FrameParser(arena)
    scenario = load_scenario(arena, args.scenario)
    generator = CommandGenerator(parser.grammar, seed=args.seed)
    commands = [c.text for c in generator.generate_many(args.generated)]
    commands.insert(min(1, len(commands)), STUCK_COMMAND)
    args.out.mkdir(parents=True, exist_ok=True)
    store = gpsr_store()
    print(f"GPSR episode: scenario {args.scenario}, seed {args.seed}, {len(commands)} commands "
          f"(command {min(1, len(commands) - 1) + 1} is the scripted stuck case); in process, "
          "no ROS topics yet")
    counter = iter(range(1, len(commands) + 1))
    pictures = []

    def pictures_of(house: HouseWorld, world: HouseRobotWorld) -> None:
        for name, draw in (("gpsr_map.png", _map_picture), ("gpsr_camera.png", _camera_picture)):
            draw(house, world, args.out / name)
            pictures.append(args.out / name)
    started = time.perf_counter()
    episode = run_commands(arena, load_house_map(arena), scenario, commands, parser=parser,
                           stuck_after=args.stuck_after,
                           on_result=lambda r: _print_result(next(counter), r, store),
                           on_house=pictures_of)
    wall = time.perf_counter() - started
    scored = [c for c in episode.commands if c.verdict.scored]
    print(f"\nparent runs: {', '.join(episode.runs)}")
    print(f"score: {sum(c.verdict.success for c in scored)}/{len(scored)} scored commands "
          f"right; outcomes: {', '.join(c.outcome for c in episode.commands)}")
    print(f"{wall:.1f} s wall, {episode.sim_time:.0f} s simulated driving; pictures: "
          f"{', '.join(map(str, pictures))}")
    stuck = next((c for c in episode.commands if c.command == STUCK_COMMAND), None)
    ok = episode.all_finished and (stuck is None or stuck.outcome == "stopped")
    print("all commands finished" if ok else "NOT all commands finished")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
