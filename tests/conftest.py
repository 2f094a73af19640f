"""Suite-wide settings: DDS traffic stays on this machine, one ROS domain per test process."""
import os

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
# Fast DDS supports domain ids 0..232 on Linux; keep well inside and away from 0 (the default).
os.environ.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 150))
os.environ.setdefault("MPLBACKEND", "Agg")
