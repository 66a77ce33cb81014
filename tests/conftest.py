"""Session-wide hooks: the fuzz suite's input counts, summed over xdist workers (`make test` runs -n auto).

The count lives in tests/fuzz/fuzz_helpers.COUNTS of the process that ran the test. Under xdist each worker
hands its counts back through `workeroutput` (tests/fuzz/conftest.py) and the controller, which runs no
test, sums them here; without xdist this process's own COUNTS are printed.
"""

from __future__ import annotations

import sys

import pytest

_KEY = pytest.StashKey[dict]()


def _merge(into: dict, counts: dict) -> None:
    for name, c in counts.items():
        t = into.setdefault(name, {"ok": 0, "rejected": 0})
        t["ok"] += c["ok"]
        t["rejected"] += c["rejected"]


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    counts = getattr(node, "workeroutput", {}).get("fuzz_counts")
    if counts:
        _merge(node.config.stash.setdefault(_KEY, {}), counts)


def pytest_terminal_summary(terminalreporter, config):
    counts = dict(config.stash.get(_KEY, {}))
    helpers = sys.modules.get("fuzz_helpers")
    if helpers is not None and not hasattr(config, "workerinput"):
        _merge(counts, helpers.COUNTS)
    if not counts:
        return
    total = sum(c["ok"] + c["rejected"] for c in counts.values())
    terminalreporter.write_sep("-", f"fuzz: {total} generated inputs")
    for name, c in sorted(counts.items()):
        terminalreporter.write_line(
            f"  {name:28s} {c['ok'] + c['rejected']:6d}  (loaded {c['ok']}, rejected {c['rejected']})"
        )
