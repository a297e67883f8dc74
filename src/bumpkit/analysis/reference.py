r"""The reference picture: a plane truly displaced by its height field, ray traced in
numpy and shaded the way the surface programs shade (docs/lecture/01-lighting.md, docs/lecture/05-bump-mapping.md#55-normal-maps).

Per pixel: the view ray's hit with the height field (:func:`~bumpkit.analysis.tracer`),
optionally the hard shadow of the height field at the hit
(:func:`~bumpkit.analysis.shadowed`), then, at the hit's texture coordinate, the colour
map (RGBA8, bilinear), the normal map (RGBA8 ``0.5 n + 0.5``, bilinear, decoded and
normalised; +Y up as bumpkit makes it, the green flipped for ``normal_y = down``) turned into eye space by the
plane's frame, and Blinn-Phong with the eye-space light and half vectors:

    I = albedo (K_amb L_amb + light max(n.l, 0) K_diff L_diff) + light max(n.h, 0)^K_shi K_spec L_spec

with ``light`` 0 in shadow and 1 elsewhere, written to 8 bits. The shading normal is the
normal map's (as every technique here uses), so the picture's errors are those of the
hit point and the shadow alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.analysis.height_field import HeightField, bilinear
from bumpkit.analysis.plane_view import PlaneView, plane_view
from bumpkit.analysis.tracer import shadowed, trace


@dataclass(frozen=True)
class Reference:
    image: np.ndarray      # (H, W, 4) uint8, the scene's clear colour where the plane is not
    hit_uv: np.ndarray     # (H, W, 2), not wrapped
    hit_elevation: np.ndarray  # (H, W) texture units
    lit: np.ndarray        # (H, W) bool: the hit sees the light
    view: PlaneView


def _unorm8(x: np.ndarray) -> np.ndarray:
    return np.round(np.clip(x, 0.0, 1.0) * 255.0).astype(np.uint8)


def normal_texels(scene, kind: str = "up") -> np.ndarray:
    """The normal map texture's texels as the renderer uploads them (float, before decoding):
    the scene's own, or the ``kind`` made from its heights (:func:`bumpkit.maps.material_normal_map`)."""
    from bumpkit.maps import encode_unorm8, material_normal_map

    from bumpkit.render.scene_textures import signed_normals

    normal = scene.maps.normal if scene.maps.normal is not None else material_normal_map(scene.maps.height, nz=scene.nz, kind=kind)
    if scene.normal_format == "rgba8":
        texels = normal if normal.dtype == np.uint8 else encode_unorm8(normal)
        return texels.astype(np.float64) / 255.0
    return np.asarray(signed_normals(normal), np.float64)


def shade(scene, view: PlaneView, uv: np.ndarray, light: np.ndarray, uniforms: dict, *, normal_y: str = "up") -> np.ndarray:
    """Blinn-Phong of the normal-mapped surface at texture coordinates ``uv`` (module docstring)."""
    maps = scene.maps
    from bumpkit.gl.textures import as_rgba

    texels = maps.color if maps.color.dtype == np.uint8 else _unorm8(np.asarray(maps.color, np.float64))
    albedo = bilinear(as_rgba(texels).astype(np.float64) / 255.0, uv[..., 0], uv[..., 1],
                      wrap=maps.color_wrap == "repeat")
    texel = bilinear(normal_texels(scene), uv[..., 0], uv[..., 1])[..., :3]
    n = texel * 2.0 - 1.0 if scene.normal_format == "rgba8" else texel
    if normal_y == "down":
        n[..., 1] = -n[..., 1]
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    nn = n @ view.frame  # tangent -> eye: x t + y b + z n
    nn /= np.linalg.norm(nn, axis=-1, keepdims=True)
    nl = np.asarray(uniforms["light_eye"], np.float64)
    nl = nl / np.linalg.norm(nl)
    nh = nl - view.direction
    nh /= np.linalg.norm(nh, axis=-1, keepdims=True)
    u = {k: np.asarray(uniforms[k], np.float64) for k in ("lamb", "ldiff", "lspec", "kamb", "kdiff", "kspec")}
    light = np.asarray(light, np.float64)[..., None]
    diffuse = np.maximum(nn @ nl, 0.0)[..., None]
    specular = np.maximum(np.sum(nn * nh, axis=-1), 0.0)[..., None] ** float(uniforms["kshi"])
    color = albedo * (u["kamb"] * u["lamb"] + light * diffuse * u["kdiff"] * u["ldiff"]) \
        + light * specular * u["kspec"] * u["lspec"]
    return _unorm8(color)


def reference_image(scene, size: tuple[int, int], field: HeightField, uniforms: dict, *, normal_y: str = "up",
                    shadows: bool = False, phase: float = 0.0) -> Reference:
    """Ray trace and shade ``scene`` (a flat rectangle with mesh tangents, see
    :func:`~bumpkit.analysis.plane_view`) displaced by ``field``; ``uniforms`` are the
    lighting values the technique was drawn with (``technique_uniforms``)."""
    view = plane_view(scene, size, phase)
    hit_uv, hit_e = trace(field, view.uv0, view.view_ts)
    if shadows:
        nl = np.asarray(uniforms["light_eye"], np.float64)
        light_ts = view.frame @ (nl / np.linalg.norm(nl))
        lit = ~shadowed(field, hit_uv, hit_e, light_ts)
    else:
        lit = np.ones(view.covered.shape, dtype=bool)
    image = shade(scene, view, hit_uv, lit.astype(np.float64), uniforms, normal_y=normal_y)
    clear = _unorm8(np.asarray(scene.clear_color, np.float64))
    image = np.where(view.covered[..., None], image, clear).astype(np.uint8)
    return Reference(image=image, hit_uv=hit_uv, hit_elevation=hit_e, lit=lit, view=view)
