"""The packaging tells the truth: setup.py lists only files that exist, and package.xml declares
every third-party package our runtime code imports (a rosdep key, or a ``pip:`` line for a
package rosdep has no usable key for)."""
from __future__ import annotations

import ast
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from unittest import mock

import pytest

ROOT = Path(__file__).resolve().parent.parent
OUR_PACKAGES = ("taig_core", "taig_interfaces_py", "taig_ros", "sim_robots", "cqi_learning")

# Import name -> what package.xml declares for it: an <exec_depend> key, or "pip:<name>" for a
# package listed on a "pip: <name>" line of package.xml's comment (no usable rosdep key).
IMPORT_KEYS = {
    # ROS 2 packages
    "rclpy": "rclpy",
    "ament_index_python": "ament_index_python",
    "builtin_interfaces": "builtin_interfaces",
    "std_msgs": "std_msgs",
    "sensor_msgs": "sensor_msgs",
    "geometry_msgs": "geometry_msgs",
    "nav_msgs": "nav_msgs",
    "std_srvs": "std_srvs",
    "rcl_interfaces": "rcl_interfaces",
    "rosgraph_msgs": "rosgraph_msgs",
    # Python packages with a rosdep key
    "yaml": "python3-yaml",
    "numpy": "python3-numpy",
    "PIL": "python3-pil",
    "scipy": "python3-scipy",
    "networkx": "python3-networkx",
    "lark": "python3-lark-parser",
    "defusedxml": "python3-defusedxml",
    "pybullet": "python3-pybullet-pip",
    "aiohttp": "python3-aiohttp",
    "sklearn": "python3-sklearn",
    "matplotlib": "python3-matplotlib",
    "tqdm": "python3-tqdm",
    # Python packages from pip
    "mcap": "pip:mcap",
    "mcap_ros2": "pip:mcap-ros2-support",
    "zstandard": "pip:zstandard",
    "lz4": "pip:lz4",
    "gymnasium": "pip:gymnasium",
    "Box2D": "pip:Box2D",
    "numba": "pip:numba",
    "ray": "pip:ray",
    "threadpoolctl": "pip:threadpoolctl",
    "pocketsphinx": "pip:pocketsphinx",
    "webrtcvad": "pip:webrtcvad-wheels",
}


def third_party_imports() -> dict[str, set[str]]:
    """Top-level names of the modules our runtime packages import that are neither the
    standard library's nor ours, each with the files that import it."""
    found: dict[str, set[str]] = {}
    stdlib = set(sys.stdlib_module_names)
    for package in OUR_PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    continue
                for name in names:
                    top = name.split(".")[0]
                    if top in OUR_PACKAGES or top in stdlib or top == "__future__":
                        continue
                    found.setdefault(top, set()).add(str(path.relative_to(ROOT)))
    return found


def declared() -> set[str]:
    """What package.xml declares: its <exec_depend> keys and "pip:<name>" for each pip line."""
    text = (ROOT / "package.xml").read_text(encoding="utf-8")
    keys = {element.text.strip() for element in ET.fromstring(text).iter("exec_depend")}
    pip = {f"pip:{name}" for name in re.findall(r"^\s*pip:\s*(\S+)", text, re.M)}
    return keys | pip


def test_every_third_party_import_has_a_package_xml_entry():
    imports = third_party_imports()
    unknown = {name: sorted(files) for name, files in imports.items() if name not in IMPORT_KEYS}
    assert not unknown, (f"imports with no entry in IMPORT_KEYS (add the rosdep key to package.xml, "
                         f"or a 'pip: <name>' line when rosdep has none): {unknown}")
    missing = {name: IMPORT_KEYS[name] for name in imports if IMPORT_KEYS[name] not in declared()}
    assert not missing, f"package.xml does not declare: {missing}"


def test_the_import_table_names_only_what_is_imported():
    stale = sorted(set(IMPORT_KEYS) - set(third_party_imports()))
    assert not stale, f"IMPORT_KEYS lists packages nothing imports any more: {stale}"


def test_package_xml_has_no_undeclared_pip_lines():
    pip = {key for key in declared() if key.startswith("pip:")}
    assert pip <= set(IMPORT_KEYS.values()), f"pip lines with no import: {pip - set(IMPORT_KEYS.values())}"


@pytest.fixture
def setup_kwargs(monkeypatch):
    """The keyword arguments setup.py passes to setuptools.setup (nothing is built)."""
    monkeypatch.chdir(ROOT)
    source = (ROOT / "setup.py").read_text(encoding="utf-8")
    with mock.patch("setuptools.setup") as setup:
        exec(compile(source, str(ROOT / "setup.py"), "exec"), {"__name__": "__main__"})
    assert setup.call_count == 1
    return setup.call_args.kwargs


def test_every_package_data_glob_matches_a_file(setup_kwargs):
    empty = [f"{package}: {pattern}"
             for package, patterns in setup_kwargs["package_data"].items()
             for pattern in patterns
             if not any(path.is_file() for path in (ROOT / package).glob(pattern))]
    assert not empty, f"package_data globs that match no file: {empty}"


def test_every_data_file_exists(setup_kwargs):
    files = [name for _, names in setup_kwargs["data_files"] for name in names]
    assert files, "setup.py lists no data files"
    missing = [name for name in files if not (ROOT / name).is_file()]
    assert not missing, f"data_files that do not exist: {missing}"
