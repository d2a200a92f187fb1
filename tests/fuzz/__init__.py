"""Adversarial acceptance suite of issue 10: every public entry point fuzzed with hypothesis.

The only acceptable outcomes of a call are a result whose arrays are all finite (and of the
documented shape), or an rrplane exception (MemoryError for memory-sized requests), within a
time bound. Every case runs in a worker subprocess (see :mod:`.harness`), so a hang, an abort or
a panic of one case is recorded as that case's failure and the rest still run.
"""
