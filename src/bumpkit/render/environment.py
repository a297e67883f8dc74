"""Environments for image-based lighting: the built-in studio, an environment's radiance
(files are read by :func:`bumpkit.scenes.look.load_environment`), and what the glTF core
needs of them (``shaders/common/environment.glsl``).

An :class:`Environment` is equirectangular linear radiance (:mod:`bumpkit.maps.environment_light`
has the convention). Its :meth:`~Environment.lighting` (the GGX-prefiltered chain and the
nine irradiance coefficients), :func:`split_sum_table` and the built-in studio's radiance
are computed once per process and kept in the disk cache (:mod:`bumpkit.cache`), so a
second run pays nothing.

A scene's ``environment`` is ``"default"`` (the studio), ``None`` (punctual light only) or
an :class:`Environment`.
"""

from __future__ import annotations

import functools
import threading
from dataclasses import dataclass, field

import numpy as np

from bumpkit.maps import environment_light as ibl

SPECULAR_LEVELS = 6
"""Mip levels of the prefiltered chain: level k is roughness k / (levels - 1)."""
SPECULAR_WIDTH = 256
LUT_SIZE = 64
STUDIO_WIDTH = 512


@dataclass(frozen=True)
class EnvironmentLighting:
    """What the shader samples: ``specular[k]`` (h, w, 3) float32 for roughness
    k / (levels - 1), and ``irradiance`` (9, 3) float32 with E(n) / pi = sum c_i Y_i(n)."""

    specular: tuple[np.ndarray, ...]
    irradiance: np.ndarray


@dataclass(frozen=True, eq=False)
class Environment:
    """Equirect radiance (H, W, 3) float32 (read-only), with a name for messages."""

    radiance: np.ndarray
    name: str = "environment"
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def __post_init__(self):
        r = self.radiance
        if r.dtype != np.float32 or r.ndim != 3 or r.shape[2] != 3 or r.shape[0] < 2 or r.shape[1] < 4:
            raise ValueError(f"{self.name}: radiance must be float32 (H >= 2, W >= 4, 3), got {r.dtype} {r.shape}")
        r.flags.writeable = False

    def lighting(self) -> EnvironmentLighting:
        """The prefiltered chain and irradiance, computed (or read from the disk cache) once."""
        with self._lock:
            cached = getattr(self, "_lighting", None)
            if cached is None:
                key = ibl_cache_key(self.radiance)
                arrays = _cached(key, lambda: _compute_lighting(self.radiance))
                cached = EnvironmentLighting(
                    specular=tuple(arrays[f"level{k}"] for k in range(SPECULAR_LEVELS)), irradiance=arrays["irradiance"])
                object.__setattr__(self, "_lighting", cached)
            return cached


def ibl_cache_key(radiance: np.ndarray) -> str:
    from bumpkit.cache import cache_key

    return cache_key("ibl", radiance, SPECULAR_LEVELS, SPECULAR_WIDTH)


def _cached(key, compute):
    from bumpkit.cache import cached_arrays

    return cached_arrays(key, compute)


def _compute_lighting(radiance: np.ndarray) -> dict[str, np.ndarray]:
    levels = ibl.prefilter_ggx(radiance, levels=SPECULAR_LEVELS, width=SPECULAR_WIDTH)
    return {"irradiance": ibl.sh9_irradiance(radiance), **{f"level{k}": level for k, level in enumerate(levels)}}


@functools.cache
def split_sum_table() -> np.ndarray:
    """:func:`bumpkit.maps.environment_light.brdf_lut`, computed once (memory and disk)."""
    from bumpkit.cache import cache_key

    arrays = _cached(cache_key("brdf-lut", LUT_SIZE), lambda: {"lut": ibl.brdf_lut(LUT_SIZE)})
    lut = arrays["lut"]
    lut.flags.writeable = False
    return lut


@functools.cache
def sheen_albedo_table() -> np.ndarray:
    """:func:`bumpkit.maps.sheen_albedo.sheen_albedo_table`, computed once (memory and disk)."""
    from bumpkit.cache import cache_key
    from bumpkit.maps.sheen_albedo import sheen_albedo_table as compute

    table = _cached(cache_key("sheen-albedo", 1), lambda: {"table": compute()})["table"]
    table.flags.writeable = False
    return table


@functools.cache
def brdf_table() -> np.ndarray:
    """(LUT_SIZE, LUT_SIZE, 3) float32 over (n.v, roughness), the texels of the ``brdf_lut``
    map kind: R, G the split sum's (A, B) (:func:`split_sum_table`), B the sheen's albedo
    E(n.v, sheen roughness) (:func:`sheen_albedo_table`, resampled by
    :func:`bumpkit.maps.sheen_albedo.resample_table`): one texture unit for both tables."""
    from bumpkit.maps.sheen_albedo import resample_table

    table = np.dstack([split_sum_table(), resample_table(sheen_albedo_table(), LUT_SIZE)]).astype(np.float32)
    table.flags.writeable = False
    return table


@functools.cache
def studio() -> Environment:
    """The built-in environment (:func:`bumpkit.maps.environment_light.studio_environment`),
    its radiance kept in the disk cache like its lighting: made in code it costs 50-100 ms
    of every process on 2 shared cores, read back about 1 ms."""
    from bumpkit.cache import cache_key

    arrays = _cached(cache_key("studio", STUDIO_WIDTH),
                     lambda: {"radiance": ibl.studio_environment(STUDIO_WIDTH)})
    return Environment(arrays["radiance"], name="studio")


def uniform(radiance: float = 1.0) -> Environment:
    """The same radiance from every direction (a white furnace)."""
    return Environment(np.full((8, 16, 3), radiance, np.float32), name=f"uniform {radiance:g}")


def resolve(environment):
    """A scene's ``environment`` as an :class:`Environment` or None."""
    if environment is None or isinstance(environment, Environment):
        return environment
    if environment == "default":
        return studio()
    raise ValueError(f"environment {environment!r}: 'default', None or an Environment")
