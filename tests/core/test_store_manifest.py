"""A graph directory's MANIFEST.yaml is not a graph: GraphStore neither lists, finds, loads nor
overwrites it (the thesis listings' directory holds one)."""
from __future__ import annotations

import pytest

from taig_core import Graph, GraphStore
from taig_core.errors import GraphNameError, GraphNotFoundError
from taig_core.store import NOT_GRAPHS


def test_manifest_is_not_a_graph(tmp_path):
    store = GraphStore(tmp_path)
    store.save("demo", Graph())
    (tmp_path / "MANIFEST.yaml").write_text("listings: []\n", encoding="utf-8")
    assert store.names() == ["demo"]
    for name in ("MANIFEST", "manifest", "MANIFEST.yaml"):
        assert not store.exists(name)
        with pytest.raises(GraphNotFoundError):
            store.load(name)
    with pytest.raises(GraphNameError, match="describes the graph directory"):
        store.save("MANIFEST", Graph())
    with pytest.raises(GraphNameError):
        store.save("manifest", Graph(), fmt="yaml")
    assert (tmp_path / "MANIFEST.yaml").read_text(encoding="utf-8") == "listings: []\n"
    store.save("manifest", Graph(), fmt="json")  # only the YAML manifest is reserved
    assert store.names() == ["demo", "manifest"]
    assert "manifest.yaml" in NOT_GRAPHS
