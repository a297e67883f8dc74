"""``KHR_lights_punctual``: the file's directional, point and spot lights, placed by the
nodes that hold them (docs/reference/lighting.md#the-files-lights).

Each light shines from its node's world position down the node's local -Z (directional
and spot lights; a point light shines every way); on a node scaled to 0 along that axis,
down -Z turned by the node chain's rotations alone (:func:`_direction`). The units are the extension's: a
directional light's ``intensity`` is an illuminance in lux (lm/m²), a point or spot light's
a luminous intensity in candela (lm/sr), so at distance ``d`` it gives

    E = colour · intensity · window(d) / d²,   window(d) = clamp(1 - (d / range)⁴, 0, 1)

(the window the extension recommends, 1 without a ``range``), and a spot light is
multiplied further by ``smoothstep(cos outer, cos inner, cos θ)``, θ the angle between the
spot's axis and the direction to the lit point, as the Khronos sample viewer does.
Defaults: colour white, intensity 1, no range, cone angles 0 and π/4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bumpkit.i18n import N_, Text
from bumpkit.mesh.gltf_nodes import world_orientation

if TYPE_CHECKING:
    from bumpkit.mesh.gltf_document import GltfDocument

EXTENSION = "KHR_lights_punctual"
LIGHT_TYPES = ("directional", "point", "spot")


@dataclass(frozen=True)
class PunctualLight:
    """One light of the file, in world space: ``position`` (its node's origin) and
    ``direction`` (unit, the way it shines: the node's -Z), ``colour`` linear RGB,
    ``intensity`` in lux (directional) or candela (point, spot), ``range`` None for none,
    the spot's cone angles in radians (a point light's are unused)."""

    name: str
    kind: str
    position: tuple[float, float, float]
    direction: tuple[float, float, float]
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    range: float | None = None
    inner_cone: float = 0.0
    outer_cone: float = math.pi / 4.0

    @property
    def radiance(self) -> tuple[float, float, float]:
        """colour · intensity: what the shaders multiply by the attenuation."""
        return tuple(float(c) * float(self.intensity) for c in self.colour)  # type: ignore[return-value]

    def cone_cosines(self) -> tuple[float, float]:
        """(cos outer, cos inner) for the smoothstep; a light without a cone gets (-2, -1),
        so every direction (cos θ >= -1) is fully inside."""
        if self.kind != "spot":
            return (-2.0, -1.0)
        return (math.cos(self.outer_cone), math.cos(self.inner_cone))

    def irradiance(self, point) -> tuple[np.ndarray, np.ndarray]:
        """(E, l) at world ``point``: the light's irradiance on a plane facing it (RGB,
        the module's formula) and the unit direction towards the light; the numpy twin of
        ``shaders/common/punctual_lights.glsl``."""
        point = np.asarray(point, np.float64)
        radiance = np.asarray(self.radiance, np.float64)
        if self.kind == "directional":
            return radiance, -np.asarray(self.direction, np.float64)
        to_light = np.asarray(self.position, np.float64) - point
        d = float(np.linalg.norm(to_light))
        l = to_light / d
        window = 1.0 if self.range is None else min(max(1.0 - (d / self.range) ** 4, 0.0), 1.0)
        outer, inner = self.cone_cosines()
        cos_theta = float(np.dot(-l, self.direction))
        t = min(max((cos_theta - outer) / (inner - outer), 0.0), 1.0)
        return radiance * window / (d * d) * (t * t * (3.0 - 2.0 * t)), l


def scene_lights(doc: GltfDocument, nodes, pose: dict | None = None) -> list[PunctualLight]:
    """The lights the scene's nodes hold (``nodes``: (index, world matrix), depth first,
    posed by ``pose``: node -> {path: value}), checked: a bad light is a one-line error
    naming the file and the light."""
    lights = ((doc.gltf.extensions or {}).get(EXTENSION) or {}).get("lights")
    if lights is None:
        lights = []
    if not isinstance(lights, list):
        raise doc.error(Text(N_("{extension}: lights must be a list"), extension=EXTENSION))
    out = []
    for index, world in nodes:
        node = doc.gltf.nodes[index]
        ref = (node.extensions or {}).get(EXTENSION)
        if ref is None:
            continue
        number = ref.get("light") if isinstance(ref, dict) else None
        if not isinstance(number, int) or isinstance(number, bool) or not 0 <= number < len(lights):
            raise doc.error(Text(N_("node {node}: {extension} light {light} does not exist (the file has {count})"),
                                 node=index, extension=EXTENSION, light=repr(number), count=len(lights)))
        out.append(_light(doc, lights[number], number, world, index, pose))
    return out


def _light(doc: GltfDocument, data, number: int, world: np.ndarray, node: int, pose: dict | None) -> PunctualLight:
    where = f"{EXTENSION} light {number}"
    if not isinstance(data, dict):
        raise doc.error(Text(N_("{where}: must be an object"), where=where))
    kind = data.get("type")
    if kind not in LIGHT_TYPES:
        raise doc.error(Text(N_("{where}: type {type} is none of {types}"),
                             where=where, type=repr(kind), types=', '.join(LIGHT_TYPES)))
    colour = _numbers(doc, where, "color", data.get("color", [1.0, 1.0, 1.0]), 3, low=0.0)
    (intensity,) = _numbers(doc, where, "intensity", [data.get("intensity", 1.0)], 1, low=0.0)
    light_range = data.get("range")
    if light_range is not None:
        (light_range,) = _numbers(doc, where, "range", [light_range], 1, low=0.0)
        if light_range <= 0.0:
            raise doc.error(Text(N_("{where}: range must be > 0"), where=where))
    inner, outer = 0.0, math.pi / 4.0
    if kind == "spot":
        spot = data.get("spot") or {}
        inner, outer = _numbers(doc, where, "spot cone angles",
                                [spot.get("innerConeAngle", 0.0), spot.get("outerConeAngle", math.pi / 4.0)], 2,
                                low=0.0)
        if not (inner < outer <= math.pi / 2.0):
            raise doc.error(Text(N_("{where}: spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2 (got "
                                    "{inner}, {outer})"), where=where, inner=f"{inner:g}", outer=f"{outer:g}"))
    direction = _direction(doc, where, kind, world, node, pose)
    name = data.get("name") if isinstance(data.get("name"), str) else f"light {number}"
    return PunctualLight(name=name, kind=kind, position=tuple(float(c) for c in world[:3, 3]),
                         direction=tuple(float(c) for c in direction), colour=tuple(colour),
                         intensity=intensity, range=light_range, inner_cone=inner, outer_cone=outer)


def _direction(doc: GltfDocument, where: str, kind: str, world: np.ndarray, node: int, pose: dict | None):
    """The way the light shines: ``normalize(M · (0, 0, -1))``, ``M`` the node's world 3×3;
    where ``M`` flattens that axis to nothing (a scale of 0 on the node or a parent), the
    node's world orientation (:func:`~bumpkit.mesh.gltf_nodes.world_orientation`: its
    rotations, the scales' sizes left out) of -Z instead; only a ``matrix`` node flattened
    to nothing leaves none, a one-line error. A point light's is unused: -Z."""
    minus_z = np.array([0.0, 0.0, -1.0])
    axis = world[:3, :3] @ minus_z
    length = float(np.linalg.norm(axis))
    if length > 1e-12:
        return axis / length
    if kind == "point":
        return minus_z
    orientation = world_orientation(doc, node, pose)
    if orientation is None:
        raise doc.error(Text(N_("{where}: its node's matrix is singular, so the light points nowhere"), where=where))
    return orientation @ minus_z


def _numbers(doc: GltfDocument, where: str, name: str, value, count: int, *, low: float) -> list[float]:
    try:
        numbers = [float(c) for c in value]
    except (TypeError, ValueError):
        raise doc.error(Text(N_("{where}: {name} must be {count} number(s)"),
                             where=where, name=name, count=count)) from None
    if len(numbers) != count or not all(math.isfinite(c) and c >= low for c in numbers):
        raise doc.error(Text(N_("{where}: {name} must be {count} finite number(s) >= {low}"),
                             where=where, name=name, count=count, low=f"{low:g}"))
    return numbers
