"""What the shading computed at one pixel: the tangent frame, the light, view and half
vectors in eye and tangent space, the normal-map texel and its decode, and the terms of
the Blinn-Phong sum (docs/lecture/01-lighting.md, docs/lecture/05-bump-mapping.md), all read from the GPU (:class:`Probe`).

The dot products are formed here from the vectors the GPU reported (the tangent-space
ones, in which the lecture's path shades); the terms are the GPU's own (probe.py), so
``ambient + diffuse + specular`` is the shaded colour the picture was made from.
"""

from __future__ import annotations

import numpy as np

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text

GROUPS = ("uv", "position_eye", "light_ts", "half_ts", "view_ts", "normal_ts", "tangent_eye", "bitangent_eye",
          "normal_eye", "light_eye", "view_eye", "half_eye", "albedo", "specular_color")


def _vec(values, n: int = 3) -> list[float]:
    return [float(v) for v in np.asarray(values)[:n]]


def _unit(v: np.ndarray) -> np.ndarray:
    length = float(np.linalg.norm(v))
    return v / length if length > 0 else v


def decode_formula(scene, params: dict) -> str:
    """The decode ``shaders/common/normal_decode.glsl`` applies, in words."""
    signed = scene.normal_format != "rgba8"
    n = "texel.xyz" if signed else "2 texel.xyz - 1"
    flip = str(params.get("normal_y", "up")) == "down"
    return f"n = {n}{'; n.y = -n.y' if flip else ''}; n.xy *= normal_scale; n = normalize(n)"


def read_shading(probe, pixel: tuple[int, int]) -> dict:
    """The shading at ``pixel`` as JSON-ready data (module docstring)."""
    v = {name: probe.at(name, pixel).astype(np.float64) for name in GROUPS}
    if v["position_eye"][3] < 0.5:
        raise InputError(Text(N_("pixel {pixel},{pixel2} shows no surface of {name} (background)"), pixel=pixel[0], pixel2=pixel[1], name=probe.technique.name))
    mesh_frame = "USE_VERTEX_TANGENT" in dict(probe.recipe.defines)
    t, b, n = v["tangent_eye"][:3], v["bitangent_eye"][:3], v["normal_eye"][:3]
    normal_ts = v["normal_ts"][:3]
    light_ts, half_ts, view_ts = v["light_ts"][:3], v["half_ts"][:3], v["view_ts"][:3]
    perturbed = _unit(normal_ts[0] * t + normal_ts[1] * b + normal_ts[2] * n)
    terms = probe.terms(pixel)
    out = {
        "uv": {"shaded_at": _vec(v["uv"], 2), "polygon": _vec(v["uv"][2:], 2)},
        "frame": {
            "source": "mesh tangents (per pixel, MikkTSpace rules)" if mesh_frame
            else "the lecture's sphere formula t = normalize(n.z, 0, -n.x), b = n x t, from the interpolated normal",
            "tangent_eye": _vec(t), "bitangent_eye": _vec(b), "normal_eye": _vec(n),
            "handedness": float(v["tangent_eye"][3]) if mesh_frame else None,
        },
        "eye_space": {"light": _vec(v["light_eye"]), "view": _vec(v["view_eye"]), "half": _vec(v["half_eye"]),
                      "normal": _vec(perturbed), "position": _vec(v["position_eye"])},
        "tangent_space": {"light": _vec(light_ts), "view": _vec(view_ts), "half": _vec(half_ts), "normal": _vec(normal_ts)},
        "lighting": {
            "n_dot_l": float(np.dot(normal_ts, light_ts)), "n_dot_h": float(np.dot(normal_ts, half_ts)),
            "shininess": float(v["half_ts"][3]), "lit": float(v["light_ts"][3]),
            "specular_mask": float(v["view_ts"][3]), "front_facing": bool(v["normal_ts"][3] > 0.5),
            "albedo": _vec(v["albedo"], 4), "specular_color": _vec(v["specular_color"], 4),
            "terms": {name: _vec(terms[name]) for name in ("ambient", "diffuse", "specular")},
            "shaded": _vec(terms["shaded"], 4),
        },
    }
    if probe.technique.reads_normal_map:
        texel = probe.at("normal_texel", pixel).astype(np.float64)
        decoded = probe.at("normal_decoded", pixel).astype(np.float64)
        out["normal_map"] = {"format": probe.scene.normal_format, "texel": _vec(texel, 4), "decoded": _vec(decoded),
                             "normal_scale": float(decoded[3]), "decode": decode_formula(probe.scene, probe.params)}
    return out
