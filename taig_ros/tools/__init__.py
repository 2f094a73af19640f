"""Tools around the nodes: the launcher (supervisor, launch files), the inspector, recording and replay."""
