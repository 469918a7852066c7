"""IceRoute: a long continuous field, streamed in chunks."""

from __future__ import annotations

import numpy as np
import pytest

from floeflow.errors import FloeflowError
from floeflow.ice import IceRoute, Packer
from helpers_fields import brute_overlapping_pairs

KW = {"width_m": 3.0, "concentration": 0.7, "chunk_length_m": 4.0}


@pytest.fixture(scope="module")
def route() -> IceRoute:
    return IceRoute(seed=5, **KW)  # type: ignore[arg-type]


def test_no_overlap_across_chunk_boundaries(route: IceRoute) -> None:
    f = route.floes_between(0.0, 24.0)
    assert brute_overlapping_pairs(f) == 0
    assert np.all(f.y_m - f.radius_m >= -1.5) and np.all(f.y_m + f.radius_m <= 1.5)
    seams = np.arange(4.0, 24.0, 4.0)
    crossing = sum(int(np.sum(np.abs(f.x_m - s) < f.radius_m)) for s in seams)
    assert crossing > 10  # floes interlock across the seams


def test_concentration_and_no_seam_in_coverage() -> None:
    long = IceRoute(width_m=2.0, concentration=0.7, chunk_length_m=4.0, seed=2)
    f = long.floes_between(0.0, 120.0)
    assert f.ice_area_m2 / (120.0 * 2.0) == pytest.approx(0.7, abs=0.01)
    # ice cover across x (sampled on a fine grid), folded over the chunk length: the cover near
    # the seams equals the cover mid-chunk
    xs = np.arange(4.0, 116.0, 0.02)
    ys = np.arange(-1.0, 1.0, 0.01)
    cover = np.zeros(xs.size)
    for i, xv in enumerate(xs):
        near = np.abs(f.x_m - xv) < f.radius_m
        h = np.sqrt(f.radius_m[near] ** 2 - (f.x_m[near] - xv) ** 2)
        cover[i] = np.mean(np.any(np.abs(ys[:, None] - f.y_m[near][None, :]) < h[None, :], axis=1))
    phase = xs % 4.0
    seam = cover[(phase < 0.4) | (phase > 3.6)].mean()
    middle = cover[(phase > 1.2) & (phase < 2.8)].mean()
    assert seam == pytest.approx(middle, abs=0.03)


def test_windows_partition_the_floes_and_are_deterministic(route: IceRoute) -> None:
    whole = route.floes_between(0.0, 12.0)
    parts = [route.floes_between(a, a + 1.5) for a in np.arange(0.0, 12.0, 1.5)]
    assert sum(p.n_floes for p in parts) == whole.n_floes
    joined = np.sort(np.concatenate([p.x_m for p in parts]))
    assert np.array_equal(joined, np.sort(whole.x_m))
    fresh = IceRoute(seed=5, max_cached_chunks=2, **KW)  # type: ignore[arg-type]
    g = fresh.floes_between(0.0, 12.0)
    assert np.array_equal(g.x_m, whole.x_m) and np.array_equal(g.y_m, whole.y_m)
    fresh.floes_between(12.0, 20.0)  # evicts the first chunks; asking again regenerates them
    assert np.array_equal(fresh.floes_between(0.0, 12.0).x_m, whole.x_m)


def test_other_seed_differs_and_chunks_do_not_repeat(route: IceRoute) -> None:
    other = IceRoute(seed=6, **KW)  # type: ignore[arg-type]
    assert not np.array_equal(other.chunk(0)[0][:50], route.chunk(0)[0][:50])
    c1, c2 = route.chunk(1), route.chunk(2)
    rel1 = np.sort(c1[0] - 4.0)[:20]
    rel2 = np.sort(c2[0] - 8.0)[:20]
    assert not np.allclose(rel1, rel2)


def test_route_bad_input() -> None:
    with pytest.raises(FloeflowError, match="concentration"):
        IceRoute(width_m=3.0, concentration=1.2)
    with pytest.raises(FloeflowError, match="chunk_length_m"):
        IceRoute(width_m=3.0, concentration=0.5, chunk_length_m=1.0)
    with pytest.raises(FloeflowError, match="window"):
        IceRoute(width_m=3.0, concentration=0.5).floes_between(5.0, 2.0)


def test_route_at_085_by_banded_growth_is_exact_seamless_and_reproducible() -> None:
    # C = 0.85, 4 m wide, three 10 m chunks: FIRE with relocation jams here, banded growth packs
    # every chunk (a packer whose relaxation gives up at once proves no chunk fell back to it)
    kw = {"width_m": 4.0, "concentration": 0.85, "seed": 3, "packer": Packer(max_seconds=1e-9)}
    route = IceRoute(**kw)  # type: ignore[arg-type]
    f = route.floes_between(0.0, 30.0)
    assert brute_overlapping_pairs(f) == 0
    assert np.all(f.y_m - f.radius_m >= -2.0) and np.all(f.y_m + f.radius_m <= 2.0)
    crossing = sum(int(np.sum(np.abs(f.x_m - s) < f.radius_m)) for s in (10.0, 20.0))
    assert crossing > 10  # floes interlock across the seams
    for k in (1, 2):  # chunks after the first hold C on average
        c = float(np.sum(np.pi * route.chunk(k)[2] ** 2)) / 40.0
        assert c == pytest.approx(0.85, abs=0.012)
    parts = [route.floes_between(a, a + 7.5) for a in np.arange(0.0, 30.0, 7.5)]
    assert sum(p.n_floes for p in parts) == f.n_floes
    assert np.array_equal(np.sort(np.concatenate([p.x_m for p in parts])), np.sort(f.x_m))
    again = IceRoute(**kw).floes_between(0.0, 20.0)  # type: ignore[arg-type]
    first = route.floes_between(0.0, 20.0)
    assert np.array_equal(again.x_m, first.x_m) and np.array_equal(again.y_m, first.y_m)
    assert np.array_equal(again.radius_m, first.radius_m)


def test_route_refuses_what_it_cannot_reach() -> None:
    with pytest.raises(FloeflowError, match=r"route concentration 0\.86 .*\(0\.85, by banded"):
        IceRoute(width_m=4.0, concentration=0.86)
    # FIRE alone (banded growth off) reaches 0.84 in route chunks
    with pytest.raises(FloeflowError, match=r"0\.845 is above what FIRE .*banded_above"):
        IceRoute(width_m=4.0, concentration=0.845, banded_above=1.0)
    with pytest.raises(FloeflowError, match="banded_above"):
        IceRoute(width_m=4.0, concentration=0.8, banded_above=0.0)
