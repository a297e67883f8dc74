r"""Mip chains for normal maps: average the vectors, renormalise, keep the lost length.

Averaging a normal map's texels for a smaller level and renormalising gives the right
mean direction, but throws away how much the normals disagreed: a bumpy footprint
averages to a short vector, a flat one to a unit vector. Toksvig (2005, "Mipmapping
normal maps") turns that length :math:`|\bar{\mathbf n}|` into a widening of the
specular lobe, so that distant bumpy surfaces give broad dim highlights instead of
sparkling:

.. math::

    f_T = \frac{|\bar{\mathbf n}|}{|\bar{\mathbf n}| + m\,(1 - |\bar{\mathbf n}|)},
    \qquad m' = f_T\, m, \qquad
    I_{spec} \propto f_T\, \max(\hat{\mathbf n} \cdot \mathbf h, 0)^{m'}

with :math:`m` the shininess (:math:`K_{shi}`). A renderer that stores
:math:`|\bar{\mathbf n}|` per level (:func:`normal_mip_chain` with ``toksvig=True``)
can apply any shininess; ``shininess=m`` stores :math:`f_T` itself.

Level :math:`k + 1` is the box average of the *unnormalised* level-:math:`k` averages,
so every level's vector is the plain mean of the unit normals of its whole footprint.
Sizes follow OpenGL: each side halves, rounded down, to 1. An odd side is reduced by an
area-weighted box (each output texel covers :math:`n / \lfloor n/2 \rfloor` input
texels, fractional ones at its ends), which keeps that property exactly.
"""

from __future__ import annotations

import numpy as np

__all__ = ["MIN_LENGTH", "mip_sizes", "normal_mip_chain", "toksvig_factor"]

#: Shortest average length stored. Opposite normals can cancel exactly; the floor keeps
#: the length (and the Toksvig factor) in (0, 1] and the direction defined.
MIN_LENGTH = 1.0 / 1024.0


def mip_sizes(height: int, width: int, levels: int | None = None) -> list[tuple[int, int]]:
    """``(H, W)`` of each level, level 0 first, down to 1x1 or ``levels`` levels."""
    if height < 1 or width < 1:
        raise ValueError(f"cannot make mips of a {width}x{height} map")
    if levels is not None and (not isinstance(levels, (int, np.integer)) or levels < 1):
        raise ValueError(f"levels must be a positive integer, got {levels!r}")
    sizes = [(height, width)]
    while sizes[-1] != (1, 1) and (levels is None or len(sizes) < levels):
        h, w = sizes[-1]
        sizes.append((max(1, h // 2), max(1, w // 2)))
    return sizes


def toksvig_factor(length: np.ndarray, shininess: float) -> np.ndarray:
    r""":math:`f_T = L / (L + m (1 - L))` for average lengths :math:`L` in (0, 1].

    1 for unit vectors, falling towards 0 as the vectors shorten; float32.
    """
    try:
        m = float(shininess)
    except (TypeError, ValueError):
        raise ValueError(f"shininess must be a number, got {shininess!r}") from None
    if not (np.isfinite(m) and m > 0.0):
        raise ValueError(f"shininess must be a finite number > 0, got {shininess!r}")
    length = np.clip(np.asarray(length, dtype=np.float32), MIN_LENGTH, 1.0)
    return (length / (length + np.float32(m) * (np.float32(1.0) - length))).astype(np.float32)


def normal_mip_chain(
    normal: np.ndarray,
    *,
    levels: int | None = None,
    toksvig: bool = False,
    shininess: float | None = None,
) -> list[np.ndarray]:
    r"""A renormalised mip chain of a normal map.

    Parameters
    ----------
    normal : (H, W, 3) or (H, W, 4) ndarray of float
        Signed tangent-space normals (decode 8/16-bit maps first); they are normalised
        before averaging. A 4th channel (a height, say) is box-averaged along, unless
        ``toksvig`` replaces it.
    levels : int, keyword-only
        How many levels, level 0 included (default: down to 1x1).
    toksvig : bool, keyword-only
        Store the average length :math:`|\bar{\mathbf n}|` of each texel's footprint in
        the 4th channel (1 on level 0).
    shininess : float, keyword-only
        With ``toksvig``: store the Toksvig factor :math:`f_T` for this exponent instead
        of the length (see module).

    Returns
    -------
    list of ndarray of float32
        Level 0 first; each ``(h, w, 3)``, or ``(h, w, 4)`` with a 4th channel. The
        vectors are unit length (within float32 rounding) at every level; a footprint
        whose normals cancel exactly gets :math:`(0, 0, 1)`.
    """
    normal = np.asarray(normal)
    if normal.ndim != 3 or normal.shape[2] not in (3, 4) or normal.dtype.kind != "f":
        raise ValueError(f"normal map must be a float (H, W, 3|4) array, got {normal.dtype} {normal.shape}")
    if not np.isfinite(normal).all():
        raise ValueError("normal map contains non-finite values (NaN or infinity)")
    if shininess is not None and not toksvig:
        raise ValueError("shininess only applies with toksvig=True")
    if shininess is not None:
        toksvig_factor(np.ones(1, np.float32), shininess)  # validates the exponent
    sizes = mip_sizes(normal.shape[0], normal.shape[1], levels)
    vectors, _ = _normalise(normal[..., :3].astype(np.float64))
    extra = normal[..., 3].astype(np.float64) if normal.shape[2] == 4 and not toksvig else None
    chain = []
    for index, (h, w) in enumerate(sizes):
        if index:
            vectors = _box_reduce(vectors, h, w)
            if extra is not None:
                extra = _box_reduce(extra[..., np.newaxis], h, w)[..., 0]
        unit, length = _normalise(vectors)
        if toksvig:
            fourth = toksvig_factor(length, shininess) if shininess is not None else np.clip(length, MIN_LENGTH, 1.0)
        else:
            fourth = extra
        level = np.empty((h, w, 3 if fourth is None else 4), dtype=np.float32)
        level[..., :3] = unit
        if fourth is not None:
            level[..., 3] = fourth
        chain.append(level)
    return chain


def _normalise(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors and lengths; vectors shorter than MIN_LENGTH**2 become (0, 0, 1)."""
    length = np.sqrt(np.einsum("...i,...i->...", vectors, vectors))
    degenerate = length < MIN_LENGTH * MIN_LENGTH
    safe = np.where(degenerate, 1.0, length)
    unit = vectors / safe[..., np.newaxis]
    unit[degenerate] = (0.0, 0.0, 1.0)
    return unit, length


def _box_reduce(values: np.ndarray, height: int, width: int) -> np.ndarray:
    """Area-weighted box average of ``(H, W, C)`` down to ``(height, width, C)``."""
    return _reduce_axis(_reduce_axis(values, height, 0), width, 1)


def _reduce_axis(values: np.ndarray, size: int, axis: int) -> np.ndarray:
    n = values.shape[axis]
    if n == size:
        return values
    moved = np.moveaxis(values, axis, 0)
    if n == 2 * size:
        out = 0.5 * (moved[0::2] + moved[1::2])
        return np.moveaxis(out, 0, axis)
    # Integral of the piecewise-constant signal at fractional texel edges.
    cumulative = np.concatenate([np.zeros_like(moved[:1]), np.cumsum(moved, axis=0)])
    edges = np.arange(size + 1) * (n / size)
    whole = np.minimum(np.floor(edges).astype(np.intp), n - 1)
    frac = (edges - whole)[(...,) + (np.newaxis,) * (moved.ndim - 1)]
    integral = cumulative[whole] + frac * moved[whole]
    out = (integral[1:] - integral[:-1]) / (n / size)
    return np.moveaxis(out, 0, axis)
