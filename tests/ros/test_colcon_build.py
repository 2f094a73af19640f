"""The package builds with colcon as an ament_python package, and its node executables work.

This is the CI step of the ROS issue: colcon (``colcon-common-extensions``, in the ``dev``
extra) builds a copy of the package in a scratch workspace; ``install/taig_ros/lib/taig_ros/``
must hold the node executables, and one of them must start and stop cleanly.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from taig_ros.testing.context import process_domain
from taig_ros.testing.waiting import wait_for
from taig_ros.tools.supervisor import node_environment

pytestmark = pytest.mark.ros

REPO = Path(__file__).resolve().parents[2]
PACKAGE_FILES = ["package.xml", "setup.py", "setup.cfg", "README.md", "resource", "config",
                 "taig_core", "taig_interfaces_py", "taig_ros", "sim_robots", "cqi_learning"]
NODES = ["primitive_server", "executor", "interactive_manager"]


def _colcon() -> list[str]:
    if importlib.util.find_spec("colcon_core") is None:
        pytest.fail("colcon is not installed: install the dev extra (colcon-common-extensions) "
                    "— this CI step cannot run without it")
    return [sys.executable, "-m", "colcon"]


@pytest.fixture(scope="module")
def workspace(tmp_path_factory) -> Path:
    colcon = _colcon()
    ws = tmp_path_factory.mktemp("colcon_ws")
    src = ws / "src" / "taig_ros"
    src.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for name in PACKAGE_FILES:
        path = REPO / name
        if path.is_dir():
            shutil.copytree(path, src / name, ignore=ignore)
        elif path.exists():
            shutil.copy2(path, src / name)
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    result = subprocess.run([*colcon, "build", "--event-handlers", "console_direct-"],
                            cwd=ws, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, f"colcon build failed\n{result.stdout}\n{result.stderr}"
    return ws


def test_install_holds_the_node_executables(workspace):
    lib = workspace / "install" / "taig_ros" / "lib" / "taig_ros"
    for node in NODES:
        path = lib / node
        assert path.is_file(), f"{path} missing; have {sorted(p.name for p in lib.iterdir())}"
        assert os.access(path, os.X_OK)
    share = workspace / "install" / "taig_ros" / "share"
    assert (share / "taig_ros" / "package.xml").is_file()
    assert (share / "ament_index" / "resource_index" / "packages" / "taig_ros").is_file()


def test_an_installed_node_starts_and_stops_cleanly(workspace, tmp_path):
    install = workspace / "install" / "taig_ros"
    site = next((install / "lib").glob("python3*/site-packages"))
    env = node_environment(process_domain())
    env["PYTHONPATH"] = str(site)
    env["AMENT_PREFIX_PATH"] = str(install)
    where = subprocess.run([sys.executable, "-c", "import taig_ros; print(taig_ros.__file__)"],
                           env=env, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert where.stdout.strip().startswith(str(site)), where  # the installed copy, not the repo

    log_path = tmp_path / "primitive_server.log"
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(
            [str(install / "lib" / "taig_ros" / "primitive_server"), "--ros-args",
             "-p", "library:=taig_core:ExamplePrimitiveLibrary"],
            env=env, cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL)
        try:
            def serving() -> bool:
                text = log_path.read_text(errors="replace")
                assert "serving Example_Primitive_Library" in text or proc.poll() is None, text
                return "serving Example_Primitive_Library" in text

            wait_for(serving, 60.0, "the installed node to start")
            proc.send_signal(signal.SIGINT)
            code = proc.wait(timeout=20.0)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    assert code == 0, log_path.read_text(errors="replace")
