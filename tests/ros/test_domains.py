"""The ROS domains the project picks by itself stay where DDS's ports are safe on Linux."""
from __future__ import annotations

from taig_ros.runtime import SAFE_DOMAINS, choose_domain, domain_for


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
