"""The robot's tablet: ``tablet/show`` puts buttons on it, ``tablet/touch`` touches one, and a
touch of a shown button is published on ``tablet/buttons``; any other touch is refused.
"""
from __future__ import annotations

import json
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import guarded, publisher, subscription


class Tablet:
    """The tablet's buttons (module doc)."""

    def __init__(self, state: HouseState) -> None:
        self.state = state
        self.shown: tuple[str, ...] = ()
        """The labels of the buttons shown now."""

    def setup(self, node: Any, rejections: Any) -> None:
        """Create the ``tablet/buttons`` publisher and the ``tablet/show`` and ``tablet/touch``
        subscriptions (refusals counted in ``rejections``)."""
        from std_msgs.msg import String  # deferred: see wiring

        self._string = String
        self.buttons_pub = publisher(node, topics.TABLET_BUTTONS)
        subscription(node, topics.TABLET_SHOW,
                     guarded(node, rejections, topics.TABLET_SHOW, self.on_show))
        subscription(node, topics.TABLET_TOUCH,
                     guarded(node, rejections, topics.TABLET_TOUCH, self.on_touch))

    def on_show(self, text: str) -> None:
        """Show the buttons of a JSON list of labels; ValueError for anything else."""
        labels = json.loads(text)
        if not (isinstance(labels, list) and all(isinstance(b, str) and b.strip()
                                                 for b in labels)):
            raise ValueError("expected a JSON list of button labels (non-empty strings)")
        with self.state.lock:
            self.shown = tuple(b.strip() for b in labels)
        self.state.logger.info(f"tablet shows: {', '.join(self.shown) or 'nothing'}")

    def on_touch(self, text: str) -> None:
        """Publish the touched button's label; ValueError when it is not shown."""
        label = text.strip()
        with self.state.lock:
            shown = self.shown
        if label not in shown:
            raise ValueError(f"no button {label!r} is shown (shown: "
                             f"{', '.join(shown) or 'none'})")
        self.buttons_pub.publish(self._string(data=label))
