"""Settings shared by every test.

Hypothesis draws its examples from a fixed seed (``derandomize``) and keeps no database, so a
run's cases depend only on the Hypothesis version, which the ``test`` extra pins: the suite sees
the same cases on every machine and every run.
"""

from __future__ import annotations

from hypothesis import settings

settings.register_profile("rrplane", derandomize=True, database=None)
settings.load_profile("rrplane")
