"""The inspector and recording tests; fake_node.py stands in for the inspector's node."""
