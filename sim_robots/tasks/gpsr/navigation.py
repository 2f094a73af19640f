"""Navigation in the home world: plan a path between map poses around walls and furniture, and
turn it into base velocity commands (what the robot sends on ``cmd_vel``).

:class:`Planner` rasterises the :class:`~sim_robots.tasks.gpsr.house_map.HouseMap` — the robot's
knowledge of the house, not the simulator's ground truth — into an occupancy grid (walls with
the door gaps, furniture footprints, everything outside the rooms), grows every obstacle by the
robot's radius, and searches the free cells with networkx's A* (8-connected, Euclidean costs and
heuristic). The cell path is shortened to the waypoints that see each other in free space.
:func:`twist_towards` is the follower: turn towards the next waypoint, drive when roughly
facing it, slow down at the end.

Goals are named: a room (its free cell nearest the centre), a location (its beacon spot, else
the free cell nearest the furniture), or the start. Planning uses the map, not the
simulator: a robot plans on what it knows.
"""
from __future__ import annotations

import math
from collections.abc import Collection, Iterable, Mapping

import networkx as nx
import numpy as np

from sim_robots.tasks.gpsr.house import wall_segments
from sim_robots.tasks.gpsr.house_map import HouseMap
from sim_robots.tasks.gpsr.language.arena import normalise

Pose2 = tuple[float, float, float]
START_NAME = "designated_start"


TURN_IN_PLACE = math.radians(15)
"""Heading error (rad) beyond which the follower turns on the spot instead of driving."""
STAND_OFF = 0.8
"""How far short of a beacon's waiting spot the robot stops (m): whoever waits there is in
front of its camera, not under it."""
NEAR_ENOUGH = 1.0
"""A person within :data:`STAND_OFF` plus this (m) is near enough to talk to: the robot only
turns to face them."""
HEARING_DISTANCE = 3.0
"""Within this distance (m) of the robot a person hears it and can answer (the house
simulator's ``hearing_distance`` parameter defaults to it)."""
VIEW_DISTANCE = 0.7
"""How far from a placement's edge (m) the robot stands to look at it from another side."""
VIEW_CLEARANCE = 0.5
"""A viewpoint whose line of sight to the placement passes within this distance (m) of an
occluder (a person seen there) is not tried."""
VIEWPOINTS = 3
"""Most other viewpoints a look at one placement tries."""


def addressee(house: HouseMap, pose: Pose2, people: Mapping[str, tuple[float, float]],
              reach: float = HEARING_DISTANCE, besides: Collection[str] = ()) -> str | None:
    """Who answers the robot at ``pose``: of ``people`` (name -> where they stand), the one in
    the robot's room within ``reach`` m of it nearest to the spot it faces (:data:`STAND_OFF`
    ahead: where the robot stops to talk to someone), but those in ``besides``; None when
    nobody is in hearing range. The one rule of the in-process house and the simulated one."""
    x, y, yaw = pose
    room = house.room_at(x, y)
    faced = (x + STAND_OFF * math.cos(yaw), y + STAND_OFF * math.sin(yaw))
    near = [(math.dist(faced, xy), name) for name, xy in people.items()
            if name not in besides and math.dist((x, y), xy) <= reach
            and house.room_at(*xy) == room]
    return min(near)[1] if near else None


class NavigationError(RuntimeError):
    """No path: a goal the map does not know, or one the robot cannot reach (the message says
    which)."""


class Planner:
    """Grid planner over one map (see the module doc). ``resolution`` m per cell; the robot is
    a disc of ``robot_radius`` m, kept ``margin`` m further from every obstacle so that a
    follower's small deviations from the path stay clear."""

    def __init__(self, house: HouseMap, resolution: float = 0.1, robot_radius: float = 0.3,
                 margin: float = 0.1) -> None:
        if resolution <= 0 or robot_radius < 0 or margin < 0:
            raise ValueError("resolution must be positive, robot_radius and margin "
                             "non-negative")
        self.map = house
        self.resolution = resolution
        self.robot_radius = robot_radius
        self.clearance = robot_radius + margin
        rooms = house.rooms.values()
        self.origin = (min(r.x0 for r in rooms), min(r.y0 for r in rooms))
        self.shape = (int(math.ceil((max(r.x1 for r in rooms) - self.origin[0]) / resolution)),
                      int(math.ceil((max(r.y1 for r in rooms) - self.origin[1]) / resolution)))
        self.free = self._free_cells()
        self.graph = self._graph()

    # --- grid ----------------------------------------------------------------------------------
    def cell(self, x: float, y: float) -> tuple[int, int]:
        """The grid cell holding (x, y)."""
        return (int((x - self.origin[0]) / self.resolution),
                int((y - self.origin[1]) / self.resolution))

    def centre(self, cell: tuple[int, int]) -> tuple[float, float]:
        """The middle of ``cell`` in the house frame."""
        return (self.origin[0] + (cell[0] + 0.5) * self.resolution,
                self.origin[1] + (cell[1] + 0.5) * self.resolution)

    def _free_cells(self) -> np.ndarray:
        nx_, ny_ = self.shape
        xs = self.origin[0] + (np.arange(nx_) + 0.5) * self.resolution
        ys = self.origin[1] + (np.arange(ny_) + 0.5) * self.resolution
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        clear = self.clearance
        inside = np.zeros(self.shape, dtype=bool)
        for r in self.map.rooms.values():
            inside |= (gx >= r.x0) & (gx <= r.x1) & (gy >= r.y0) & (gy <= r.y1)
        blocked = ~inside
        half_wall = self.map.wall_thickness / 2 + clear
        for (ax, ay), (bx, by) in wall_segments(self.map):
            blocked |= _segment_distance(gx, gy, ax, ay, bx, by) <= half_wall
        for place in self.map.places.values():
            if not place.furniture:
                continue
            px, py, yaw = place.pose
            c, s = math.cos(-yaw), math.sin(-yaw)
            dx, dy = c * (gx - px) - s * (gy - py), s * (gx - px) + c * (gy - py)
            ex = np.maximum(np.abs(dx) - place.size[0] / 2, 0)
            ey = np.maximum(np.abs(dy) - place.size[1] / 2, 0)
            blocked |= np.hypot(ex, ey) <= clear
        return ~blocked

    def _graph(self) -> nx.Graph:
        graph = nx.Graph()
        free = self.free
        cells = list(zip(*np.nonzero(free)))
        graph.add_nodes_from((int(i), int(j)) for i, j in cells)
        for i, j in cells:
            for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if 0 <= a < self.shape[0] and 0 <= b < self.shape[1] and free[a, b] \
                        and (di == 0 or dj == 0 or (free[a, j] and free[i, b])):
                    graph.add_edge((int(i), int(j)), (int(a), int(b)),
                                   weight=math.hypot(di, dj))
        return graph

    def is_free(self, x: float, y: float) -> bool:
        """True when the robot fits at (x, y)."""
        i, j = self.cell(x, y)
        return 0 <= i < self.shape[0] and 0 <= j < self.shape[1] and bool(self.free[i, j])

    def _nearest_free(self, x: float, y: float) -> tuple[int, int]:
        target = np.array(self.cell(x, y))
        cells = np.argwhere(self.free)
        if len(cells) == 0:
            raise NavigationError("the map leaves the robot no free space")
        best = cells[np.argmin(np.sum((cells - target) ** 2, axis=1))]
        return int(best[0]), int(best[1])

    # --- goals and paths -------------------------------------------------------------------------
    def goal(self, place: str) -> tuple[float, float]:
        """Where the robot goes for ``place`` (a room, a location, or the start)."""
        if place.strip().lower() == START_NAME:
            return self.map.start_pose[:2]
        key = normalise(place)
        room = next((r for r in self.map.rooms.values() if normalise(r.name) == key), None)
        if room is not None:
            return self.centre(self._nearest_free(*room.centre))
        location = next((pl for pl in self.map.places.values() if normalise(pl.name) == key),
                        None)
        if location is None:
            raise NavigationError(f"{place!r} is neither a room nor a location of the map")
        if location.spot is not None and self.is_free(*location.spot):
            return location.spot
        return self.centre(self._nearest_free(*location.pose[:2]))

    def plan(self, start: tuple[float, float], goal: tuple[float, float]) -> list[tuple[float,
                                                                                       float]]:
        """Waypoints from ``start`` to ``goal`` (both included); NavigationError when none."""
        a = self.cell(*start) if self.is_free(*start) else self._nearest_free(*start)
        b = self.cell(*goal) if self.is_free(*goal) else None
        if b is None:
            raise NavigationError(
                f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) is not free: the robot (radius "
                f"{self.robot_radius:g} m, kept {self.clearance - self.robot_radius:g} m clear) "
                "does not fit there")
        try:
            cells = nx.astar_path(self.graph, a, b, heuristic=lambda u, v: math.dist(u, v),
                                  weight="weight")
        except nx.NetworkXNoPath as exc:
            raise NavigationError(f"no path from ({start[0]:.2f}, {start[1]:.2f}) to "
                                  f"({goal[0]:.2f}, {goal[1]:.2f})") from exc
        return [tuple(start), *(self.centre(c) for c in self._shortcut(cells)[1:-1]),
                tuple(goal)]

    def _sees(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        return self.path_is_clear([self.centre(a), self.centre(b)])

    def _shortcut(self, cells: list[tuple[int, int]]) -> list[tuple[int, int]]:
        kept = [cells[0]]
        i = 0
        while i < len(cells) - 1:
            j = len(cells) - 1
            while j > i + 1 and not self._sees(cells[i], cells[j]):
                j -= 1
            kept.append(cells[j])
            i = j
        return kept

    def path_to(self, start: tuple[float, float], place: str) -> list[tuple[float, float]]:
        """Waypoints from ``start`` to the named ``place``."""
        return self.plan(start, self.goal(place))

    def stand_off(self, path: list[tuple[float, float]], place: str,
                  distance: float = STAND_OFF, *, near: float = 0.1
                  ) -> list[tuple[float, float]]:
        """``path`` cut ``distance`` short of ``place``'s waiting spot (a beacon whose spot is
        the goal), so the robot faces it — unless the cut path would end within ``near`` of its
        start, or the stop is not free: then ``path`` as it is."""
        key = normalise(place)
        spot = next((pl.spot for pl in self.map.places.values()
                     if normalise(pl.name) == key and pl.spot), None)
        if spot is None or len(path) < 2 or math.dist(path[-1], self.goal(place)) > 1e-6:
            return path
        cut = self._cut(path, distance)
        if cut is None or math.dist(cut[-1], path[0]) < near:
            return path
        return cut

    def stand_before(self, start: tuple[float, float], target: tuple[float, float],
                     distance: float = STAND_OFF) -> list[tuple[float, float]]:
        """Waypoints from ``start`` to a free point about ``distance`` m from ``target`` (a
        person: not an obstacle of the map), arriving towards it so the robot faces them; just
        ``[start]`` when it already stands within ``distance`` + :data:`NEAR_ENOUGH` m of them
        (facing them is enough then; a carrier beside it is not left behind)."""
        if math.dist(start, target) <= distance + NEAR_ENOUGH:
            return [tuple(start)]
        path = self.plan(start, self.centre(self._nearest_free(*target)))
        cut = self._cut(path, distance)
        if cut is not None and math.dist(cut[-1], target) >= distance - 0.2:
            return cut
        ring = [(target[0] + distance * math.cos(a), target[1] + distance * math.sin(a))
                for a in np.linspace(0, 2 * math.pi, 16, endpoint=False)]
        free = [xy for xy in ring if self.is_free(*xy)]
        if not free:
            return path
        return self.plan(start, min(free, key=lambda xy: math.dist(xy, start)))

    def _cut(self, path: list[tuple[float, float]], distance: float
             ) -> list[tuple[float, float]] | None:
        """``path`` ending ``distance`` m (along it) short of its end, or None when it is
        shorter or that stop is not free."""
        left = distance
        for i in range(len(path) - 1, 0, -1):
            (ax, ay), (bx, by) = path[i - 1], path[i]
            leg = math.hypot(bx - ax, by - ay)
            if leg >= left:
                stop = (bx - (bx - ax) / leg * left, by - (by - ay) / leg * left)
                return [*path[:i], stop] if self.is_free(*stop) else None
            left -= leg
        return None

    def viewpoints(self, place: str, start: tuple[float, float],
                   avoid: Iterable[tuple[float, float]] = (), count: int = VIEWPOINTS
                   ) -> list[tuple[float, float]]:
        """Other spots to look at the furniture of ``place`` from (a person in front of it
        hides what lies on it): free points :data:`VIEW_DISTANCE` m off its edge all around, in
        its room, reachable from ``start``, not within 1 m of ``start`` nor of an occluder in
        ``avoid``, and whose line of sight to its centre passes no occluder closer than
        :data:`VIEW_CLEARANCE` m; nearest to ``start`` first, at most ``count``. [] for a
        place with no furniture or not of the map."""
        key = normalise(place)
        pl = next((q for q in self.map.places.values() if normalise(q.name) == key), None)
        if pl is None or not pl.furniture:
            return []
        px, py, yaw = pl.pose
        hx, hy = pl.size[0] / 2, pl.size[1] / 2
        avoid = [tuple(a[:2]) for a in avoid]
        a = self.cell(*start) if self.is_free(*start) else self._nearest_free(*start)
        reachable = nx.node_connected_component(self.graph, a) if a in self.graph else set()
        found = []
        for angle in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            c, s = math.cos(angle), math.sin(angle)
            edge = min(hx / abs(c) if abs(c) > 1e-9 else math.inf,
                       hy / abs(s) if abs(s) > 1e-9 else math.inf)
            dx, dy = (edge + VIEW_DISTANCE) * c, (edge + VIEW_DISTANCE) * s
            xy = (px + math.cos(yaw) * dx - math.sin(yaw) * dy,
                  py + math.sin(yaw) * dx + math.cos(yaw) * dy)
            if not self.is_free(*xy) or self.map.room_at(*xy) != pl.room \
                    or self.cell(*xy) not in reachable or math.dist(xy, start) < 1.0:
                continue
            if any(math.dist(xy, o) < 1.0 or _point_segment(o, xy, (px, py)) < VIEW_CLEARANCE
                   for o in avoid):
                continue
            found.append(xy)
        return sorted(found, key=lambda xy: math.dist(xy, start))[:count]

    def path_is_clear(self, points: Iterable[tuple[float, float]], step: float = 0.05) -> bool:
        """True when every point along the polyline ``points`` is free."""
        points = list(points)
        for (ax, ay), (bx, by) in zip(points, points[1:]):
            n = max(1, int(math.hypot(bx - ax, by - ay) / step))
            if not all(self.is_free(ax + (bx - ax) * k / n, ay + (by - ay) * k / n)
                       for k in range(n + 1)):
                return False
        return True


def _point_segment(point: tuple[float, float], a: tuple[float, float],
                   b: tuple[float, float]) -> float:
    """Distance (m) from ``point`` to the segment from ``a`` to ``b``."""
    return float(_segment_distance(np.array(point[0]), np.array(point[1]), *a, *b))


def _segment_distance(gx: np.ndarray, gy: np.ndarray, ax: float, ay: float, bx: float,
                      by: float) -> np.ndarray:
    vx, vy = bx - ax, by - ay
    length2 = vx * vx + vy * vy
    t = np.clip(((gx - ax) * vx + (gy - ay) * vy) / length2, 0.0, 1.0) if length2 else 0.0
    return np.hypot(gx - (ax + t * vx), gy - (ay + t * vy))


def twist_towards(pose: Pose2, target: tuple[float, float], *, max_speed: float = 0.5,
                  max_turn: float = 1.0, final: bool = False) -> tuple[float, float]:
    """(forward m/s, turn rad/s) driving a differential base at ``pose`` towards ``target``:
    turn on the spot when more than :data:`TURN_IN_PLACE` off, slow down within 0.5 m of the
    last one (so the base stays near the straight segments the planner checked)."""
    x, y, yaw = pose
    distance = math.hypot(target[0] - x, target[1] - y)
    error = math.atan2(target[1] - y, target[0] - x) - yaw
    error = math.atan2(math.sin(error), math.cos(error))
    turn = max(-max_turn, min(max_turn, 3.0 * error))
    if abs(error) > TURN_IN_PLACE:
        return 0.0, turn
    speed = max_speed * math.cos(error)
    if final:
        speed = min(speed, max_speed * distance / 0.5)
    return speed, turn
