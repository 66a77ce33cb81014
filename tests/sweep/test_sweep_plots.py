"""Sweep plots: nothing clipped, print resolution, the --figures formats beside the PNG."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest
from PIL import Image
from sweep_helpers import TOY, cli

from ssa_sim.sweep import plots


def _cells(tmp_path: Path, n: int):
    cells = []
    for k in range(n):
        d = tmp_path / f"run{k}"
        d.mkdir()
        (d / "trajectory.csv").write_text("time_s,x_m,y_m,z_m\n0,0,0,10\n1,5,0,12\n2,9,1,11\n")
        (d / "config.yaml").write_text("{}\n")
        cells.append(SimpleNamespace(cell=f"helicopter-with_state-simple{k}", run_dirs=[d], seeds=[0],
                                     levels={"vehicle": "helicopter", "path": f"p{k}"}))  # fmt: skip
    return cells


def clipped_texts(fig) -> list[str]:
    """The visible texts of `fig` that reach outside the figure (clipped in the saved file)."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    box = fig.bbox
    out = []
    for t in fig.findobj(lambda a: hasattr(a, "get_text") and hasattr(a, "get_window_extent")):
        if not t.get_visible() or not t.get_text().strip():
            continue
        e = t.get_window_extent(r)
        if e.x0 < box.x0 - 0.5 or e.x1 > box.x1 + 0.5 or e.y0 < box.y0 - 0.5 or e.y1 > box.y1 + 0.5:
            out.append(t.get_text())
    return out


@pytest.fixture
def captured(monkeypatch):
    """The figures the sweep plots save (kept open), instead of writing them."""
    figs = []
    monkeypatch.setattr(plots, "save_figure", lambda fig, path, formats=("png",): figs.append(fig) or [path],
                        raising=False)  # fmt: skip
    return figs


@pytest.mark.parametrize("n", [1, 2, 8])
def test_heights_title_is_not_clipped(tmp_path, captured, n):
    plots.plot_heights(tmp_path / "heights.png", _cells(tmp_path, n))
    assert len(captured) == 1
    assert clipped_texts(captured[0]) == []


def test_figures_at_200_dpi_with_pdf_and_svg_beside(tmp_path):
    cells = _cells(tmp_path, 2)
    out = tmp_path / "plots"
    plots.plot_heights(out / "heights.png", cells, formats=("png", "pdf", "svg"))
    written = plots.plot_tracks_by_condition(out, ["vehicle", "path"], cells, formats=("png", "pdf"))
    assert sorted(p.name for p in out.iterdir()) == [
        "heights.pdf", "heights.png", "heights.svg", "tracks_helicopter.pdf", "tracks_helicopter.png",
    ]  # fmt: skip
    assert sorted(p.name for p in written) == ["tracks_helicopter.pdf", "tracks_helicopter.png"]
    for name in ("heights.png", "tracks_helicopter.png"):
        with Image.open(out / name) as im:
            assert min(im.info["dpi"]) >= 199.5 and im.width >= 1000, (name, im.info.get("dpi"), im.size)
    assert (out / "heights.pdf").read_bytes()[:5] == b"%PDF-"
    assert b"<svg" in (out / "heights.svg").read_bytes()[:1000]


SWEEP = """
    name: figs
    base: base.yaml
    seeds: [0]
    grid:
      vehicle: {helicopter: {vehicle: helicopter}}
      path: {simple: {path: simple}}
"""


def test_sweep_figures_flag_writes_pdf_beside_the_png(toy_files, tmp_path):
    out = tmp_path / "out"
    res = cli("sweep", str(toy_files(SWEEP)), "--out", str(out), "--workers", "1", "--backend", TOY,
              "--no-progress", "--figures", "pdf", timeout=300)  # fmt: skip
    assert res.returncode == 0, res.stderr
    names = {p.name for p in (out / "plots").iterdir()}
    assert {"heights.png", "heights.pdf", "tracks_helicopter.png", "tracks_helicopter.pdf"} <= names, names


def test_sweep_bad_figures_exit_2_one_line(toy_files, tmp_path):
    out = tmp_path / "out"
    res = cli("sweep", str(toy_files(SWEEP)), "--out", str(out), "--backend", TOY, "--figures", "gif")
    assert res.returncode == 2, res.stderr
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and "--figures" in err[0] and "gif" in err[0], res.stderr
    assert not out.exists()
