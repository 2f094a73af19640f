"""A minimal fourth robot, written by following docs/recipes.md, *A new robot* (for the tests)."""
