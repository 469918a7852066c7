"""The floe-field generators: exact non-overlap, domain, concentration, FSD, reproducibility."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from floeflow.errors import FloeflowError
from floeflow.ice import (
    FloeField,
    FloeSizeDistribution,
    GeneticAlgorithm,
    Packer,
    RandomDrop,
    generate_field,
    guo2018,
    make_placer,
)
from floeflow.ice.kernels.cells import count_violations, lens_area
from floeflow.ice.kernels.relocate import insert_at_best_spots, relocate_overlapping
from helpers_fields import brute_overlapping_pairs, floes_outside


def assert_valid(field: FloeField, target_c: float, fsd: FloeSizeDistribution) -> None:
    assert brute_overlapping_pairs(field) == 0
    assert floes_outside(field) == 0
    err = abs(field.ice_area_m2 - target_c * field.domain.area_m2)
    assert err <= fsd.areas_m2[0]


@pytest.mark.parametrize(("c", "boundary"), [(0.7, "inside"), (0.8, "inside"), (0.7, "periodic-x")])
def test_pack_exact_on_paper_domain(c: float, boundary: str) -> None:
    fsd = guo2018()
    f = generate_field(
        length_m=10.0, width_m=4.0, concentration=c, method="pack", seed=1, boundary=boundary
    )
    assert_valid(f, c, fsd)
    counts = np.array([np.sum(np.isclose(f.diameter_m, d)) for d in fsd.diameters_m])
    assert counts.sum() == f.n_floes
    assert stats.chisquare(counts, f.n_floes * fsd.number_fractions).pvalue > 0.01


def test_pack_reaches_084_on_paper_domain() -> None:
    # plain FIRE (relocate_tries=0) jams near C = 0.833 here; pack places the floes in bands of
    # size, largest first (staged, about 0.5 s); its limit 0.85 by banded growth (test_pack_banded)
    fsd = guo2018()
    assert make_placer("pack", 0.85).max_concentration == 0.85
    f = generate_field(length_m=10.0, width_m=4.0, concentration=0.84, method="pack", seed=3)
    assert_valid(f, 0.84, fsd)
    counts = np.array([np.sum(np.isclose(f.diameter_m, d)) for d in fsd.diameters_m])
    assert counts.sum() == f.n_floes == 805
    assert stats.chisquare(counts, f.n_floes * fsd.number_fractions).pvalue > 0.01


def test_insertion_fills_free_room_first_and_keeps_the_placed_floes() -> None:
    # two floes of radius 0.2 fixed in a 3 m x 1 m box; ten of radius 0.1 go in one by one:
    # there is room for all of them, so each finds a spot without any overlap
    x = np.array([1.0, 2.0] + [0.0] * 10)
    y = np.array([0.5, 0.5] + [0.0] * 10)
    r = np.array([0.2, 0.2] + [0.1] * 10)
    runs = []
    for _ in range(2):
        xa, ya = x.copy(), y.copy()
        free = insert_at_best_spots(xa, ya, r, 2, 0.0, 3.0, 0.0, 1.0, 0, 0.4, 1000, 7)
        runs.append((free, xa, ya))
    free, xa, ya = runs[0]
    assert free == 10
    assert xa[:2].tolist() == [1.0, 2.0] and ya[:2].tolist() == [0.5, 0.5]
    d2 = (xa[:, None] - xa[None, :]) ** 2 + (ya[:, None] - ya[None, :]) ** 2
    assert not np.any(np.triu(d2 < (r[:, None] + r[None, :]) ** 2, k=1))
    assert np.all((xa - r >= 0.0) & (xa + r <= 3.0) & (ya - r >= 0.0) & (ya + r <= 1.0))
    assert np.array_equal(xa, runs[1][1]) and np.array_equal(ya, runs[1][2])


def test_staged_placement_gives_an_exact_reproducible_field() -> None:
    # 10 m x 4 m at C = 0.84 periodic in x: bands of size, largest first, no growth needed
    kw = {"length_m": 10.0, "width_m": 4.0, "concentration": 0.84, "boundary": "periodic-x"}
    msgs: list[str] = []
    a = generate_field(seed=5, progress=msgs.append, **kw)  # type: ignore[arg-type]
    b = generate_field(seed=5, **kw)  # type: ignore[arg-type]
    assert_valid(a, 0.84, guo2018())
    assert np.array_equal(a.x_m, b.x_m) and np.array_equal(a.y_m, b.y_m)
    bands = [m for m in msgs if m.startswith("pack: placing floes of diameter >= ")]
    assert len(bands) == 6  # the Guo classes, the two largest (39.5, 33.9 cm) in one band
    assert not any("growing" in m for m in msgs)


def test_staged_placement_that_runs_out_of_time_hands_over_to_growth() -> None:
    packer = Packer(staged_max_seconds=1e-9)
    msgs: list[str] = []
    kw = {"length_m": 4.0, "width_m": 2.0, "concentration": 0.82, "method": packer}
    f = generate_field(seed=2, progress=msgs.append, **kw)  # type: ignore[arg-type]
    assert_valid(f, 0.82, guo2018())
    assert "pack: staged placement jammed; growing the floes instead" in msgs
    assert any(m.startswith("pack: growing, C = ") for m in msgs)


def test_relocation_moves_a_squeezed_floe_into_the_hole() -> None:
    # a small floe squeezed between two fixed big ones (overlap 0.02 m each) in a 3 m x 1 m box
    # whose right part is empty: one sweep moves it to a spot of (near) zero overlap energy there
    x = np.array([1.0, 0.7, 1.3])
    y = np.array([0.5, 0.5, 0.5])
    r = np.array([0.1, 0.22, 0.22])  # the mobile floe first, then the two obstacles
    moved = relocate_overlapping(x, y, r, 1, 0.0, 3.0, 0.0, 1.0, 0, 0.44, 200, 5)
    assert moved == 1
    assert x[1:].tolist() == [0.7, 1.3] and y[1:].tolist() == [0.5, 0.5]  # obstacles stay
    n_pair, n_bound = count_violations(x, y, r, 0.0, 3.0, 0.0, 1.0, 0, 0.44)
    assert n_pair == 0 and n_bound == 0
    # nothing overlaps any more: a second sweep moves nothing
    assert relocate_overlapping(x, y, r, 1, 0.0, 3.0, 0.0, 1.0, 0, 0.44, 200, 6) == 0


def test_periodic_field_uses_the_seam() -> None:
    f = generate_field(
        length_m=6.0, width_m=3.0, concentration=0.75, method="pack", seed=4, boundary="periodic-x"
    )
    crossing = (f.x_m - f.radius_m < 0.0) | (f.x_m + f.radius_m > 6.0)
    assert crossing.sum() > 0  # floes do lie across the seam, and (checked) overlap nothing there
    assert brute_overlapping_pairs(f) == 0


def test_same_seed_same_field_other_seed_differs() -> None:
    kw = {"length_m": 5.0, "width_m": 3.0, "concentration": 0.7, "method": "pack"}
    a = generate_field(seed=7, **kw)  # type: ignore[arg-type]
    b = generate_field(seed=7, **kw)  # type: ignore[arg-type]
    c = generate_field(seed=8, **kw)  # type: ignore[arg-type]
    assert np.array_equal(a.x_m, b.x_m) and np.array_equal(a.y_m, b.y_m)
    assert np.array_equal(a.radius_m, b.radius_m)
    assert not np.array_equal(a.x_m[: c.n_floes], c.x_m[: a.n_floes])


def test_algorithm_one_small_case_reproducible() -> None:
    fsd = guo2018()
    a = generate_field(length_m=4.0, width_m=2.0, concentration=0.5, method="random", seed=2)
    b = generate_field(length_m=4.0, width_m=2.0, concentration=0.5, method="random", seed=2)
    assert_valid(a, 0.5, fsd)
    assert np.array_equal(a.x_m, b.x_m)


def test_algorithm_two_reaches_zero_penalty_at_c07() -> None:
    # a small case with a smaller population than the paper's (M0=200, M1=100, M2=10 instead of
    # 2000/1000/100) to keep the test fast; the algorithm is the same
    ga = GeneticAlgorithm(m0=200, m1=100, m2=10)
    fsd = guo2018()
    f = generate_field(length_m=1.0, width_m=0.8, concentration=0.7, method=ga, seed=1)
    assert_valid(f, 0.7, fsd)
    _, pen, gens = ga.evolve(f.radius_m, f.domain, np.random.default_rng(5))
    assert pen == 0.0 and gens > 0


def test_algorithm_two_tolerated_overlap_for_rafting() -> None:
    ga = GeneticAlgorithm(m0=60, m1=30, m2=3, target_penalty_m2=0.01)
    r = np.full(12, 0.1)
    dom = generate_field(length_m=1.0, width_m=1.0, concentration=0.3, method="pack").domain
    (x, y), pen, _ = ga.evolve(r, dom, np.random.default_rng(0))
    assert 0.0 <= pen <= 0.01
    # the penalty is the total overlap area of the returned field
    total = sum(
        lens_area(float(np.hypot(x[i] - x[j], y[i] - y[j])), r[i], r[j])
        for i in range(12)
        for j in range(i + 1, 12)
    )
    assert total == pytest.approx(pen, abs=1e-12)


def test_lens_area_analytic() -> None:
    assert lens_area(3.0, 1.0, 1.0) == 0.0
    assert lens_area(0.0, 1.0, 0.5) == pytest.approx(np.pi * 0.25)
    d = 1.0  # two unit circles: 2 acos(d/2) - (d/2) sqrt(4 - d^2)
    assert lens_area(d, 1.0, 1.0) == pytest.approx(
        2 * np.arccos(d / 2) - d / 2 * np.sqrt(4 - d * d)
    )


def test_cell_list_check_agrees_with_all_pairs() -> None:
    rng = np.random.default_rng(0)
    n = 3000
    x, y = rng.uniform(0, 30, n), rng.uniform(0, 10, n)
    r = rng.uniform(0.02, 0.2, n)
    for mode, length in ((0, 30.0), (1, 30.0)):
        dx = x[:, None] - x[None, :]
        if mode == 1:
            dx = dx - length * np.floor(dx / length + 0.5)
        d2 = dx**2 + (y[:, None] - y[None, :]) ** 2
        brute = int(np.triu(d2 < (r[:, None] + r[None, :]) ** 2, 1).sum())
        n_pair, _ = count_violations(x, y, r, 0.0, length, 0.0, 10.0, mode, 2 * r.max())
        assert n_pair == brute > 0


def test_auto_is_pack_and_refuses_unreachable_concentration() -> None:
    assert isinstance(make_placer("auto", 0.7), Packer)
    assert isinstance(make_placer("random", 0.5), RandomDrop)
    for method, c in (("random", 0.7), ("genetic", 0.8), ("pack", 0.86), ("auto", 0.9)):
        with pytest.raises(FloeflowError, match="above what method"):
            make_placer(method, c)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"concentration": 0.0}, "concentration"),
        ({"concentration": 1.0}, "concentration"),
        ({"length_m": 0.3}, "smaller than the largest floe"),
        ({"width_m": -1.0}, "width_m"),
        ({"thickness_m": 0.0}, "thickness_m"),
        ({"method": "magic"}, "method must be one of"),
    ],
)
def test_bad_input_is_a_clear_error(kw: dict[str, object], match: str) -> None:
    args: dict[str, object] = {"length_m": 10.0, "width_m": 4.0, "concentration": 0.5}
    args.update(kw)
    with pytest.raises(FloeflowError, match=match):
        generate_field(**args)  # type: ignore[arg-type]


def test_jammed_pack_gives_up_with_a_clear_error() -> None:
    # FIRE alone (no growth path below C = 0.85 here) with too few steps for C = 0.82
    with pytest.raises(FloeflowError, match="jammed"):
        generate_field(
            length_m=3.0,
            width_m=2.0,
            concentration=0.82,
            method=Packer(max_steps=200, growth_above=0.85),
            fsd=FloeSizeDistribution(np.array([0.2]), np.array([1.0])),
        )
