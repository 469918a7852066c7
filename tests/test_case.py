"""Case files: defaults, TOML round trip, overrides and the errors users see."""

from __future__ import annotations

from pathlib import Path

import pytest

from floeflow import FloeflowError
from floeflow.case import Case, apply_overrides, case_from_dict, case_to_toml, load_case


def test_default_case_is_the_paper_validation_setup() -> None:
    case = Case()
    assert case.ship.hull == "kcs"
    assert case.ship.scale == pytest.approx(52.667)
    assert case.ship.froude == pytest.approx(0.12)
    assert case.ship.speed is None
    assert case.ice.concentration == pytest.approx(0.6)
    assert case.ice.thickness == pytest.approx(0.02)
    assert case.ice.fsd == "guo2018"
    assert case.flow.model == "waves"
    assert case.contact.stiffness == pytest.approx(6e4)
    assert case.contact.damping_ratio == pytest.approx(0.067)
    assert case.contact.friction_ice_ice == pytest.approx(0.35)
    assert case.contact.friction_ship_ice == pytest.approx(0.05)
    assert case.run.duration == pytest.approx(40.0)
    assert case.run.seed == 1


def test_toml_round_trip_is_identical(tmp_path: Path) -> None:
    case = load_case(None, ["ice.concentration=0.7", "flow.model=rigid-lid", "ship.froude=0.18"])
    path = tmp_path / "case.toml"
    path.write_text(case_to_toml(case))
    assert load_case(path) == case


def test_issue_example_file_loads(tmp_path: Path) -> None:
    text = """
[ship]
hull = "kcs"
scale = 52.667
froude = 0.12
[ice]
concentration = 0.6
thickness = 0.02
fsd = "guo2018"
diameter_scale = 1.0
field_width = 7.0
[flow]
model = "waves"
[contact]
stiffness = 6e4
damping_ratio = 0.067
friction_ice_ice = 0.35
friction_ship_ice = 0.05
[run]
duration = 40.0
seed = 1
"""
    path = tmp_path / "c.toml"
    path.write_text(text)
    assert load_case(path) == Case()


def test_speed_instead_of_froude() -> None:
    case = load_case(None, ["ship.speed=0.785"])
    assert case.ship.speed == pytest.approx(0.785)
    assert case.ship.froude is None


def test_unknown_key_names_the_closest_valid_key(tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    path.write_text("[ice]\nconcentraton = 0.5\n")
    with pytest.raises(FloeflowError, match=r"unknown key 'ice.concentraton'.*'ice.concentration'"):
        load_case(path)
    with pytest.raises(FloeflowError, match=r"Did you mean 'run.duration'"):
        load_case(None, ["run.durration=3"])


def test_out_of_range_value_names_key_and_value() -> None:
    with pytest.raises(FloeflowError, match=r"ice.concentration = 1.2"):
        case_from_dict({"ice": {"concentration": 1.2}})
    with pytest.raises(FloeflowError, match=r"ship.froude"):
        load_case(None, ["ship.froude=-0.1"])


def test_froude_and_speed_together_are_refused() -> None:
    with pytest.raises(FloeflowError, match=r"either ship\.froude or ship\.speed"):
        case_from_dict({"ship": {"froude": 0.1, "speed": 0.7}})


def test_missing_or_malformed_file(tmp_path: Path) -> None:
    with pytest.raises(FloeflowError, match="does not exist"):
        load_case(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[ice\n")
    with pytest.raises(FloeflowError, match="not valid TOML"):
        load_case(bad)


def test_override_syntax_error() -> None:
    with pytest.raises(FloeflowError, match=r"SECTION\.KEY=VALUE"):
        apply_overrides({}, ["ice.concentration"])


def test_the_default_inlet_grows_with_concentration_and_a_given_one_stays() -> None:
    # validation/window.py: at C 0.7 an inlet of Lpp / 2 was 35-38 % low, 1.5 Lpp on the plateau
    from floeflow.run.setup import default_inlet_m, resolve_case

    lpp = resolve_case(load_case(None, [])).hull.lpp_m
    for c, factor in ((0.4, 0.5), (0.6, 0.5), (0.65, 1.0), (0.7, 1.5)):
        setup = resolve_case(load_case(None, [f"ice.concentration={c}"]))
        assert setup.case.window.ahead == pytest.approx(max(2.0, factor * lpp))
    assert default_inlet_m(1.0, 0.3) == 2.0  # at least 2 m for a small ship
    given = resolve_case(load_case(None, ["ice.concentration=0.7", "window.ahead=3.0"]))
    assert given.case.window.ahead == 3.0


def test_the_panel_near_field_is_a_waves_key_and_keeps_earlier_identities() -> None:
    """``flow.near_field = "panel"`` selects the panel near field of the waves model; with
    the rigid lid it is refused, and a thin-ship case hashes as before the key existed."""
    import hashlib
    import json

    from floeflow.case import case_sha256

    assert load_case(None, ["flow.near_field=panel"]).flow.near_field == "panel"
    with pytest.raises(FloeflowError, match=r'flow.near_field = "panel".*flow.model = "rigid-lid"'):
        load_case(None, ["flow.model=rigid-lid", "flow.near_field=panel"])
    case = load_case(None, ["flow.model=rigid-lid"])
    data = case.model_dump(mode="json")
    del data["flow"]["near_field"]
    del data["ice"]["shape"]
    assert (
        case_sha256(case) == hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()
    )
    assert case_sha256(load_case(None, ["flow.near_field=panel"])) != case_sha256(load_case(None))
