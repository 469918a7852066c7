"""Read, override and write cases as TOML, with errors that name the value and the fix."""

from __future__ import annotations

import difflib
import hashlib
import json
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from floeflow.case.model import Case
from floeflow.errors import FloeflowError


def _known_keys(model: type[BaseModel], prefix: str = "") -> list[str]:
    keys: list[str] = []
    for name, field in model.model_fields.items():
        full = f"{prefix}{name}"
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            keys.append(full)
            keys.extend(_known_keys(ann, full + "."))
        else:
            keys.append(full)
    return keys


KNOWN_KEYS: tuple[str, ...] = tuple(_known_keys(Case))


def closest_key(key: str) -> str | None:
    """The valid dotted key nearest to ``key`` (e.g. "ice.concentraton" -> "ice.concentration")."""
    leaf = [k for k in KNOWN_KEYS if "." in k]
    match = difflib.get_close_matches(key, leaf, n=1, cutoff=0.5)
    if not match:
        tail = key.rsplit(".", 1)[-1]
        by_leaf = {k.rsplit(".", 1)[-1]: k for k in leaf}
        near = difflib.get_close_matches(tail, list(by_leaf), n=1, cutoff=0.6)
        return by_leaf[near[0]] if near else None
    return match[0]


def _format_validation_error(exc: ValidationError, source: str) -> str:
    lines = []
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"])
        if err["type"] == "extra_forbidden":
            near = closest_key(loc)
            hint = f" Did you mean '{near}'?" if near else ""
            lines.append(f"unknown key '{loc}' in {source}.{hint}")
        else:
            lines.append(_value_message(loc or "case", source, err["type"], err.get("input")))
            if not lines[-1]:
                msg = str(err["msg"]).removeprefix("Value error, ")  # a validator's own words
                lines[-1] = f"{loc or 'case'} = {err.get('input')!r} in {source}: {msg}."
    return " ".join(lines)


_WANTED = {
    "float_type": "a number",
    "int_type": "a whole number",
    "bool_type": "true or false",
    "string_type": "a quoted string",
}


def _value_message(loc: str, source: str, kind: str, value: Any) -> str:
    """The sentence for a value of the wrong type or a non-finite number ('' for others)."""
    if kind == "finite_number":
        what = "NaN (not a number)" if value != value else "infinite"
        return f"{loc} = {value!r} in {source} is {what}; give a finite number."
    if kind not in _WANTED:
        return ""
    wanted = _WANTED[kind]
    if isinstance(value, str) and kind in ("float_type", "int_type"):
        return f"{loc} = {value!r} in {source} is a string, not {wanted}; write it without quotes."
    if kind == "bool_type":
        return f"{loc} = {value!r} in {source} is not a boolean; write true or false (no quotes)."
    return f"{loc} = {value!r} in {source} is not {wanted}; give {wanted}."


def case_from_dict(data: Mapping[str, Any], *, source: str = "the case") -> Case:
    """Build a `Case` from nested mappings; raise `FloeflowError` on any bad key or value."""
    try:
        return Case.model_validate(dict(data))
    except ValidationError as exc:
        raise FloeflowError(_format_validation_error(exc, source)) from None


def read_toml_file(path: str | Path, *, kind: str) -> dict[str, Any]:
    """The tables of a TOML file; `FloeflowError` naming the ``kind`` of file if it is missing,
    a folder, not UTF-8 text or not valid TOML."""
    from floeflow.files import read_text

    p = Path(path)
    text = read_text(p, kind=kind, hint=f"give a path to a TOML {kind} file")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FloeflowError(f"{kind} file '{p}' is not valid TOML: {exc}.") from None


def load_case(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Case:
    """Read a case TOML file (None: the default case) and apply ``KEY=VALUE`` overrides."""
    data: dict[str, Any] = {}
    source = "the default case"
    if path is not None:
        data = read_toml_file(path, kind="case")
        source = f"'{Path(path)}'"
    data = apply_overrides(data, overrides)
    return case_from_dict(data, source=source)


def _parse_value(text: str) -> Any:
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare string such as waves or a path


def apply_overrides(data: Mapping[str, Any], overrides: Iterable[str]) -> dict[str, Any]:
    """Return a copy of ``data`` with each ``section.key=value`` override applied.

    Values are parsed as TOML (``0.7``, ``true``, ``"text"``); anything that is not valid TOML is
    taken as a plain string (``flow.model=rigid-lid``).
    """
    out: dict[str, Any] = {k: dict(v) if isinstance(v, Mapping) else v for k, v in data.items()}
    for item in overrides:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise FloeflowError(f"override '{item}' must look like SECTION.KEY=VALUE.")
        if key not in KNOWN_KEYS or "." not in key:
            near = closest_key(key)
            hint = f" Did you mean '{near}'?" if near else ""
            raise FloeflowError(f"unknown key '{key}' in --set.{hint}")
        section, name = key.split(".", 1)
        target = out.setdefault(section, {})
        if not isinstance(target, dict):
            raise FloeflowError(f"'{section}' must be a table in the case, not a value.")
        target[name] = _parse_value(raw.strip())
    return out


def case_to_toml(case: Case) -> str:
    """The resolved case as TOML text (None values are left out: they mean 'automatic')."""
    import tomli_w

    data = case.model_dump(mode="json", exclude_none=True)
    return tomli_w.dumps(data)


LATER_KEYS: tuple[tuple[str, str, Any], ...] = (
    ("ice", "shape", "disk"),
    ("flow", "near_field", "thin-ship"),
)
"""(section, key, default) of case keys added after runs were first written: at that default
the run is the one an earlier floeflow made, and `case_sha256` leaves the key out."""


def case_sha256(case: Case) -> str:
    """SHA-256 (hex) of the case's canonical JSON (sorted keys): the identity of a run's case,
    stored in its checkpoints and summaries so an edited case.toml is noticed on resume.

    Keys added to the case later are left out while at the default that keeps the earlier
    behaviour (`LATER_KEYS`), so the runs of an earlier floeflow keep their identity."""
    data = case.model_dump(mode="json")
    for section, key, default in LATER_KEYS:
        if data[section][key] == default:
            del data[section][key]
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()
