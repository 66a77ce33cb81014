import os
import sys

from ssa_sim.cli import INTERRUPT_STATUSES, main

status = main()
if status in INTERRUPT_STATUSES:
    # Interrupted: results are already complete or removed; skip the interpreter's teardown (Dask's
    # atexit hooks, module finalisation: ~0.7 s) so the process ends within the scheduler's grace period.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
raise SystemExit(status)
