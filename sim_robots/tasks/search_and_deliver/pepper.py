"""The simulated Pepper-like robot behind the search-and-deliver primitives (thesis §5.2).

:mod:`sim_robots.tasks.search_and_deliver.library` holds Figure 5.2's primitives; they talk to
``memory.robot``. Here that robot is the simulated Pepper-like robot over ROS: it turns and
drives with ``cmd_vel``, speaks on ``speech``, and decides "a human is visible" from its camera
image (a person-sized blob of the shirt colour configured in ``config/sim/teach_room.yaml``).
"""
from __future__ import annotations

from sim_robots.tasks.matching_game.pepper import PepperMemory
from sim_robots.tasks.search_and_deliver.library import SearchAndDeliverMemory
from sim_robots.world.config import load_yaml, resolve_config
from sim_robots.world.vision import detect_colour_blob
from taig_core import SetupContext

TURN_RATE = 0.8
"""rad/s while rotating in place."""
SPEED = 0.4
"""m/s while driving forward."""


class SimPepperBody:
    """The robot interface of the search-and-deliver library, on the simulated Pepper."""

    def __init__(self, pepper: PepperMemory, shirt_rgb: tuple[float, float, float],
                 min_fraction: float = 0.004) -> None:
        self.pepper = pepper
        self.shirt_rgb = shirt_rgb
        self.min_fraction = min_fraction

    def _settle(self) -> None:
        # Wait for an image taken after the motion stopped.
        self.pepper.latest_frame(newer_than=self.pepper.now() + 0.1)

    def rotate(self, direction: str, radians: float) -> None:
        """Turn in place (left = counter-clockwise)."""
        if radians < 0 or radians > 6.3:
            raise ValueError(f"rotate takes 0..6.3 radians, got {radians}")
        sign = 1.0 if direction == "left" else -1.0
        self.pepper.drive_for(radians / TURN_RATE, wz=sign * TURN_RATE)
        self._settle()

    def move_forward(self, meters: float) -> None:
        """Drive straight ahead."""
        if meters < 0 or meters > 5:
            raise ValueError(f"move_forward takes 0..5 meters, got {meters}")
        self.pepper.drive_for(meters / SPEED, vx=SPEED)
        self._settle()

    def say(self, text: str) -> None:
        """Speak."""
        self.pepper.speak(text)

    def human_visible(self) -> bool:
        """True when the camera image shows the person's shirt, large enough to be a person."""
        frame = self.pepper.latest_frame()
        return detect_colour_blob(frame, self.shirt_rgb, self.min_fraction) is not None


class PepperSearchMemory(SearchAndDeliverMemory):
    """Memory of the teaching demo: the search state plus the simulated Pepper over ROS."""

    def __init__(self, *, room: str = "teach_room", meeting_time: str | None = None) -> None:
        config = load_yaml(resolve_config(room))
        shirt = tuple(config.get("person", {}).get("shirt_rgba", (0.85, 0.1, 0.1, 1.0)))[:3]
        self.pepper = PepperMemory()
        super().__init__(robot=SimPepperBody(self.pepper, shirt),
                         meeting_time=meeting_time or str(config.get("meeting_time", "3 pm")))

    def setup(self, context: SetupContext) -> None:
        """Set up the Pepper memory it drives (subscriptions on the host's node)."""
        self.pepper.setup(context)

    def shutdown(self) -> None:
        """Shut down the Pepper memory."""
        self.pepper.shutdown()

    def memory_name(self) -> str:
        return "Pepper_Search_Memory"
