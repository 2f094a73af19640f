"""Two primitive servers in one namespace: a client follows the newest instance, and an older
one announcing itself again (as a server does when it sees the other) does not take it back."""
from __future__ import annotations

import pytest

from taig_interfaces_py import LibraryDescription, PrimitiveDescription

pytestmark = pytest.mark.ros


def _description(instance: str) -> LibraryDescription:
    return LibraryDescription(library="L", server="/twins/primitive_server", instance_id=instance,
                              primitives=(PrimitiveDescription(pid="a", kind="action", name="A"),))


def test_a_client_keeps_following_the_newest_of_two_servers(ros_context):
    from taig_ros.transport.endpoints import LeanNode
    from taig_ros.transport.remote_library import LibraryClient

    node = LeanNode("client", context=ros_context)
    try:
        client = LibraryClient(node, "/twins")
        client._on_description(_description("older"))  # noqa: SLF001 - as delivered
        client._on_description(_description("newer"))  # noqa: SLF001
        assert client.description.instance_id == "newer"
        client._on_description(_description("older"))  # noqa: SLF001 - it saw the newer one
        assert client.description.instance_id == "newer"
        client._on_description(_description("newest"))  # noqa: SLF001 - a restart: followed
        assert client.description.instance_id == "newest"
    finally:
        node.destroy_node()
