"""`view`, `flythrough` and `bench render` (run in-process: they share the test process's GL context)."""

import math
from pathlib import Path

import cv2
import numpy as np

from ssa_sim.cli import main
from ssa_sim.render.flight_path import flight_path

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


def test_view_writes_image_and_mask(tmp_path: Path):
    out, mask = tmp_path / "f.png", tmp_path / "m.png"
    rc = main(
        [
            "view",
            str(WORLDS / "open_field.yaml"),
            "--pose",
            "0,0,2,0,0,0",
            "--out",
            str(out),
            "--mask",
            str(mask),
            "--sky",
            "overcast",
            "--seed",
            "2",
        ]
    )
    assert rc == 0
    img, m = cv2.imread(str(out)), cv2.imread(str(mask), cv2.IMREAD_GRAYSCALE)
    assert img.shape == (120, 160, 3) and m.shape == (120, 160)
    assert set(np.unique(m)) == {0, 255}
    assert (m[:60] == 255).all() and (m[60:] == 0).all()  # level at 2 m: horizon between rows 59 and 60
    assert not list(tmp_path.glob(".*tmp"))  # no temporary files left behind


def test_view_rejects_unknown_sky(tmp_path: Path, capsys):
    rc = main(
        [
            "view",
            str(WORLDS / "open_field.yaml"),
            "--pose",
            "0,0,2,0,0,0",
            "--out",
            str(tmp_path / "f.png"),
            "--sky",
            "purple",
        ]
    )
    assert rc == 2
    assert "unknown sky preset" in capsys.readouterr().err
    assert not (tmp_path / "f.png").exists()


def test_flythrough_writes_video_and_stills(tmp_path: Path):
    out = tmp_path / "fly"
    assert (
        main(["flythrough", str(WORLDS / "tudelft_campus.yaml"), "--out", str(out), "--seconds", "0.5"]) == 0
    )
    video = out / "flythrough.mp4"
    assert video.stat().st_size > 1000
    cap = cv2.VideoCapture(str(video))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    cap.release()
    assert n == 15
    assert len(list(out.glob("frame_*_mask.png"))) >= 2


def test_bench_render_prints_metric_line(capsys):
    rc = main(
        [
            "bench",
            "render",
            "--world",
            str(WORLDS / "tudelft_campus.yaml"),
            "--frames",
            "30",
            "--repeats",
            "2",
        ]
    )
    assert rc == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    name, value = last.split()
    assert name == "render_fps" and float(value) > 0


def test_flight_path_is_smooth_and_banked():
    poses = flight_path(8.0)
    assert len(poses) == 240
    pos = np.array([p[0] for p in poses])
    step = np.linalg.norm(np.diff(pos, axis=0), axis=1)
    assert np.allclose(step, 25.0 / 30.0, rtol=0.02)
    rolls = np.array([p[1] for p in poses])
    assert np.abs(rolls).max() > math.radians(5) and np.abs(rolls).max() < math.radians(60)


def test_bench_collide_prints_metric_line(capsys):
    assert main(["bench", "collide", "--queries", "500", "--repeats", "1"]) == 0
    name, value = capsys.readouterr().out.strip().splitlines()[-1].split()
    assert name == "collide_us" and float(value) > 0
