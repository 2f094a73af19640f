"""Suite-wide settings: DDS traffic stays on this machine, one ROS domain per test process."""
import os

from taig_ros.runtime import choose_domain

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
choose_domain()  # one per test process (the given ROS_DOMAIN_ID wins)
os.environ.setdefault("MPLBACKEND", "Agg")
