"""The matching game's node stack for the tests over ROS: its graph file and its processes."""
from __future__ import annotations

import hashlib
from contextlib import contextmanager
from pathlib import Path

GAME_GRAPH = Path(__file__).resolve().parents[2] / "config" / "graphs" / "matching_game.yaml"
"""The matching game's one graph file, which every robot plays unchanged."""


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


@contextmanager
def game_stack(out: Path, robots: tuple[str, ...], *, seed: int, n_pairs: int,
               abandon_after_s: float | None = None):
    """Every node of ``robots``' games and the executor (bound to the first robot) under the
    supervisor, and a :class:`~sim_robots.tasks.matching_game.runner.GameObserver` of them: yields
    ``(supervisor, observer)``."""
    from sim_robots.tasks.matching_game.runner import GameObserver, executor_spec, game_node_specs
    from taig_ros.tools.supervisor import Supervisor

    specs = [spec for robot in robots
             for spec in game_node_specs(robot, seed=seed, n_pairs=n_pairs, reaction_s=0.05,
                                         abandon_after_s=abandon_after_s, out_dir=str(out))]
    specs.append(executor_spec("/" + robots[0], str(GAME_GRAPH.parent), call_timeout=20.0))
    with Supervisor(out / "logs") as supervisor:
        supervisor.start_all(specs)
        observer = GameObserver(robots)
        try:
            yield supervisor, observer
        finally:
            observer.close()
