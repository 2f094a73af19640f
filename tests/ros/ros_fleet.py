"""Left for tests/ros/test_spin_thread.py (another engineer's) until it takes the
``ros_context`` fixture; the fleet helpers are :mod:`tests.fleet`. Delete then."""
from taig_ros.testing.context import process_domain as next_domain_id  # noqa: F401
