"""Benchmarks that print figures (`clinic-app bench NAME`).

Each module here has `DESCRIPTION`, `add_arguments(parser)` and `run(args) -> int`, and prints
what it measured; speed and memory targets are checked here, never by timed tests.
"""
