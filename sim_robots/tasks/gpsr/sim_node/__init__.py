"""gpsr_sim: the simulated house as a ROS node, one module per concern."""
