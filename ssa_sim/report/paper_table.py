"""The paper's table of simulation results (sections 4.2.2 and 4.3.2) beside what our runs gave.

    python -m ssa_sim.report.paper_table RESULTS_DIR [RESULTS_DIR ...]

reads every `summary.json` below the given folders, groups them by (vehicle, condition, mission, control)
and prints a Markdown table: crashes per run, mean and std of the height, climbs, with the number of
seeds per cell. Control runs are those whose waypoints are all at the same height above 100 m.
"""

from __future__ import annotations

import argparse
import json
import statistics
from collections import defaultdict
from pathlib import Path

# (vehicle, condition, path) -> the paper's numbers, as text.
PAPER = {
    ("helicopter", "with_state", "simple"): "0 crashes",
    ("helicopter", "with_state", "complex"): "0 crashes",
    ("helicopter", "with_state", "control 250 m"): "h = 249.3 m, σ 0.38",
    ("helicopter", "no_state", "simple"): "0 crashes (more climbing)",
    ("helicopter", "no_state", "complex"): "0 crashes (more climbing)",
    ("helicopter", "no_state", "control 250 m"): "h = 305.6 m, σ 29.7",
    ("fixed_wing", "no_state", "simple"): "2 crashes (θ_r > θ_max)",
    ("fixed_wing", "no_state", "complex"): "1 crash (θ_r > θ_max)",
    ("fixed_wing", "no_state", "control 250 m"): "h = 252.3 m, σ 0.70",
}
ORDER = list(PAPER)


def cell_of(summary: dict, config: dict | None) -> tuple[str, str, str]:
    path = summary.get("mission", "inline")
    if config is not None:
        m = config.get("mission", {})
        heights = {w.get("height_m") for w in m.get("waypoints", [])}
        if m.get("all_heights_m") is not None and m["all_heights_m"] >= 100:
            path = f"control {m['all_heights_m']:g} m"
        elif len(heights) == 1 and None not in heights and next(iter(heights)) >= 100:
            path = f"control {next(iter(heights)):g} m"
    return summary["vehicle"], summary["condition"], path


def collect(folders: list[Path]) -> dict[tuple[str, str, str], list[dict]]:
    cells: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    for folder in folders:
        for sp in sorted(Path(folder).rglob("summary.json")):
            s = json.loads(sp.read_text())
            cfg_path = sp.parent / "config.yaml"
            cfg = None
            if cfg_path.is_file():
                import yaml

                cfg = yaml.safe_load(cfg_path.read_text())
            cells[cell_of(s, cfg)].append(s)
    return cells


def _mean(xs: list[float]) -> float:
    return statistics.fmean(xs) if xs else float("nan")


def markdown(cells: dict[tuple[str, str, str], list[dict]]) -> str:
    lines = [
        "| vehicle | condition | path | paper | runs (seeds) | crashes per run | mean height (m) | σ(h) (m) | climbs per run | completed | sim time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    keys = [k for k in ORDER if k in cells] + sorted(k for k in cells if k not in PAPER)
    for k in keys:
        runs = cells[k]
        seeds = sorted({r["seed"] for r in runs})
        crashes = [r["crashes"] for r in runs]
        lines.append(
            f"| {k[0]} | {k[1]} | {k[2]} | {PAPER.get(k, '')} | {len(runs)} ({', '.join(map(str, seeds))}) | "
            f"{_mean(crashes):.1f} ({', '.join(map(str, crashes))}) | "
            f"{_mean([r['height_mean_m'] for r in runs]):.1f} | {_mean([r['height_std_m'] for r in runs]):.2f} | "
            f"{_mean([r['climbs'] for r in runs]):.0f} | {sum(bool(r['completed']) for r in runs)}/{len(runs)} | "
            f"{_mean([r['sim_time_s'] for r in runs]):.0f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    args = ap.parse_args(argv)
    print(markdown(collect(args.folders)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
