"""Build hook for a non-editable install (`pip install .`): the wheel carries the shipped worlds,
aircraft and experiment files (ssa_sim/_data/, found by ssa_sim.config.DATA_ROOT) and the commit it was
built from (ssa_sim/_commit.txt, read by ssa_sim/provenance.py). Everything else is in pyproject.toml."""

import shutil
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
# What a run may name relative to the checkout: the YAML and JSBSim files, not the research scripts.
DATA_DIRS = ("worlds", "aircraft", "experiments")
DATA_SUFFIXES = (".yaml", ".yml", ".xml", ".json")


class BuildPyWithCommit(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the checkout and git at run time
        data = Path(self.build_lib) / "ssa_sim" / "_data"
        for name in DATA_DIRS:
            for src in sorted((HERE / name).rglob("*")):
                if src.is_file() and src.suffix in DATA_SUFFIXES:
                    dst = data / src.relative_to(HERE)
                    dst.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(src, dst)
        try:
            out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=HERE,
                                 capture_output=True, text=True, timeout=10, check=True)  # fmt: skip
            sha = out.stdout.strip()
        except (OSError, subprocess.SubprocessError):
            sha = ""
        target = Path(self.build_lib) / "ssa_sim" / "_commit.txt"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(sha + "\n", encoding="utf-8")


setup(cmdclass={"build_py": BuildPyWithCommit})
