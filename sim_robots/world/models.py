"""Procedural models of the world's furniture and people: the table, a card and a person.

Built from boxes, cylinders and spheres (:mod:`sim_robots.robots.urdf`), as the robots are
(each robot's body is ``sim_robots/robots/<name>/model.py``).
"""
from __future__ import annotations

from sim_robots.robots.colours import BLACK, DARK, WHITE
from sim_robots.robots.urdf import Joint, Link, Shape, urdf_text


def table_urdf(length: float, width: float, height: float,
               rgba: tuple[float, float, float, float]) -> str:
    """A four-legged table whose top surface is at ``height``."""
    top = 0.04
    legs = [Shape("box", (0.05, 0.05, height - top), DARK,
                  xyz=(sx * (length / 2 - 0.05), sy * (width / 2 - 0.05), (height - top) / 2))
            for sx in (-1, 1) for sy in (-1, 1)]
    link = Link("table", [Shape("box", (length, width, top), rgba, xyz=(0, 0, height - top / 2)),
                          *legs], mass=0.0)
    return urdf_text("table", [link], [])


def card_urdf(size: tuple[float, float], thickness: float,
              face_rgba: tuple[float, float, float, float]) -> str:
    """A card: its face (+z half) in ``face_rgba``; its back (-z half) white with a black
    mark in the middle, so a face-down card is bright with a dark centre."""
    length, width = size
    half = thickness / 2
    face = Link("card", [Shape("box", (length, width, half), face_rgba, xyz=(0, 0, half / 2))],
                mass=0.01)
    back = Link("back", [
        Shape("box", (length, width, half), WHITE, xyz=(0, 0, -half / 2)),
        Shape("box", (length * 0.45, width * 0.45, 0.0005), BLACK,
              xyz=(0, 0, -half - 0.00025), collide=False),
    ], mass=0.01)
    return urdf_text("card", [face, back], [Joint("back_fixed", "fixed", "card", "back")])


def person_urdf(shirt_rgba: tuple[float, float, float, float]) -> str:
    """A standing person, about 1.7 m tall, for the teaching demo's search."""
    skin = (0.85, 0.65, 0.5, 1.0)
    body = Link("person", [
        Shape("box", (0.25, 0.35, 0.85), (0.2, 0.2, 0.3, 1.0), xyz=(0, 0, 0.425)),
        Shape("box", (0.28, 0.45, 0.60), shirt_rgba, xyz=(0, 0, 1.15)),
        Shape("sphere", (0.12, 0, 0), skin, xyz=(0, 0, 1.58)),
    ], mass=0.0)
    return urdf_text("person", [body], [])
