"""An airframe folder: its JSBSim model, its metadata, and the checks made before JSBSim sees it.

One folder is one airframe: `<dir>/<name>.xml` (the JSBSim model, named after the folder),
`<dir>/Engines/` and `<dir>/Systems/`, and `<dir>/airframe.toml`, the few facts skysurf needs
that JSBSim does not carry (battery capacity, limits, camera angle, climb throttle, and how
guidance flies it: its circling bank and climb airspeed). Another
airframe is another folder, not other code.
"""

from __future__ import annotations

import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from skysurf.errors import AirframeError

METADATA_FILE = "airframe.toml"
DEFAULT_AIRFRAME = "phoenix2400"


def bundled_aircraft_dir() -> Path:
    """The folder of bundled airframes: skysurf/aircraft when installed, aircraft/ in a checkout."""
    package = Path(__file__).resolve().parents[1]
    installed = package / "aircraft"
    return installed if installed.is_dir() else package.parent / "aircraft"


class _Frozen(BaseModel):
    # NaN and the infinities are refused: an infinite battery or airspeed limit is no airframe
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class AirframeInfo(_Frozen):
    description: str = ""


class BatteryInfo(_Frozen):
    capacity_wh: float = Field(50.0, gt=0)
    volts: float = Field(11.1, gt=0)


class LimitsInfo(_Frozen):
    bank_max_deg: float = Field(45.0, gt=0, lt=80)
    airspeed_min_mps: float = Field(7.5, gt=0)
    airspeed_max_mps: float = Field(20.0, gt=0)
    pitch_max_deg: float = Field(20.0, gt=0, lt=60)

    @model_validator(mode="after")
    def _speeds_ordered(self) -> LimitsInfo:
        if self.airspeed_min_mps >= self.airspeed_max_mps:
            raise ValueError("airspeed_min_mps must be below airspeed_max_mps")
        return self


class CameraInfo(_Frozen):
    fov_deg: float = Field(60.0, gt=0, lt=180)


class MotorInfo(_Frozen):
    climb_throttle: float = Field(0.8, gt=0, le=1)


class GuidanceInfo(_Frozen):
    """How guidance flies this airframe: no code default, every airframe states its own."""

    circling_bank_deg: float = Field(gt=0, lt=80)  # thermalling bank; HwH's turn-rate limit
    climb_airspeed_mps: float = Field(gt=0)  # airspeed commanded in a powered climb

    def conflict(self, limits: LimitsInfo) -> tuple[str, str] | None:
        """(key, what is wrong) when these values break the airframe's limits."""
        if self.circling_bank_deg > limits.bank_max_deg:
            return "guidance.circling_bank_deg", "must not exceed limits.bank_max_deg"
        if not limits.airspeed_min_mps <= self.climb_airspeed_mps <= limits.airspeed_max_mps:
            return "guidance.climb_airspeed_mps", "must lie within the limits' airspeeds"
        return None


class AirframeMetadata(_Frozen):
    """The contents of `airframe.toml`; every key checked. Every section but [guidance] is
    optional (code defaults)."""

    airframe: AirframeInfo = AirframeInfo()
    battery: BatteryInfo = BatteryInfo()
    limits: LimitsInfo = LimitsInfo()
    camera: CameraInfo = CameraInfo()
    motor: MotorInfo = MotorInfo()
    guidance: GuidanceInfo


def _pydantic_key(err: dict) -> str:
    return ".".join(str(p) for p in err["loc"]) or "(file)"


@dataclass(frozen=True)
class Airframe:
    """A validated airframe folder (paths only; JSBSim is not touched here)."""

    folder: Path

    @property
    def name(self) -> str:
        return self.folder.name

    @property
    def model_xml(self) -> Path:
        return self.folder / f"{self.name}.xml"

    @property
    def engines_dir(self) -> Path:
        return self.folder / "Engines"

    @property
    def systems_dir(self) -> Path:
        return self.folder / "Systems"

    @cached_property
    def metadata(self) -> AirframeMetadata:
        return load_metadata(self.folder / METADATA_FILE)

    def xml_files(self) -> list[Path]:
        return sorted(p for p in self.folder.rglob("*.xml") if p.is_file())


def resolve_airframe(folder: str | Path | None = None) -> Airframe:
    """Check an airframe folder before JSBSim reads it; raise AirframeError naming the file."""
    path = Path(folder) if folder is not None else bundled_aircraft_dir() / DEFAULT_AIRFRAME
    if not path.exists():
        raise AirframeError(path, "airframe folder not found")
    if not path.is_dir():
        raise AirframeError(path, "not a folder (--aircraft takes an airframe folder)")
    af = Airframe(path.resolve())
    if not af.model_xml.is_file():
        raise AirframeError(
            path, f"no model file {af.model_xml.name} (the JSBSim file is named after its folder)"
        )
    for xml in af.xml_files():
        check_xml(xml)
    root = ET.parse(af.model_xml).getroot()
    if root.tag != "fdm_config":
        raise AirframeError(af.model_xml, f"root element is <{root.tag}>, expected <fdm_config>")
    _ = af.metadata  # validates airframe.toml now, not mid-run
    return af


def check_xml(path: Path) -> None:
    """Parse one XML file in Python so a malformed one gets a one-line message with its line."""
    try:
        ET.parse(path)
    except ET.ParseError as exc:
        line, col = exc.position
        msg = str(exc).split(":")[0]
        raise AirframeError(path, f"malformed XML at line {line}, column {col}: {msg}") from None


def load_metadata(path: Path) -> AirframeMetadata:
    """Read and validate `airframe.toml` (it must exist: [guidance] has no code default)."""
    if not path.exists():
        raise AirframeError(path, "not found; an airframe folder states its [guidance] here")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise AirframeError(path, "not a UTF-8 text file") from None
    except OSError as exc:
        raise AirframeError(path, f"cannot read the file: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise AirframeError(path, f"malformed TOML: {exc}") from None
    try:
        meta = AirframeMetadata.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise AirframeError(path, err["msg"], key=_pydantic_key(err)) from None
    if (bad := meta.guidance.conflict(meta.limits)) is not None:
        raise AirframeError(path, bad[1], key=bad[0])
    return meta
