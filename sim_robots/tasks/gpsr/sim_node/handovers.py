"""What people carry for the robot: who takes up which object, and whether they hand it to
someone, to the operator at the start, or leave it on the placement at hand — the fake
world's carrying rules (:mod:`sim_robots.tasks.gpsr.fake_world`) in the PyBullet house.

A carried object's body moves with its carrier; :data:`OPERATOR_OBJECT` (the operator's own
object) has no body, only the placement it ends on.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

from sim_robots.tasks.gpsr.fake_world import OPERATOR, OPERATOR_OBJECT, carrier_is_taker
from sim_robots.tasks.gpsr.navigation import STAND_OFF
from sim_robots.tasks.gpsr.sim_node.base import point_distance
from sim_robots.tasks.gpsr.sim_node.followers import Followers
from sim_robots.tasks.gpsr.sim_node.state import HouseState

PLACE_REACH = 1.0
"""Carriers who stopped following the robot leave what they hold on the placement whose
footprint is within this distance (m) of the robot."""
SPOT_REACH = 0.4
"""A beacon placement whose waiting spot is this close (m) to where the robot faces is the
placement at hand."""
LEAVE_AFTER = 0.5
"""Metres the robot moves on from where carriers stopped before they leave what they still
hold on the placement there."""


class Handovers:
    """What the people of ``following`` carry (module doc)."""

    def __init__(self, state: HouseState, following: Followers) -> None:
        self.state = state
        self.following = following
        self.held: dict[str, str] = {}
        """What people carry for the robot: object (or :data:`OPERATOR_OBJECT`) -> holder."""
        self.operator_object_at: str | None = None
        """The placement the operator's own object was put on."""
        self._brought: tuple[tuple[float, float], str | None, set[str]] | None = None
        """Where carriers stopped following, the placement at hand there, and who they are."""

    def on_tick(self) -> None:
        """Move what is carried with its carrier, and leave what carriers still hold once the
        robot moved on :data:`LEAVE_AFTER` m from them (lock held)."""
        house, followers = self.state.house, self.following.who
        if self.held:
            behind = self.following.behind()
            for obj, holder in self.held.items():  # in the carrier's hands
                if obj not in house.scenario.object_locations or (
                        holder == OPERATOR and OPERATOR not in followers):
                    continue  # the operator's own object, or the operator stays put
                at = behind if holder == OPERATOR else house.position(
                    house.body_of("person", holder))[:2]
                house.move_body(house.body_of("object", obj), at)
        if self._brought is not None and math.dist(
                self._brought[0], self.state.robot.pose[:2]) >= LEAVE_AFTER:
            self._leave()

    def release_followers(self, after: float) -> list[str]:
        """Release who followed the robot at least ``after`` m (:meth:`Followers.release`);
        they keep what they carry for the robot to hand over (:meth:`_arrive`). Their names."""
        with self.state.lock:
            done = self.following.release(after)
            if done:
                self._arrive(set(done))
        return done

    def take_up(self, holder: str, obj: str | None) -> None:
        """``holder`` (a person, or :data:`OPERATOR`) agreed to help: they take up ``obj``,
        the object the robot asked about, when it lies in the robot's room (the operator knows
        where everything is); else the operator hands over their own object."""
        state = self.state
        with state.lock:
            house, hmap = state.house, state.house.map
            lying = obj in house.scenario.object_locations and obj not in self.held
            where = house.where_is(obj) if lying else None
            here = hmap.room_at(*state.robot.pose[:2])
            if where is not None and (holder == OPERATOR or hmap.places[where].room == here):
                taken = obj
            elif holder == OPERATOR and OPERATOR_OBJECT not in self.held:
                taken = OPERATOR_OBJECT
            else:
                return
            self.held[taken] = holder
            state.logger.info(f"{holder} takes up {taken}")

    def placement_here(self) -> str | None:
        """The placement the robot is at: a beacon placement whose waiting spot it faces from
        :data:`~sim_robots.tasks.gpsr.navigation.STAND_OFF` short (where ``go_to`` it stops),
        within :data:`SPOT_REACH`; else the placement nearest the robot within
        :data:`PLACE_REACH` of its footprint. So a robot sent to the bookcase that stops
        nearer the tv stand's edge leaves things on the bookcase, as the fake world leaves
        them on the location it went to."""
        x, y, yaw = self.state.robot.pose
        places = self.state.house.map.places.values()
        faced = (x + STAND_OFF * math.cos(yaw), y + STAND_OFF * math.sin(yaw))
        spots = [(math.dist(place.spot, faced), place.name)
                 for place in places if place.placement and place.spot is not None]
        spots = [s for s in spots if s[0] <= SPOT_REACH]
        if spots:
            return min(spots)[1]
        near = []
        for place in places:
            if place.placement and place.furniture:
                corners = place.corners()
                gap = 0.0 if place.covers(x, y) else min(
                    point_distance(x, y, a, b) for a, b in zip(corners, corners[1:] + corners[:1]))
                if gap <= PLACE_REACH:
                    near.append((gap, place.name))
        return min(near)[1] if near else None

    def hand_over(self, words: Sequence[str] = ()) -> None:
        """The robot asked the person it is with to take what its carriers brought (in
        ``words``, its request; a carrier it names there keeps it,
        :func:`~sim_robots.tasks.gpsr.fake_world.carrier_is_taker`)."""
        with self.state.lock:
            if self._brought is None:
                return
            _, _, carriers = self._brought
            if carrier_is_taker(carriers, words):
                self._brought = None
                self.state.logger.info(f"{', '.join(carriers)} keep what they brought")
                return
            taker = self.following.addressed_person(self.state.params.hearing_distance,
                                                    besides=carriers)
            for obj, holder in list(self.held.items()):
                if taker is not None and holder in carriers:
                    self.held[obj] = taker
                    self.state.logger.info(f"{holder} hands {obj} to {taker}")

    def _arrive(self, carriers: set[str]) -> None:
        """``carriers`` followed the robot here: at the start the operator takes what they
        carry; elsewhere they wait to be asked to hand it over (:meth:`hand_over`), else leave
        it on the placement at hand when the robot moves on (the fake world's rules)."""
        carried = [o for o, holder in self.held.items() if holder in carriers]
        if self.following.at_start():
            for obj in carried:
                self.held[obj] = OPERATOR
            self._brought = None
        elif carried:
            self._brought = (tuple(self.state.robot.pose[:2]), self.placement_here(), carriers)

    def _leave(self) -> None:
        """The robot moved on from where carriers stopped: what they still hold is left on the
        placement there (elsewhere they keep it)."""
        _, placement, carriers = self._brought
        self._brought = None
        if placement is None:
            return
        for obj, holder in list(self.held.items()):
            if holder in carriers:
                del self.held[obj]
                if obj == OPERATOR_OBJECT:
                    self.operator_object_at = placement
                else:
                    self.state.house.put_on(obj, placement)
                self.state.logger.info(f"{holder} leaves {obj} on the {placement}")
