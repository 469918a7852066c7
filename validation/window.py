"""Sensitivity of R_ice to the window around the ship, over several ice fields (seeds).

The default case (KCS, Fr 0.12, C 0.6, h 0.02 m, waves, 40 s) against variants: the inlet and
outlet distances (ahead of the bow, behind the stern) doubled; the inlet distance alone doubled
and tripled; the route width across the ship doubled (more ice beside the channel). Each keeps
the other extents and the length of the averaging period. Each is run on ``--seeds``
independent ice fields; a variant's R_ice is the mean over its seeds with the Student-t 95 %
interval of their spread. Writes ``window.json`` and
``window.png`` into the output folder; finished runs are reused.

    python validation/window.py [--out runs/window] [--seeds 3] [--duration 40]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from variants import compare_with_baseline, plot_variants, run_variants

from floeflow.case import load_case
from floeflow.run.setup import resolve_case


def variants(duration_s: float, seeds: int) -> dict[str, list[str]]:
    base = load_case(None, [f"run.duration={duration_s}"])
    setup = resolve_case(base)
    ahead, behind = setup.case.window.ahead, setup.case.window.behind  # resolved [m]
    assert ahead is not None and behind is not None
    common = [f"run.seeds={seeds}"]
    same = [f"run.duration={duration_s}", f"run.transient={setup.transient_s}", *common]

    def longer_inlet(factor: float) -> list[str]:
        # the bow meets the ice later by the extra inlet length / U: keep the averaging length
        extra = (factor - 1.0) * setup.bow_entry_s
        return [
            f"window.ahead={factor * ahead}",
            f"run.transient={setup.transient_s + extra}",
            f"run.duration={duration_s + extra}",
            *common,
        ]

    return {
        "baseline": same,
        "inlet and outlet x 2": [*longer_inlet(2.0), f"window.behind={2 * behind}"],
        "inlet x 2": longer_inlet(2.0),
        "inlet x 3": longer_inlet(3.0),
        "width x 2": [f"ice.field_width={2 * base.ice.field_width}", *same],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path("runs/window"))
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--duration", type=float, default=40.0)
    args = parser.parse_args()
    results = run_variants(variants(args.duration, args.seeds), args.out, progress=False)
    table = compare_with_baseline(results)
    for name, summary in results.items():
        print(f"{name:>22} per seed: {summary['R_ice_per_seed_N']}")
        table[name]["R_ice_per_seed_N"] = summary["R_ice_per_seed_N"]
    (args.out / "window.json").write_text(json.dumps(table, indent=2) + "\n")
    plot_variants(
        results,
        args.out / "window.png",
        title="R_ice vs window: Fr 0.12, C 0.6, h 0.02 m, waves (x: seeds)",
        ylabel="R_ice [N] (mean over seeds, 95 % CI)",
    )


if __name__ == "__main__":
    main()
