"""The ROS domains the project picks by itself stay where DDS's ports are safe on Linux, and a
test process has one."""
from __future__ import annotations

import os

import pytest

from taig_ros.runtime import SAFE_DOMAINS, choose_domain, domain_for
from taig_ros.testing.context import process_domain, ros_context


def test_every_picked_domain_keeps_dds_ports_below_the_ephemeral_range():
    picked = {domain_for(seed) for seed in range(5000)}
    assert picked == set(SAFE_DOMAINS)  # all of them are used, so fleets rarely meet
    assert min(picked) >= 10 and max(picked) <= 101
    assert 7400 + 250 * max(picked) < 32768  # the discovery port of the highest one


def test_a_given_domain_wins_and_a_picked_one_is_written_back():
    given = {"ROS_DOMAIN_ID": "3"}
    assert choose_domain(given) == 3 and given == {"ROS_DOMAIN_ID": "3"}
    env: dict[str, str] = {}
    picked = choose_domain(env)
    assert picked in SAFE_DOMAINS and env == {"ROS_DOMAIN_ID": str(picked)}


@pytest.mark.ros
def test_a_test_process_has_one_domain_and_its_contexts_use_it():
    assert process_domain() == int(os.environ["ROS_DOMAIN_ID"])  # set by tests/conftest.py
    with ros_context() as context:
        assert context.ok() and context.get_domain_id() == process_domain()
    assert not context.ok()  # shut down on leaving


@pytest.mark.ros
def test_the_ros_context_fixture_is_a_live_context_in_the_process_domain(ros_context):
    assert ros_context.ok() and ros_context.get_domain_id() == process_domain()
