"""Build hook: a built wheel carries the commit it was built from (ssa_sim/_commit.txt), so results of a
non-editable install still name their commit (ssa_sim/provenance.py). Everything else is in pyproject.toml."""

import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithCommit(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads git at run time
        try:
            out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=Path(__file__).parent,
                                 capture_output=True, text=True, timeout=10, check=True)  # fmt: skip
            sha = out.stdout.strip()
        except (OSError, subprocess.SubprocessError):
            sha = ""
        target = Path(self.build_lib) / "ssa_sim" / "_commit.txt"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(sha + "\n", encoding="utf-8")


setup(cmdclass={"build_py": BuildPyWithCommit})
