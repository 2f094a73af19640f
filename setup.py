"""ament_python package ``taig_ros``: TAIG (Transferable Augmented Instruction Graphs) for ROS 2.

Works both under ``colcon build`` on a ROS 2 Jazzy install and with ``pip install -e .``.
The ROS 2 Python wheels are deliberately *not* in ``install_requires``: on a ROS install rclpy
comes from the distribution; elsewhere install the ``ros`` extra (``pip install -e .[ros]``).
"""
import os
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "taig_ros"


def _config_files():
    """Every file below ``config/``, grouped by directory, for ``data_files``."""
    groups = {}
    for path in glob("config/**/*", recursive=True):
        if os.path.isfile(path):
            target = os.path.join("share", PACKAGE, os.path.dirname(path))
            groups.setdefault(target, []).append(path)
    return sorted(groups.items())


setup(
    name=PACKAGE,
    version="0.1.0",
    description="Transferable Augmented Instruction Graphs (TAIG) for ROS 2: "
    "structured, transferable, explainable robot behaviour.",
    long_description=Path("README.md").read_text(encoding="utf-8"),
    long_description_content_type="text/markdown",
    license="BSD-3-Clause",
    python_requires=">=3.10",
    packages=find_packages(
        include=["taig_core*", "taig_ros*", "taig_interfaces_py*", "sim_robots*", "cqi_learning*"]
    ),
    package_data={"taig_core": ["py.typed"], "sim_robots": ["tasks/gpsr/language/*.lark"],
                  "taig_ros": ["tools/inspector/static/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        *_config_files(),
    ],
    install_requires=["PyYAML>=6", "numpy>=1.24"],
    extras_require={
        "ros": ["ros-jazzy-rclpy[fastrtps]", "ros-jazzy-common-interfaces"],
        "inspector": ["aiohttp>=3.9", "mcap>=1.2", "mcap-ros2-support>=0.5", "zstandard", "lz4"],
        "sim": ["pybullet==3.2.7", "Pillow>=10", "scipy>=1.10", "lark>=1.2,<2", "defusedxml>=0.7",
                "networkx>=3.0"],
        "learn": [
            "gymnasium[box2d]>=1.0",  # Box2D for LunarLander-v3: wheels, no build (Python < 3.14)
            "scikit-learn>=1.3",
            "tqdm>=4.60",
            "matplotlib>=3.7",
            "numba>=0.59",
            "ray[default]>=2.9",
        ],
        "dev": [
            "pytest>=8",
            "pytest-timeout>=2.2",
            "import-linter>=2.18",  # tests/test_architecture.py; brings grimp
            "hypothesis>=6",
            "ruff>=0.5",
            "py_trees>=2.2",
            "colcon-common-extensions",
            "playwright>=1.40",
        ],
    },
    entry_points={
        "console_scripts": [
            "taig = taig_core.cli:main",
            "primitive_server = taig_ros.nodes.primitive_server:main",
            "executor = taig_ros.nodes.executor:main",
            "interactive_manager = taig_ros.nodes.interactive_manager:main",
            "robot_sim = sim_robots.world.bridge:main",
            "human_partner = sim_robots.tasks.matching_game.human_partner:main",
            "taig-learn = cqi_learning.cli:main",
            "taig-gpsr = sim_robots.tasks.gpsr.cli:main",
            "frame_parser = sim_robots.tasks.gpsr.language.frame_parser_node:main",
            "gpsr_sim = sim_robots.tasks.gpsr.sim_node.node:main",
            "inspector = taig_ros.tools.inspector.node:main",
            "taig-replay = taig_ros.tools.recording.replay:main",
        ],
        "taig.commands": ["replay = taig_ros.tools.recording.replay:main",
                          "edit = taig_ros.tools.inspector.edit:main"],
    },
    zip_safe=True,
)
