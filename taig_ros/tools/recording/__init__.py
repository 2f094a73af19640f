"""Reading recorded runs (MCAP, ROS 2 encoding) back: ``taig replay``.

:func:`~taig_ros.tools.recording.replay.read_timeline` reads one file; the files are written by
:class:`~taig_ros.nodes.recorder.RunRecorder`, a node component (the executor and the inspector
attach it).
"""
