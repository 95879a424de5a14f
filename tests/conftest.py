"""Test-suite settings shared by every file.

Hypothesis runs derandomized (the same examples on every run, no example database), so that
`make test`, `make test-slow` and CI give one answer for one commit; set
SLOSHSHAPER_HYPOTHESIS=explore to draw fresh examples when hunting for new counterexamples.
"""

import os

from hypothesis import settings

settings.register_profile("repeatable", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("SLOSHSHAPER_HYPOTHESIS", "repeatable"))
