"""The tool file (YAML): a welding torch on a robot's flange, every pose in the flange frame
(z out of the flange), lengths in metres, angles as a case file's (R = Rz(yaw) Ry(pitch)
Rx(roll), ``rpy_deg`` or ``rpy_rad``):

    tip: {xyz_m: [0.04, 0, 0.20], rpy_deg: [0, 45, 0]}   # the contact tip; its z is the wire
    mass_kg: 1.5                       # torch and bracket (optional, default 0)
    com_m: [0.03, 0, 0.08]             # their centre of mass (default the flange's origin)
    inertia_kg_m2: [0.00335, 0.00335, 0.0003, 0, 0, 0]  # ixx iyy izz ixy ixz iyz about it (default 0)
    torch:                             # collision shapes: cylinder (along its z), sphere, box
      - {kind: cylinder, radius_m: 0.02, length_m: 0.16, pose: {xyz_m: [0, 0, 0.08]}}
    nozzle:                            # the shapes that may touch the workpiece (its last 0.03 m)
      - {kind: cylinder, radius_m: 0.01, length_m: 0.03, pose: {xyz_m: [0.029, 0, 0.189], rpy_deg: [0, 45, 0]}}
    camera:                            # optional; without it the URDF's camera stays
      - {kind: box, size_m: [0.03, 0.03, 0.05], pose: {xyz_m: [0.04, 0, 0.11]}}

The wire's stick-out beyond the contact tip is the case's welding parameter, not the
tool's. Unknown keys are errors, as in a case file.
"""

from pathlib import Path
from typing import Annotated, Literal, Optional, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .case_schema import Number, PoseSpec, Size, Vec3

MAX_TOOL_FILE_BYTES = 1 << 20
MAX_SHAPES = 64  # per group: a torch, not a scanned mesh


class ToolFileError(ValueError):
    """A tool file that cannot be read or does not validate; one line naming file and field."""


class _Strict(BaseModel):  # as a case file's: unknown keys and non-finite numbers are errors
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class _ShapeSpec(_Strict):
    pose: PoseSpec = PoseSpec()


class CylinderShape(_ShapeSpec):
    kind: Literal["cylinder"]
    radius_m: Size
    length_m: Size


class SphereShape(_ShapeSpec):
    kind: Literal["sphere"]
    radius_m: Size


class BoxShape(_ShapeSpec):
    kind: Literal["box"]
    size_m: tuple[Size, Size, Size]


Shape = Annotated[Union[CylinderShape, SphereShape, BoxShape], Field(discriminator="kind")]
Shapes = Annotated[list[Shape], Field(max_length=MAX_SHAPES)]
OptShapes = Optional[Shapes]  # an alias: pydantic evaluates it at run time, also on Python 3.9
Mass = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1000)]


class ToolSpec(_Strict):
    tip: PoseSpec
    mass_kg: Mass = 0.0
    com_m: Vec3 = (0.0, 0.0, 0.0)
    inertia_kg_m2: tuple[Number, Number, Number, Number, Number, Number] = (0.0,) * 6
    torch: Shapes = []
    nozzle: Shapes = []
    camera: OptShapes = None


def _where(loc) -> str:
    out = ""
    for part in loc:
        if part in ("cylinder", "sphere", "box"):
            continue  # pydantic's tag of a discriminated union, not a key of the file
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def read_tool_file(path: Path) -> ToolSpec:
    """The validated tool file; ToolFileError naming the file and the first bad field."""
    try:
        if path.stat().st_size > MAX_TOOL_FILE_BYTES:
            raise ToolFileError(f"{path}: a tool file of more than {MAX_TOOL_FILE_BYTES} bytes")
        data = yaml.safe_load(path.read_text())
    except OSError as e:
        raise ToolFileError(f"{path}: cannot read the tool file ({e.strerror or e})") from None
    except yaml.YAMLError as e:
        raise ToolFileError(f"{path}: not valid YAML ({' '.join(str(e).split())})") from None
    if not isinstance(data, dict):
        raise ToolFileError(f"{path}: expected a mapping with tip: (the contact tip's pose in the flange frame)")
    try:
        return ToolSpec.model_validate(data)
    except ValidationError as err:
        e = err.errors()[0]
        what = "unknown key" if e["type"] == "extra_forbidden" else "missing field" if e["type"] == "missing" \
            else e["msg"].removeprefix("Value error, ")
        more = f" (and {len(err.errors()) - 1} more errors)" if len(err.errors()) > 1 else ""
        raise ToolFileError(f"{path}: {_where(e['loc'])}: {what}{more}") from None


__all__ = ["BoxShape", "CylinderShape", "SphereShape", "ToolFileError", "ToolSpec", "read_tool_file"]
