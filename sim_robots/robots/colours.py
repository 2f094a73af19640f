"""The colours the procedural models are painted in (RGBA)."""

WHITE = (0.95, 0.95, 0.95, 1.0)
LIGHT = (0.85, 0.86, 0.88, 1.0)
DARK = (0.15, 0.15, 0.17, 1.0)
BLACK = (0.02, 0.02, 0.02, 1.0)
RED = (0.7, 0.1, 0.1, 1.0)
SCREEN = (0.1, 0.2, 0.35, 1.0)
