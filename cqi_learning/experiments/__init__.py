"""Experiments of chapters 7–8: trials, grid searches (Appendix D), reproductions, plots."""
