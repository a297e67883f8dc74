"""The lighting cores' parameters (docs/lecture/01-lighting.md), shared by every technique.

``lighting`` picks the core: the lecture's Blinn-Phong (``shaders/common/lighting.glsl``,
the default: every preset is lit as the lecture lights it) or glTF 2.0's
metallic-roughness BRDF (``shaders/common/pbr.glsl``, the default of glTF models). The
Blinn-Phong defaults are ggsample09.frag's constants; each parameter is the uniform of
the same name (``shaders/common/material.glsl``).
"""

import math

from bumpkit.techniques.model import Choice, Parameter
from bumpkit.validation import TONE_MAPS

LIGHTING_CORES = {"blinn-phong": {}, "pbr": {"LIGHTING_PBR": 1}}
"""The ``lighting`` choice's options and the defines each builds the programs with."""

# each tone map but none builds the programs with TONE_MAP_<NAME> (shaders/common/color.glsl)
TONE_MAP = Choice("tone_map", {name: {} if name == "none" else {f"TONE_MAP_{name.upper()}": 1} for name in TONE_MAPS}, "neutral",
                  "pbr core (and --background env): how linear light becomes the picture before sRGB encoding: "
                  "none (clamped), aces (Hill's ACES filmic fit), neutral (Khronos PBR Neutral)")

LIGHTING = Choice("lighting", LIGHTING_CORES, "blinn-phong",
                  "the lighting core: blinn-phong, the lecture's (§1); pbr, glTF 2.0's metallic-roughness BRDF "
                  "(GGX, Smith height-correlated, Schlick; the default of glTF models)")

LIGHT_EYE = Parameter("light_eye", (4.0, 5.0, 6.0), -1000.0, 1000.0, "direction towards the (directional) light, eye space",
                      components=3, direction=True)
"""The light's direction: the Scene's ``light_eye`` and every technique's parameter of that name."""

LIGHTING_PARAMETERS = (
    Parameter("lamb", (0.2, 0.2, 0.2, 1.0), 0.0, 16.0, "L_amb: ambient light colour", components=4),
    Parameter("ldiff", (1.0, 1.0, 1.0, 0.0), 0.0, 16.0, "L_diff: diffuse light colour", components=4),
    Parameter("lspec", (1.0, 1.0, 1.0, 0.0), 0.0, 16.0, "L_spec: specular light colour", components=4),
    Parameter("kamb", (0.6, 0.6, 0.6, 1.0), 0.0, 1.0, "K_amb: ambient reflectance (times the colour map)", components=4),
    Parameter("kdiff", (0.6, 0.6, 0.6, 1.0), 0.0, 1.0, "K_diff: diffuse reflectance (times the colour map)", components=4),
    Parameter("kspec", (0.4, 0.4, 0.4, 1.0), 0.0, 1.0, "K_spec: specular reflectance (times the specular map)", components=4),
    Parameter("kshi", 40.0, 1.0, 1024.0, "K_shi: shininess, the Blinn-Phong exponent (the gloss map overrides it)"),
    LIGHT_EYE,
    LIGHTING,
    Parameter("metallic", 0.0, 0.0, 1.0, "pbr core: 0 dielectric, 1 metal (glTF metallicFactor; a model's own by default)"),
    Parameter("roughness", 0.5, 0.0, 1.0, "pbr core: perceptual roughness (glTF roughnessFactor; a model's own by default)"),
    Parameter("light_intensity", math.pi, 0.0, 100.0,
              "pbr core: the light's irradiance E (pi: a white matte surface facing the light reflects 1)"),
    Parameter("environment_intensity", 1.0, 0.0, 64.0, "pbr core: scales the environment's light (and the background)"),
    TONE_MAP,
)

SHARED_UNIFORM_DEFAULTS = {p.name: p.default for p in LIGHTING_PARAMETERS if isinstance(p, Parameter) and p.uniform}
"""Every shared uniform's default, sent with every draw (the GLSL initialisers are not relied on)."""
