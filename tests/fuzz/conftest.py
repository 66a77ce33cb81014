"""Hypothesis profiles of the fuzz suite and the count of generated inputs per boundary.

ci (default): derandomised (the same inputs every run), bounded examples, no example database (nothing
written into the checkout), no deadline (a loader may build geometry). nightly: HYPOTHESIS_PROFILE=nightly,
random inputs, NIGHTLY_FACTOR x the examples.
"""

from __future__ import annotations

from fuzz_helpers import COUNTS, PROFILE
from hypothesis import HealthCheck, settings

_COMMON = dict(deadline=None, database=None, print_blob=True,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                      HealthCheck.data_too_large, HealthCheck.filter_too_much])  # fmt: skip
settings.register_profile("ci", derandomize=True, **_COMMON)
settings.register_profile("nightly", derandomize=False, **_COMMON)
settings.load_profile(PROFILE)


def pytest_sessionfinish(session):
    # Under xdist: hand this worker's counts to the controller (tests/conftest.py prints the sum).
    out = getattr(session.config, "workeroutput", None)
    if out is not None:
        out["fuzz_counts"] = COUNTS
