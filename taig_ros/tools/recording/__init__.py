"""Recording runs as MCAP (ROS 2 encoding) and reading them back.

:class:`~taig_ros.tools.recording.recorder.RunRecorder` writes one file per run;
:func:`~taig_ros.tools.recording.replay.read_timeline` reads one back, and ``taig replay`` prints it.
"""
