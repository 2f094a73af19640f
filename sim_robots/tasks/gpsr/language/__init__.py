"""GPSR's language front end (thesis section 4.2.2): arena files, frames, parser, generator.

* :mod:`sim_robots.tasks.gpsr.language.arena` — the arena directory (the 2019 RoboCup@Home XML files or
  the current competition Markdown layout, and YAML lists);
* :mod:`sim_robots.tasks.gpsr.language.vocabulary` — the arena's phrases by class;
* :mod:`sim_robots.tasks.gpsr.language.frames` — the frame contract, the framesets (the thesis set and
  the current RoboCup@Home set) and sequences of frames (chained commands);
* :mod:`sim_robots.tasks.gpsr.language.grammar` — the command grammar (``commands.lark`` plus the arena);
* :mod:`sim_robots.tasks.gpsr.language.parser` — text to :class:`taig_interfaces_py.Frame`;
* :mod:`sim_robots.tasks.gpsr.language.generator` — random commands with the frames they parse to;
* :mod:`sim_robots.tasks.gpsr.language.frame_parser_node` — the ``frame_parser`` ROS node (the only module
  here that imports rclpy).

The ``taig-gpsr`` command that drives it is :mod:`sim_robots.tasks.gpsr.cli`.
"""
from .arena import Arena, ArenaError, load_arena, normalise
from .frames import CONTRACT, CONTRACTS, FRAMESETS, Sequence, contract_problems, frame_to_json
from .generator import CommandGenerator, GeneratedCommand
from .parser import FrameParser

__all__ = ["Arena", "ArenaError", "load_arena", "normalise", "CONTRACT", "CONTRACTS", "FRAMESETS",
           "Sequence", "contract_problems", "frame_to_json", "CommandGenerator",
           "GeneratedCommand", "FrameParser"]
