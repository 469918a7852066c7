"""Convergence of R_ice in the DEM step, the window size and the run length (issue 6).

Runs the default case (KCS, Fr 0.12, C 0.6, h 0.02 m, waves, 40 s) and three variants, each
changing one numerical parameter: the DEM step halved, the window doubled (inlet distance ahead
of the bow, outlet distance behind the stern and route width), and the run length doubled.
Each variant's R_ice should differ from the baseline by less than their combined 95 % interval.
Writes ``convergence.json`` and ``convergence.png`` into the output folder.

    python validation/convergence.py [--out runs/convergence] [--duration 40]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from variants import compare_with_baseline, plot_variants, run_variants

from floeflow.case import load_case
from floeflow.run.setup import resolve_case


def variants(duration_s: float) -> dict[str, list[str]]:
    base = load_case(None, [f"run.duration={duration_s}"])
    setup = resolve_case(base)
    ahead, behind = setup.case.window.ahead, setup.case.window.behind  # resolved [m]
    assert ahead is not None and behind is not None
    width = base.ice.field_width
    common = [f"run.transient={setup.transient_s}"]
    return {
        "baseline": [f"run.duration={duration_s}", *common],
        "dt / 2": [f"run.duration={duration_s}", f"run.dt={setup.dt_s / 2}", *common],
        "window x 2": [
            f"window.ahead={2 * ahead}",
            f"window.behind={2 * behind}",
            f"ice.field_width={2 * width}",
            # the bow meets the ice later by ahead / U: keep the same averaging length
            f"run.transient={setup.transient_s + setup.bow_entry_s}",
            f"run.duration={duration_s + setup.bow_entry_s}",
        ],
        "duration x 2": [f"run.duration={2 * duration_s}", *common],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path("runs/convergence"))
    parser.add_argument("--duration", type=float, default=40.0)
    args = parser.parse_args()
    results = run_variants(variants(args.duration), args.out)
    table = compare_with_baseline(results)
    for name, summary in results.items():
        table[name]["dem_dt_s"] = summary["dem_dt_s"]
    (args.out / "convergence.json").write_text(json.dumps(table, indent=2) + "\n")
    plot_variants(
        results,
        args.out / "convergence.png",
        title="R_ice convergence: Fr 0.12, C 0.6, h 0.02 m, waves",
        ylabel="R_ice [N] (95 % CI)",
    )


if __name__ == "__main__":
    main()
