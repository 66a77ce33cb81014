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


def pytest_terminal_summary(terminalreporter):
    if not COUNTS:
        return
    total = sum(c["ok"] + c["rejected"] for c in COUNTS.values())
    terminalreporter.write_sep("-", f"fuzz: {total} generated inputs")
    for name, c in sorted(COUNTS.items()):
        terminalreporter.write_line(
            f"  {name:28s} {c['ok'] + c['rejected']:6d}  (loaded {c['ok']}, rejected {c['rejected']})"
        )
