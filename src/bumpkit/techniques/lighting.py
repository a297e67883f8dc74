"""The lighting core's parameters (docs/lecture/01-lighting.md), shared by every technique.

Defaults are ggsample09.frag's constants; each is the uniform of the same name in
``shaders/common/lighting.glsl``.
"""

from bumpkit.techniques.model import Parameter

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
)
