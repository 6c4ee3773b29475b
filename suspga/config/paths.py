"""Where a scenario's files are: the shipped MJCF and scenarios (a source checkout or an
installed wheel), a ``vehicle.model``, and the vehicle kind an MJCF declares (read
without MuJoCo)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from suspga.config.yaml_reader import Reader
from suspga.vehicles import DEFAULT_KIND, KINDS
from suspga.vehicles.base import Kind

MAX_SCENARIO_BYTES = 1024 * 1024  # a scenario file; an MJCF may be 8 times as large
DEFAULT_SCENARIO = "paper_pa42.yaml"
KIND_TEXT = "suspga_kind"  # <custom><text name="suspga_kind" data="half_car"/>


_PACKAGE_DIR = Path(__file__).resolve().parent.parent


def shipped(folder: str, relative: str) -> Path:
    """A file shipped with suspga (``mjcf``, ``scenarios``): ``<repo>/<folder>/...`` in a
    source checkout, ``suspga/<folder>/...`` in an installed wheel."""
    for root in (_PACKAGE_DIR.parent / folder, _PACKAGE_DIR / folder):
        if (root / relative).is_file():
            return root / relative
    return _PACKAGE_DIR.parent / folder / relative


def scenario_path(r: Reader, key: str, base_dir: Path) -> Path:
    """A file a scenario names under ``key``, relative to the scenario's folder,
    resolved (a NUL byte, a link loop or a name the system refuses is an error naming
    the key)."""
    try:
        return (base_dir / r.string(key)).resolve()
    except (OSError, RuntimeError, ValueError) as exc:
        raise r.error(key, f"cannot resolve the path ({exc})") from None


def default_scenario_path() -> Path:
    """The default study's scenario: the report's measured-road set-up (stand-in road)."""
    return shipped("scenarios", DEFAULT_SCENARIO)


def resolve_model_path(model: str, *, base_dir: Path) -> Path:
    """The MJCF file of a scenario's ``vehicle.model``: a folder name under ``mjcf/``
    (``quarter_car`` -> ``mjcf/quarter_car/quarter_car.xml``) or a path to an MJCF file,
    relative to ``base_dir`` (the scenario file's folder)."""
    if model.endswith(".xml"):
        return (base_dir / model).resolve()
    return shipped("mjcf", f"{model}/{model}.xml")


def read_mjcf(path: Path, veh: Reader) -> tuple[str, Kind]:
    """The MJCF's text and the known kind it declares (none declared: the quarter car)."""
    if path.stat().st_size > MAX_SCENARIO_BYTES * 8:
        raise veh.error("model", f"MJCF {path} is larger than {MAX_SCENARIO_BYTES * 8} bytes")
    try:
        text = path.read_text(encoding="utf-8-sig")
        root = ET.fromstring(text)
    except (OSError, UnicodeDecodeError) as exc:
        raise veh.error("model", f"cannot read MJCF {path.name} ({exc})") from None
    except ET.ParseError as exc:
        raise veh.error("model", f"MJCF {path.name}: not XML ({exc})"[:300]) from None
    declared = root.find(f"./custom/text[@name='{KIND_TEXT}']")
    name = DEFAULT_KIND if declared is None else declared.get("data", "")
    if name not in KINDS:
        raise veh.error(
            "model",
            f"MJCF {path.name} declares the unknown kind {name!r} (known: {', '.join(KINDS)})",
        )
    return text, KINDS[name]
