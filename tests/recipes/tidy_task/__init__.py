"""A tiny task, written by following docs/recipes.md, *A new task*: tidy the floor into a box."""
