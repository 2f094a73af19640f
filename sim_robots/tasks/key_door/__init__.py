"""The key-door navigation task: a learned TAIG's moves on a simulated robot's base."""
