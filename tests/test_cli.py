import subprocess
import sys


def test_help_lists_commands():
    out = subprocess.run([sys.executable, "-m", "ssa_sim", "--help"], capture_output=True, text=True)
    assert out.returncode == 0
    assert "bench" in out.stdout
