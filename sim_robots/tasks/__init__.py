"""The tasks the simulated robots perform: the matching game, search-and-deliver, GPSR."""
