"""taig_ros: the TAIG core adapted to ROS 2.

Layers, each importing only the ones below it (docs/architecture.md):

* :mod:`taig_ros.tools` — the supervisor and launch files, the inspector, recording and replay;
* :mod:`taig_ros.nodes` — the nodes, each with a ``main`` entry point: ``primitive_server``
  (serves one robot's library and memory), ``executor`` (runs graphs against a selected
  library) and ``interactive_manager`` (builds and runs graphs from dialogue);
* :mod:`taig_ros.transport` — typed endpoints and the proxy that lets ``taig_core`` run a
  library served by another node;
* :mod:`taig_ros.runtime` — process plumbing and spinning.
"""
