"""Environments of chapters 6-7: Robot Navigation (A and B), Vehicle Intersection, and Taxi features.

The dynamics of Robot Navigation and Vehicle Intersection live in the numba kernels of
:mod:`cqi_learning.envs.kernels` (the API for fast training loops); the gymnasium classes wrap
those kernels. Importing this package does not compile anything: numba compiles (or loads from
its cache) each kernel on first call.
"""
