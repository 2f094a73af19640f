"""Regression tests of issue 19 (hostile input and faults): one file per numbered item. (The
``frame_parser`` fixture they share is tests/conftest.py's; the fleet helpers are
:mod:`tests.fleet`.)"""
