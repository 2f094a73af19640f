"""The GPSR language tests; arenas.py holds the arenas they write."""
