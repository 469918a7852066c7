"""pack above C = 0.84: banded growth (bands of size, largest first, each grown into the last)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from floeflow.errors import FloeflowError
from floeflow.ice import Packer, generate_field, guo2018
from floeflow.ice.generators.banded import size_bands
from floeflow.ice.kernels.relocate import (
    INSERTED_FULL,
    INSERTED_SMALL,
    NOT_INSERTED,
    insert_full_or_small,
)
from test_generators import assert_valid


@pytest.mark.parametrize(("boundary", "seed"), [("inside", 1), ("periodic-x", 2)])
def test_pack_reaches_085_on_paper_domain_by_banded_growth(boundary: str, seed: int) -> None:
    # the target: C = 0.85 with the Guo 2018 FSD on 10 m x 4 m (813 floes), exact,
    # following the FSD by number, bit-reproducible, without falling back to growth of all floes
    fsd = guo2018()
    kw = {"length_m": 10.0, "width_m": 4.0, "concentration": 0.85, "boundary": boundary}
    msgs: list[str] = []
    a = generate_field(seed=seed, progress=msgs.append, **kw)  # type: ignore[arg-type]
    b = generate_field(seed=seed, **kw)  # type: ignore[arg-type]
    assert_valid(a, 0.85, fsd)
    assert a.n_floes == 813
    counts = np.array([np.sum(np.isclose(a.diameter_m, d)) for d in fsd.diameters_m])
    assert counts.sum() == a.n_floes
    assert stats.chisquare(counts, a.n_floes * fsd.number_fractions).pvalue > 0.01
    assert np.array_equal(a.x_m, b.x_m) and np.array_equal(a.y_m, b.y_m)
    assert any(m.startswith("pack: band 6 of 6") for m in msgs)
    assert any(m.startswith("pack: growing floes of ") for m in msgs)
    assert not any("together" in m for m in msgs)


def test_size_bands_split_where_the_size_drops_below_the_ratio() -> None:
    r = np.array([1.0, 0.9, 0.86, 0.85, 0.5, 0.45, 0.2])
    # 0.85 is not > 0.85 * 1.0, so it starts band 2, which holds only it (0.5 < 0.85 * 0.85);
    # 0.45 > 0.85 * 0.5 joins 0.5
    assert size_bands(r, 0.85) == [3, 4, 6, 7]
    assert size_bands(np.full(4, 0.3), 0.85) == [4]
    # the Guo 2018 classes (diameters 39.5 ... 5.6 cm) make six bands, the two largest together
    d = guo2018().diameters_m
    assert size_bands(np.sort(d)[::-1] / 2) == [2, 3, 4, 5, 6, 7]


def insert_into_box(
    x: np.ndarray, y: np.ndarray, r: np.ndarray, max_full_misses: int
) -> np.ndarray:
    # in a 2 m x 1 m box, floe 0 placed; the others at full size (20000 tries) or else at half
    # size (20000 tries)
    box = (0.0, 2.0, 0.0, 1.0)
    return insert_full_or_small(  # type: ignore[no-any-return]
        x, y, r, 0.5 * r, 1, *box, 0, 2.0 * r.max(), 20000, 20000, max_full_misses, 4
    )


def test_insertion_at_full_size_where_it_fits_else_small_else_not_at_all() -> None:
    # a 2 m x 1 m box holding one fixed floe of radius 0.45 at the centre; then a floe of
    # radius 0.1 (fits beside it at full size), one of 0.4 (fits nowhere at full size, at 0.2
    # in a corner) and one of 0.9 (not even at 0.45)
    x = np.array([1.0, 0.0, 0.0, 0.0])
    y = np.array([0.5, 0.0, 0.0, 0.0])
    r = np.array([0.45, 0.1, 0.4, 0.9])
    runs = []
    for _ in range(2):
        xa, ya = x.copy(), y.copy()
        how = insert_into_box(xa, ya, r, max_full_misses=3)
        runs.append((how, xa, ya))
    how, xa, ya = runs[0]
    assert how.tolist() == [INSERTED_FULL, INSERTED_SMALL, NOT_INSERTED]
    assert xa[0] == 1.0 and ya[0] == 0.5
    size = np.array([0.45, 0.1, 0.2])
    d2 = (xa[:3, None] - xa[None, :3]) ** 2 + (ya[:3, None] - ya[None, :3]) ** 2
    assert not np.any(np.triu(d2 < (size[:, None] + size[None, :]) ** 2, k=1))
    assert np.all((xa[:3] - size >= 0.0) & (xa[:3] + size <= 2.0))
    assert np.all((ya[:3] - size >= 0.0) & (ya[:3] + size <= 1.0))
    assert np.array_equal(xa, runs[1][1]) and np.array_equal(ya, runs[1][2])


def test_full_size_search_stops_after_the_allowed_misses() -> None:
    # the 0.4 floe misses at full size; with max_full_misses = 1 the next floe (0.1, which would
    # fit at full size) goes straight to the small search
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([0.5, 0.0, 0.0])
    r = np.array([0.45, 0.4, 0.1])
    how = insert_into_box(x, y, r, max_full_misses=1)
    assert how.tolist() == [INSERTED_SMALL, INSERTED_SMALL]


def test_banded_growth_that_runs_out_of_time_hands_over_to_growth_of_all_floes() -> None:
    packer = Packer(banded_above=0.8, banded_max_seconds=1e-9, staged_up_to=0.0)
    msgs: list[str] = []
    kw = {"length_m": 4.0, "width_m": 2.0, "concentration": 0.82, "method": packer}
    f = generate_field(seed=2, progress=msgs.append, **kw)  # type: ignore[arg-type]
    assert_valid(f, 0.82, guo2018())
    assert any("ran out of time" in m and "Growing all floes together instead." in m for m in msgs)
    assert any(m.startswith("pack: growing, C = ") for m in msgs)


@pytest.mark.parametrize(
    "kwargs", [{"banded_above": 0.0}, {"banded_above": 1.5}, {"banded_max_seconds": 0.0}]
)
def test_nonsense_banded_settings_are_refused(kwargs: dict[str, float]) -> None:
    with pytest.raises(FloeflowError, match=next(iter(kwargs))):
        Packer(**kwargs)
