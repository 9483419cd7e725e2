"""Benchmarks: always against the tool a user would otherwise pick, same inputs, one run.

Run with ``pytest benches --benchmark-enable`` (they are not collected by ``pytest``).
"""
