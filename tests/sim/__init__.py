"""The simulation tests; game_stack.py holds the matching game's node stack."""
