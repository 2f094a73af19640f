"""Fixtures for tests and benchmarks of the TAIG nodes: fake robots with primitive libraries."""
