"""Arena directories written by the tests."""
from __future__ import annotations

import shutil
from pathlib import Path

from sim_robots.tasks.gpsr.language.arena import XML_FILES, default_arena_dir

TINY = {
    "Locations.xml": """<rooms>
  <room name="garage"><location name="workbench" isBeacon="true" isPlacement="true"/>
    <location name="car" isBeacon="true"/></room>
  <room name="garden"><location name="shed" isPlacement="true"/></room>
</rooms>""",
    "Objects.xml": """<categories>
  <category name="tool" defaultLocation="workbench" room="garage">
    <object name="spatula"/><object name="hammer"/></category>
</categories>""",
    "Names.xml": "<names><name gender=\"male\">Zed</name><name gender=\"female\">Ada</name></names>",
    "Gestures.xml": "<gestures><gesture name=\"clapping\"/></gestures>",
    "Questions.xml": """<questions><question><q>What colour is the car?</q><a>Red.</a></question>
</questions>""",
}
"""A second, tiny arena: two rooms, three locations, one category, two objects."""


def write_arena(directory: Path, files: dict[str, str]) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (directory / name).write_text(text, encoding="utf-8")
    return directory


def copy_default(directory: Path) -> Path:
    """The default arena's five XML files, copied (to be spoiled by a test)."""
    directory.mkdir(parents=True, exist_ok=True)
    for name in XML_FILES:
        shutil.copy(default_arena_dir() / name, directory / name)
    return directory
