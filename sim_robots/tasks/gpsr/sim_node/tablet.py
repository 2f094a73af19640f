"""The robot's buttons (its profile's :class:`~sim_robots.robots.profiles.Buttons`: Pepper's
tablet, TIAGo's panel): ``tablet/show`` (the profile's ``show_topic``) offers buttons,
``tablet/touch`` (``press_topic``) presses one, and a press of an offered button is published on
``tablet/buttons`` (``pressed_topic``); any other press is refused.
"""
from __future__ import annotations

import json
from typing import Any

from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import guarded, publisher, subscription


class Tablet:
    """The robot's buttons (module doc)."""

    def __init__(self, state: HouseState) -> None:
        self.state = state
        self.shown: tuple[str, ...] = ()
        """The labels of the buttons shown now."""

    def setup(self, node: Any, rejections: Any) -> None:
        """Create the pressed-button publisher and the show and press subscriptions (refusals
        counted in ``rejections``)."""
        from std_msgs.msg import String  # deferred: see wiring

        names = self.state.topics
        self._string = String
        self.buttons_pub = publisher(node, names.buttons_pressed)
        subscription(node, names.buttons_show,
                     guarded(node, rejections, names.buttons_show, self.on_show))
        subscription(node, names.buttons_press,
                     guarded(node, rejections, names.buttons_press, self.on_touch))

    def on_show(self, text: str) -> None:
        """Show the buttons of a JSON list of labels; ValueError for anything else."""
        labels = json.loads(text)
        if not (isinstance(labels, list) and all(isinstance(b, str) and b.strip()
                                                 for b in labels)):
            raise ValueError("expected a JSON list of button labels (non-empty strings)")
        with self.state.lock:
            self.shown = tuple(b.strip() for b in labels)
        self.state.logger.info(f"buttons shown: {', '.join(self.shown) or 'nothing'}")

    def on_touch(self, text: str) -> None:
        """Publish the touched button's label; ValueError when it is not shown."""
        label = text.strip()
        with self.state.lock:
            shown = self.shown
        if label not in shown:
            raise ValueError(f"no button {label!r} is shown (shown: "
                             f"{', '.join(shown) or 'none'})")
        self.buttons_pub.publish(self._string(data=label))
