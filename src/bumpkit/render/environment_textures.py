"""A scene environment on one context: the GGX-prefiltered chain as one mipmapped float
texture and the nine irradiance coefficients, made once per environment
(:mod:`bumpkit.render.environment` computes them), the ``brdf_lut`` table (the split sum
and the sheen's albedo, :func:`~bumpkit.render.environment.brdf_table`) made once per
context, with or without an environment (the sheen reads it under a directional light
alone), and the one way a program is given them."""

from __future__ import annotations

import numpy as np

from bumpkit.gl.textures import ENVIRONMENT_SAMPLERS, SAMPLER_UNITS


class EnvironmentTextures:
    def __init__(self, ctx):
        self.ctx = ctx
        self._made: dict[int, tuple[object, dict]] = {}
        self._table = None  # the brdf_lut texture, one for every environment

    def get(self, scene) -> dict:
        """The textures and values of ``scene``'s environment; without one, the ``brdf_lut``
        table alone."""
        from bumpkit.gl.textures import float_texture_levels
        from bumpkit.render.environment import brdf_table, resolve

        if self._table is None:
            self._table = float_texture_levels(self.ctx, [brdf_table()], repeat_x=False, dtype="f4")
        env = resolve(scene.environment)
        if env is None:
            return {"brdf_lut": self._table}
        entry = self._made.get(id(env))
        if entry is None or entry[0] is not env:
            lighting = env.lighting()
            textures = {
                "environment_specular": float_texture_levels(self.ctx, list(lighting.specular), repeat_x=True),
                "sh_irradiance": np.ascontiguousarray(lighting.irradiance, np.float32).tobytes(),
                "environment_levels": float(len(lighting.specular)),
            }
            if entry is not None:
                entry[1]["environment_specular"].release()
            entry = (env, textures)
            self._made[id(env)] = entry
        return {**entry[1], "brdf_lut": self._table}

    def release(self) -> None:
        for _, textures in self._made.values():
            textures["environment_specular"].release()
        self._made.clear()
        if self._table is not None:
            self._table.release()
            self._table = None


def bind_environment(program, active: frozenset, environment: dict, view: np.ndarray) -> None:
    """Give ``program`` the environment: its samplers on their units, the irradiance
    coefficients, the chain's level count, and ``eye_to_world``, the view's rotation
    turned back (eye-space vectors to the environment's world: :math:`R^T` of the view's
    upper 3 x 3), for whichever of them the program reads."""
    missing = (ENVIRONMENT_SAMPLERS & active) - environment.keys()
    if missing:
        raise ValueError(f"a program samples the environment ({', '.join(sorted(missing))}), but the scene has none")
    for name in ENVIRONMENT_SAMPLERS & active:
        program[name].value = SAMPLER_UNITS[name]
        environment[name].use(SAMPLER_UNITS[name])
    if "sh_irradiance" in active:
        program["sh_irradiance"].write(environment["sh_irradiance"])
    if "environment_levels" in active:
        program["environment_levels"].value = environment["environment_levels"]
    if "eye_to_world" in active:
        program["eye_to_world"].write(np.asarray(view[:3, :3].T, np.float32).T.tobytes())  # column-major
