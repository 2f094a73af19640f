"""The inspector: a live web page over one executor and interactive manager.

:mod:`.node` (the ``inspector`` console script), :mod:`.ros_side` (the ROS node),
:mod:`.server` (the aiohttp app), :mod:`.state` (what the page shows, as data),
:mod:`.graphs` (graphs drawn from ``graph_dir``), ``static/`` (the page, no CDN).
"""
