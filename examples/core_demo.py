"""The core demo (`make demo` until the simulated robots land).

1. The thesis's Appendix B QuickStart, as printed there.
2. A graph taught through the Interactive Manager from a scripted dialogue (Figure 5.4, with the
   Figure 5.2 primitives on a fake turntable robot), saved, reloaded and run.
3. Each learned graph's listing and rendered picture written to out/.
"""
from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sim_robots.tasks.search_and_deliver.library import (  # noqa: E402
    FakeRobot,
    SearchAndDeliverLibrary,
    SearchAndDeliverMemory,
)
from taig_core import (  # noqa: E402
    DefaultMemory,
    ExamplePrimitiveLibrary,
    InteractiveManager,
    Manager,
    TraceRecorder,
    dot_available,
    graph_to_listing,
    render_graph,
)

OUT = ROOT / "out"
DIALOGUE = [
    "Pepper, what time is it?", "Move forward one meter.",
    "I will teach you to spin_search", "Yes", "While not person found", "Yes",
    "Rotate left 0.78 radians", "Yes", "If human is visible", "Yes", "Mark person found", "Yes",
    "ELSE", "Yes", 'Say "No one is in front of me."', "Yes", "End if", "Yes", "End loop", "Yes",
    "Done Learning", "I will teach you to find me and remind me of a meeting", "Yes",
    "Run spin search", "Yes", "State meeting time", "Yes", "Done learning",
    "show me find me and remind me of a meeting",
]


def banner(text: str) -> None:
    print(f"\n=== {text} " + "=" * max(0, 70 - len(text)))


def quickstart(workdir: Path) -> None:
    banner("Appendix B QuickStart")
    COUNT, HOW_COOL = "count", "how cool is TAIG?"
    m = Manager(memory=DefaultMemory(), library=ExamplePrimitiveLibrary(), ig_dir=workdir)
    m.create_new_ig()
    m.ig.add_action("fun_set", args=[COUNT, 5])
    m.ig.add_action("fun_set", args=[HOW_COOL, "So awesome and cool."])
    m.ig.add_if("less", args=[COUNT, 10])
    m.ig.add_action("print_args", args=["The count is less than %d", 10])
    m.ig.add_else()
    m.ig.add_action("print_args", args=["The count is NOT less than %d", 10])
    m.ig.add_end_if()
    m.ig.add_action("fun_get", args=[HOW_COOL])
    m.save_ig("graph.ig")
    m.load_ig("graph.ig")
    result = m.run()
    print(f"-> {result.outcome.value} in {result.steps} steps")


def dialogue(workdir: Path) -> int:
    banner("Teaching by dialogue (thesis Figure 5.4)")
    robot = FakeRobot(person_bearing=2.0, fov=0.5)
    im = InteractiveManager(library=SearchAndDeliverLibrary(), memory=SearchAndDeliverMemory(robot),
                            ig_dir=workdir / "graphs", poll_period=0.01)
    print(f"P: {im.start_message()}")
    for line in DIALOGUE:
        print(f"H: {line}\nP: {im.parse_input_text(line)}")

    banner("Reload the saved graph in a fresh manager and run it")
    robot = FakeRobot(person_bearing=2.0, fov=0.5)
    trace = TraceRecorder()
    fresh = Manager(library=SearchAndDeliverLibrary(), memory=SearchAndDeliverMemory(robot),
                    ig_dir=workdir / "graphs", observers=[trace], poll_period=0.01)
    graph = fresh.load_ig("find_me_and_remind_me_of_a_meeting")
    result = fresh.run(graph)
    print(f"-> {result.outcome.value} after {result.steps} steps; the robot turned to "
          f"{robot.heading:.2f} rad and said: {robot.said[-1]!r}")

    banner("Listings and pictures in out/")
    OUT.mkdir(exist_ok=True)
    for name in fresh.store.names():
        g = fresh.store.load(name)
        listing = OUT / f"{name}.listing"
        listing.write_text(graph_to_listing(g))
        print(graph_to_listing(g))
        picture = OUT / (f"{name}.svg" if dot_available() else f"{name}.dot")
        render_graph(g, picture, fresh.library)
        if dot_available():
            render_graph(g, OUT / f"{name}.png", fresh.library)
        print(f"wrote {listing.relative_to(ROOT)} and {picture.relative_to(ROOT)}")
    (OUT / "find_me_trace.txt").write_text(trace.format() + "\n")
    return 0 if result.ok else 1


def main() -> int:
    workdir = Path(tempfile.mkdtemp(prefix="taig-demo-"))
    try:
        quickstart(workdir)
        return dialogue(workdir)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
