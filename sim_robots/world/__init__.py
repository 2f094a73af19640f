"""The shared simulation: the PyBullet world, the robot bridge node, cameras and vision, speech, screens."""
