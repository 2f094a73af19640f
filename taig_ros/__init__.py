"""taig_ros: the TAIG core adapted to ROS 2.

Nodes (each with a ``main`` entry point): :mod:`.primitive_server` (serves one robot's library
and memory), :mod:`.executor_node` (runs graphs against a selected library) and
:mod:`.interactive_manager_node` (builds and runs graphs from dialogue). :mod:`.remote_library`
holds the proxy that lets ``taig_core`` run a library served by another node.
"""
