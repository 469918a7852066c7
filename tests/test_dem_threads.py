"""The multi-thread loop (pairs and floes split between threads) equals the single-thread loop."""

from __future__ import annotations

import numpy as np
import pytest

from floeflow.dem import (
    ContactLaw,
    DemBlowUpError,
    FloeModel,
    FloeState,
    HullShape,
    SideWalls,
    advance,
    stable_time_step,
)


def test_two_threads_match_one_thread_with_hull_walls_and_history() -> None:
    rng = np.random.default_rng(5)
    side = 24
    n = side * side
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side)), -1).reshape(-1, 2) * 0.1005
    pos = grid - grid.mean(axis=0) + rng.uniform(-1e-4, 1e-4, (n, 2))
    pos[:, 0] += 1.80  # the field sits just ahead of the bow (tip at x = 0.6)
    bow = np.array([[-1.0, -0.4], [0.2, -0.4], [0.6, 0.0], [0.2, 0.4], [-1.0, 0.4]])
    model = FloeModel.from_disks(
        radius_m=np.full(n, 0.05),
        thickness_m=0.02,
        contact=ContactLaw(),
        hull=HullShape.from_polygon(bow),
        walls=SideWalls(y_min_m=-1.3, y_max_m=1.3),
    )
    vel = rng.normal(0.0, 0.1, (n, 2))
    vel[:, 0] -= 1.0
    state = FloeState(position_m=pos, velocity_m_s=vel, yaw_rate_rad_s=rng.normal(0, 1, n))
    dt = stable_time_step(model)
    one, out1 = advance(model, state, 800, dt, n_threads=1)
    two, out2 = advance(model, state, 800, dt, n_threads=2)
    assert out1.hull_contacts_mean > 0 and out1.floe_contacts_mean > 50
    # summation order differs only: agreement to round-off growth
    assert np.abs(one.position_m - two.position_m).max() < 1e-9
    assert np.allclose(out1.hull_impulse_n_s, out2.hull_impulse_n_s, rtol=1e-6)
    assert out1.floe_contacts_mean == out2.floe_contacts_mean
    # the springs carried over agree, so a second interval also agrees
    one_b, _ = advance(model, one, 400, dt, n_threads=1)
    two_b, _ = advance(model, two, 400, dt, n_threads=2)
    assert np.abs(one_b.position_m - two_b.position_m).max() < 1e-9
    assert one.contact_pairs.shape == two.contact_pairs.shape


def _grid(side: int, seed: int) -> tuple[FloeModel, FloeState]:
    rng = np.random.default_rng(seed)
    n = side * side
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side)), -1).reshape(-1, 2) * 0.1005
    pos = grid + rng.uniform(-1e-4, 1e-4, (n, 2))
    model = FloeModel.from_disks(radius_m=np.full(n, 0.05), thickness_m=0.02)
    vel = rng.normal(0.0, 0.2, (n, 2))
    return model, FloeState(position_m=pos, velocity_m_s=vel, yaw_rate_rad_s=rng.normal(0, 1, n))


def test_two_threads_repeat_bit_for_bit_and_conserve_momentum() -> None:
    model, state = _grid(20, 2)
    dt = stable_time_step(model)
    a, out_a = advance(model, state, 600, dt, n_threads=2)
    b, _ = advance(model, state, 600, dt, n_threads=2)
    assert out_a.floe_contacts_mean > 20
    assert np.array_equal(a.position_m, b.position_m)
    assert np.array_equal(a.contact_spring_m, b.contact_spring_m)
    # each pair once, its force added to both floes: Newton's third law to round-off
    p0 = (model.mass_kg[:, None] * state.velocity_m_s).sum(axis=0)
    p1 = (model.mass_kg[:, None] * a.velocity_m_s).sum(axis=0)
    scale = (model.mass_kg[:, None] * np.abs(state.velocity_m_s)).sum()
    assert np.abs(p1 - p0).max() < 1e-12 * scale


def test_blow_up_on_two_threads_names_the_same_step_and_floe() -> None:
    model, state = _grid(24, 3)
    vel = np.zeros_like(state.velocity_m_s)
    vel[450, 0] = 400.0  # fired into its neighbour, in the second thread's range
    state = FloeState(position_m=state.position_m, velocity_m_s=vel)
    dt = stable_time_step(model)
    messages = []
    for threads in (1, 2):
        with pytest.raises(DemBlowUpError, match=r"floe 450: two floes overlap") as info:
            advance(model, state, 400, dt, n_threads=threads)
        messages.append(str(info.value))
    assert messages[0] == messages[1]
