"""The card matching game (thesis §4.1): shared task primitives, each robot's memory and library, the graph, the human partner."""
