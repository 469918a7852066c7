"""Cross-code check: floeflow against LAMMPS gran/hooke/history (SPEC §11)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from floeflow.dem import ContactLaw, FloeModel, FloeState, advance, stable_time_step
from floeflow.dem.lammps import read_dump, run_lammps, write_case


def test_1024_disks_2000_steps_agree_with_lammps(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    side = 32
    n = side * side
    r = 0.05
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side)), -1).reshape(-1, 2)
    pos = grid * (2 * r * 1.03) + rng.uniform(-0.01 * r, 0.01 * r, (n, 2))
    state = FloeState(
        position_m=pos,
        velocity_m_s=rng.normal(0.0, 0.1, (n, 2)),
        yaw_rate_rad_s=rng.normal(0.0, 1.0, n),
    )
    # LAMMPS caps friction with the total normal force: the one switch of the twin
    law = ContactLaw(coulomb_normal="total")
    model = FloeModel.from_disks(radius_m=np.full(n, r), thickness_m=0.02, contact=law)
    dt = stable_time_step(model)
    n_steps = 2000
    skin = 0.1 * r
    final, out = advance(model, state, n_steps, dt, skin_m=skin, n_threads=1)
    # the two-thread loop (pairs split between threads) against the same LAMMPS run
    final2, _ = advance(model, state, n_steps, dt, skin_m=skin, n_threads=2)
    write_case(tmp_path, model, state, dt_s=dt, n_steps=n_steps, skin_m=skin)
    run_lammps(tmp_path, ranks=1, timeout_s=120)
    frames = read_dump(tmp_path / "dump.floes")
    assert np.array_equal(frames[0][:, :2], pos)
    lmp = frames[n_steps]
    moved = np.abs(final.position_m - pos).max() / (2 * r)
    assert moved > 0.1  # the disks travelled and collided (many contacts, friction, spin)
    assert out.floe_contacts_mean > 50
    for run in (final, final2):
        diff = np.abs(lmp[:, :2] - run.position_m).max() / (2 * r)
        assert diff < 1e-6, f"max position difference {diff:.3g} diameters"
        assert np.abs(lmp[:, 2:4] - run.velocity_m_s).max() < 1e-6 * 0.1
        assert np.abs(lmp[:, 4] - run.yaw_rate_rad_s).max() < 1e-6
