"""The small error hierarchy of ssa_sim.

`InputError` (and its subclasses) is what bad user input raises: the CLI prints its one-line message and
exits with status 2, without a traceback. Everything else is a bug or a simulator failure.
"""

from __future__ import annotations

from pathlib import Path


class SsaError(Exception):
    """Base class of every error ssa_sim raises on purpose."""


class InputError(SsaError):
    """Bad input from a file or the command line: reported as one line, exit status 2.

    `source` names the file (or `--option`), `field` the offending key path (e.g. `boxes[3].height`).
    """

    def __init__(self, source: str | Path | None, field: str | None, message: str):
        self.source = str(source) if source is not None else None
        self.field = field
        self.message = message
        super().__init__(self.one_line())

    def one_line(self) -> str:
        parts = [p for p in (self.source, self.field) if p]
        where = ": ".join(parts)
        return f"{where}: {self.message}" if where else self.message


class ConfigError(InputError):
    """A configuration file (experiment, world, vehicle, sweep, tree training) is malformed."""


class ModelFileError(InputError):
    """A trained model file (decision tree JSON) is missing or malformed."""


class SimulationError(SsaError):
    """The simulation could not go on (e.g. JSBSim refused a command)."""


class DivergedError(SimulationError):
    """The vehicle state became non-finite or left the physical envelope."""


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived (ssa_sim.atomic.install_signal_handlers): unwinds like Ctrl-C, so atomic
    folders are removed on the way out; the CLI exits with 128 + `signum` (130 / 143)."""

    def __init__(self, signum: int):
        self.signum = int(signum)
        super().__init__(self.signal_name(self.signum))

    @staticmethod
    def signal_name(signum: int) -> str:
        import signal

        try:
            return signal.Signals(signum).name
        except ValueError:
            return f"signal {signum}"
