"""The schema of a case file (YAML), as pydantic models.

Units are in the keys (``_m``, ``_deg``, ``_rad``, ``_cm_min``); unknown keys are errors so
that a misspelt key cannot silently fall back to a default. Geometry (normals, arcs) is
checked here by building the seam segments, so that an error names its field.

Every number is finite (issue 16: an infinite box or a NaN pose passed validation) and
strict: a YAML ``true`` or ``"1.5"`` is not a number. Assumptions taken for the bounds
below (a welding cell, not a universe): coordinates and sizes within ``MAX_COORD_M``,
angles of a pose or an arc within one turn, mesh scales within ``MAX_SCALE``, travel
speeds up to ``MAX_SPEED_CM_MIN``; they keep numbers such as 1e300 out of FCL, Eigen and
the path sampler.
"""

import math
from typing import Annotated, Literal, Optional, Union

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator

from .case_expressions import MAX_PARAMETERS, reserved
from .case_meshes import convexity_error
from .seams import Arc, Line

MAX_COORD_M = 1000.0  # |coordinate| and sizes, metres: far beyond any welding cell
MAX_SCALE = 1000.0  # mesh scale: a file in km read as m is already absurd
MAX_SPEED_CM_MIN = 10000.0  # 100 m/min, ten times the fastest robot welding
MAX_CONTOUR_FACTOR = 10.0
# issue 30: what the torch frame can be built from (weldcpp.torch). Drag: tool x is the
# travel projected normal to the wire, of length cos(drag); at 90 deg the wire runs along
# the travel and the frame is arbitrary (drag 90 passed and gave a frame of rounding
# noise). Beyond 80 deg the wire is within 10 deg of the travel. Tilt: at 0 the wire lies
# in surface 1; below 5 deg it grazes it.
DRAG_LIMIT_DEG = 80.0
TILT_MIN_DEG = 5.0
# issue 30: the smallest arc radius: below a millimetre (less than the wire's diameter)
# the torch turns round its tip almost in place (an arc of 1e-9 m passed the schema).
MIN_ARC_RADIUS_M = 0.001
# spec/welding.md "Criteria of the application cases": the criterion of each number.
CRITERIA = {1: "max_weldable_height", 2: "max_weldable_length", 3: "max_cartesian_speed",
            4: "feasible_quarters", 5: "postures_per_seam"}

# A finite number (int or float, not bool or string) and its bounded variants.
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Coord = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-MAX_COORD_M, le=MAX_COORD_M)]
Size = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_COORD_M)]
Degrees = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-360.0, le=360.0)]
Radians = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-2 * math.pi, le=2 * math.pi)]
Vec3 = tuple[Coord, Coord, Coord]
# Aliases, not annotations: pydantic evaluates these at run time, also on Python 3.9.
OptDeg3 = Optional[tuple[Degrees, Degrees, Degrees]]
OptRad3 = Optional[tuple[Radians, Radians, Radians]]
OptPair = Optional[tuple[str, str]]
OptName = Optional[Annotated[str, Field(min_length=1, max_length=4096)]]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class PoseSpec(_Strict):
    """A placement: position and roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll)
    (spec/robots.md), the angles in degrees or radians (one of the two)."""

    xyz_m: Vec3 = (0.0, 0.0, 0.0)
    rpy_deg: OptDeg3 = None
    rpy_rad: OptRad3 = None

    @model_validator(mode="after")
    def _one_angle_unit(self):
        if self.rpy_deg is not None and self.rpy_rad is not None:
            raise ValueError("give rpy_deg or rpy_rad, not both")
        return self

    @property
    def rpy(self) -> Vec3:
        if self.rpy_rad is not None:
            return self.rpy_rad
        return tuple(math.radians(a) for a in (self.rpy_deg or (0.0, 0.0, 0.0)))


class _ObjectSpec(_Strict):
    """Common to scene objects: ``workpiece`` false marks a fixture or obstacle, which
    the nozzle may not touch (spec/robots.md: only the workpiece is exempt)."""

    workpiece: bool = True


class BoxSpec(_ObjectSpec):
    kind: Literal["box"]
    size_m: tuple[Size, Size, Size]
    pose: PoseSpec = PoseSpec()


class CylinderSpec(_ObjectSpec):
    """A solid cylinder along its local z, centred on its pose."""

    kind: Literal["cylinder"]
    radius_m: Size
    length_m: Size
    pose: PoseSpec = PoseSpec()


class MeshSpec(_ObjectSpec):
    """A mesh file (any format assimp reads), relative to the case file."""

    kind: Literal["mesh"]
    path: str
    scale: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=MAX_SCALE)] = 1.0
    pose: PoseSpec = PoseSpec()


MAX_OUTLINE_POINTS = 256  # an extrusion's outline: a profile, not a scanned mesh


class ExtrusionSpec(_ObjectSpec):
    """A straight prism: a convex polygon ``outline_m`` in the plane of the two axes other
    than ``along`` (in their order: x then z for ``along: y``), extruded over ``span_m``
    along ``along``, all in the object's frame. It becomes a mesh (weldcpp.case_meshes), so
    that a profile's dimensions can be parameters (case 5's sniped stiffener)."""

    kind: Literal["extrusion"]
    along: Literal["x", "y", "z"]
    outline_m: list[tuple[Coord, Coord]] = Field(min_length=3, max_length=MAX_OUTLINE_POINTS)
    span_m: tuple[Coord, Coord]
    pose: PoseSpec = PoseSpec()

    @model_validator(mode="after")
    def _prism(self):
        if not self.span_m[0] < self.span_m[1]:
            raise ValueError(f"span_m: expected start < end, got {list(self.span_m)}")
        error = convexity_error(self.outline_m)
        if error:
            raise ValueError(f"outline_m: {error}")
        return self


SceneObjectSpec = Annotated[Union[BoxSpec, CylinderSpec, MeshSpec, ExtrusionSpec], Field(discriminator="kind")]


class BaseSpec(PoseSpec):
    """A robot base placement and the scene object it is bolted to."""

    mounted_on: str


class _SegmentSpec(_Strict):
    """Common to segments: the two surface normals, and whether it is a contour (the turn
    around the end of a plate, welded faster). The geometry is checked by building it."""

    n1: Vec3
    n2: Vec3
    contour: bool = False

    @model_validator(mode="after")
    def _geometry(self):
        self.build()
        return self


class LineSpec(_SegmentSpec):
    kind: Literal["line"]
    start_m: Vec3
    end_m: Vec3

    def build(self) -> Line:
        return Line(self.start_m, self.end_m, self.n1, self.n2, self.contour)


class ArcSpec(_SegmentSpec):
    """A circular arc; ``n1``, ``n2`` are the normals at its start and turn with it."""

    kind: Literal["arc"]
    center_m: Vec3
    axis: Vec3
    start_m: Vec3
    sweep_deg: Degrees  # at most one full turn (a closed circle)

    @model_validator(mode="after")
    def _radius(self):
        r = math.dist(self.start_m, self.center_m)
        if not r >= MIN_ARC_RADIUS_M:
            raise ValueError(f"arc radius |start_m - center_m| = {r:.6g} m: expected at least {MIN_ARC_RADIUS_M:g} m "
                             f"(the torch would turn round its tip in place)")
        return self

    def build(self) -> Arc:
        return Arc(self.center_m, self.axis, self.start_m, math.radians(self.sweep_deg), self.n1, self.n2,
                   self.contour)


SegmentSpec = Annotated[Union[LineSpec, ArcSpec], Field(discriminator="kind")]


class SeamSpec(_Strict):
    """An ordered chain of segments; ``surfaces`` names the scene objects of n1 and n2."""

    segments: list[SegmentSpec] = Field(min_length=1)
    surfaces: OptPair = None


class Range(_Strict):
    """A welding parameter: its default and the range a study may move it in."""

    default: Number
    min: Number
    max: Number

    @model_validator(mode="after")
    def _ordered(self):
        if not self.min <= self.default <= self.max:
            raise ValueError(f"expected min <= default <= max, got {self.min} <= {self.default} <= {self.max}")
        return self


def _within(lo: float, hi: float, lo_open: bool = False, why: str = ""):
    """A validator keeping a Range inside the physically meaningful interval."""

    def check(r: Range) -> Range:
        if (r.min <= lo if lo_open else r.min < lo) or r.max > hi:
            raise ValueError(f"range [{r.min}, {r.max}] must lie in {'(' if lo_open else '['}{lo:g}, {hi:g}]"
                             + (f" ({why})" if why else ""))
        return r

    return check


class WeldingSpec(_Strict):
    """Welding parameters (spec/welding.md defaults and the paper's usual ranges)."""

    tilt_deg: Annotated[Range, AfterValidator(_within(TILT_MIN_DEG, 90, why=(
        f"below {TILT_MIN_DEG:g} deg the wire grazes surface 1")))] = Range(default=45, min=40, max=50)
    drag_deg: Annotated[Range, AfterValidator(_within(-DRAG_LIMIT_DEG, DRAG_LIMIT_DEG, why=(
        f"beyond {DRAG_LIMIT_DEG:g} deg the wire runs along the travel and the torch frame is undefined")))] = Range(
        default=7, min=-10, max=15)
    stick_out_m: Annotated[Range, AfterValidator(_within(0, 1))] = Range(default=0.015, min=0.010, max=0.020)
    speed_cm_min: Annotated[Range, AfterValidator(_within(0, MAX_SPEED_CM_MIN, lo_open=True))] = Range(
        default=90, min=15, max=90)
    # spec/welding.md: the transition length is a parameter in [0.02, 0.20] m (a very short
    # one would turn the torch almost in place).
    corner_transition_m: Annotated[Range, AfterValidator(_within(0.02, 0.20))] = Range(
        default=0.20, min=0.02, max=0.20)
    # spec/welding.md "contour": the end transition is 0 (the arc's own rule frames) to
    # 0.20 m. Optional, with the spec's default, so that a case file written before it
    # loads (and gets the spec's default turn around a contour arc).
    end_transition_m: Annotated[Range, AfterValidator(_within(0, 0.20))] = Range(default=0.20, min=0, max=0.20)
    contour_speed_factor: Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0,
                                                 le=MAX_CONTOUR_FACTOR)] = 1.15
    # spec/welding.md sampling limits: a case may sample finer, never coarser.
    max_step_m: Number = Field(default=0.002, gt=0, le=0.002)
    max_rotation_deg: Number = Field(default=0.5, gt=0, le=0.5)


class CriterionSpec(_Strict):
    """The case's criterion (spec/welding.md, criteria of the application cases)."""

    number: int = Field(strict=True, ge=1, le=5)  # strict: YAML's true is not criterion 1
    name: Literal[tuple(CRITERIA.values())]
    description: str = ""

    @model_validator(mode="after")
    def _name_of_number(self):
        if CRITERIA[self.number] != self.name:
            raise ValueError(f"criterion {self.number} is {CRITERIA[self.number]!r}, not {self.name!r} "
                             f"(docs/welding.md, the criteria)")
        return self


class PictureSpec(_Strict):
    """The camera of ``weldcpp show``."""

    elev_deg: Degrees = 25.0
    azim_deg: Degrees = -60.0


class ParameterSpec(_Strict):
    """A case parameter (a dimension the case had to guess): its nominal value, the range a
    study may move it in, and a one-line reason for both."""

    nominal: Number
    min: Number
    max: Number
    reason: str = Field(min_length=1, max_length=300, pattern=r"^[^\n]*\S[^\n]*$")

    @model_validator(mode="after")
    def _ordered(self):
        if not self.min <= self.nominal <= self.max:
            raise ValueError(f"expected min <= nominal <= max, got {self.min} <= {self.nominal} <= {self.max}")
        return self


def _parameter_names(parameters: dict) -> dict:
    if len(parameters) > MAX_PARAMETERS:
        raise ValueError(f"{len(parameters)} parameters (at most {MAX_PARAMETERS})")
    for name in parameters:
        why = reserved(name)
        if why:
            raise ValueError(f"parameter name {name[:64]!r}: {why}")
    return parameters


Parameters = Annotated[dict[str, ParameterSpec], AfterValidator(_parameter_names)]


class ParametersSpec(_Strict):
    """The ``parameters:`` block alone (read before the expressions that use it)."""

    parameters: Parameters = {}


class CaseSpec(_Strict):
    id: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    title: str
    scene: dict[str, SceneObjectSpec] = Field(min_length=1)
    bases: dict[str, BaseSpec] = Field(min_length=1)
    seams: dict[str, SeamSpec] = Field(min_length=1)
    welding: WeldingSpec = WeldingSpec()
    criterion: CriterionSpec
    picture: PictureSpec = PictureSpec()
    parameters: Parameters = {}  # already substituted into scene, bases and seams
    # The robot and the tool this case is welded with (weldcpp.robot_options): the defaults
    # of a command's --robot and --tool; a bundled name or a URDF path, and a pose, link
    # name or tool file (weldcpp.tools), paths relative to the case file.
    robot: OptName = None
    tool: OptName = None

    @model_validator(mode="after")
    def _references(self):
        for name, base in self.bases.items():
            if base.mounted_on not in self.scene:
                raise ValueError(f"bases.{name}.mounted_on: no scene object {base.mounted_on!r} "
                                 f"(scene has {', '.join(self.scene)})")
        for name, seam in self.seams.items():
            for obj in seam.surfaces or ():
                if obj not in self.scene:
                    raise ValueError(f"seams.{name}.surfaces: no scene object {obj!r}")
        return self
