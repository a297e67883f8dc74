"""What :meth:`Renderer.render <bumpkit.render.renderer.Renderer.render>` returns: a numpy
array that shows itself as a picture in Jupyter.

A :class:`Picture` is an ``(H, W, 4)`` uint8 :class:`numpy.ndarray` (row 0 at the top,
straight alpha) with one addition, ``_repr_png_``: the PNG bytes bumpkit would write for
it (:mod:`bumpkit.io.png_writer`, as ``bumpkit render -o x.png`` does), so a notebook cell
ending in ``renderer.render(...)`` displays the picture.

What stays a Picture and what does not:

* views and copies of it (slices such as ``picture[..., :3]`` or ``picture[::2, ::2]``,
  ``reshape``, ``copy``, ``astype``, pickling) keep the class; one that is not a picture
  any more (``picture[0, 0]``, ``picture.astype(float)``) has no PNG (``_repr_png_``
  returns None, and Jupyter shows the array's text);
* every ufunc result is a plain ndarray: arithmetic (``picture / 255``, ``a - b``),
  comparisons (``a == b``), ``np.clip``, reductions (``picture.mean()``, ``.max(axis=2)``);
  so are new arrays numpy's functions assemble (``np.concatenate``, ``np.where``). Their
  values are numbers, not colours (a difference, a mask, a mean), and showing them as a
  picture would mislead. An in-place operation (``picture //= 2``, ``out=picture``)
  leaves the array given what it was.

``np.asarray(picture)`` is a plain ndarray view of the same memory.
"""

from __future__ import annotations

import io

import numpy as np


class Picture(np.ndarray):
    """A rendered picture: an ndarray that Jupyter displays (``_repr_png_``)."""

    def __new__(cls, array) -> "Picture":
        """A view of ``array`` (no copy) as a Picture."""
        return np.asarray(array).view(cls)

    def __array_ufunc__(self, ufunc, method, *inputs, out=None, **kwargs):
        """Compute on plain ndarrays: a ufunc's result is a plain ndarray, or the very
        ``out`` array the caller gave."""
        plain = tuple(x.view(np.ndarray) if isinstance(x, Picture) else x for x in inputs)
        if out is not None:
            kwargs["out"] = tuple(x.view(np.ndarray) if isinstance(x, Picture) else x for x in out)
        result = getattr(ufunc, method)(*plain, **kwargs)
        if out is None or method == "at":
            return result
        return out[0] if len(out) == 1 else out

    def _repr_png_(self) -> bytes | None:
        """The PNG file bumpkit writes for this picture (8 bits per sample, L, LA, RGB or
        RGBA by the channel count; alpha straight, as stored), or None where the array is
        no picture: not ``(H, W)`` or ``(H, W, 1..4)``, not uint8, or empty."""
        data = self.view(np.ndarray)
        shape_ok = data.ndim == 2 or (data.ndim == 3 and 1 <= data.shape[2] <= 4)
        if not shape_ok or data.size == 0 or data.dtype != np.uint8:
            return None
        from bumpkit.io.png_writer import encode_png, to_png_samples

        stream = io.BytesIO()
        encode_png(stream, to_png_samples(data, 8), 8)
        return stream.getvalue()


__all__ = ["Picture", "straight_alpha"]


def straight_alpha(frame: np.ndarray, clear_color) -> np.ndarray:
    r"""A frame composited over the clear colour :math:`B`, as the framebuffer holds it, as
    straight alpha: the colour the scene put there, without :math:`B`.

    Blending "over" is associative, so whatever was drawn the framebuffer holds
    :math:`P = C + (1 - \alpha) B` with :math:`C` the premultiplied colour of everything
    drawn and :math:`\alpha` its coverage (the alpha channel, blended with
    ``ONE, ONE_MINUS_SRC_ALPHA``). Hence

    .. math::

        S = \frac{P - (1 - \alpha) B}{\alpha}, \qquad \alpha > 0,

    and :math:`S = B` where :math:`\alpha = 0`. Opaque pixels (:math:`\alpha = 1`) are
    returned unchanged. Rounding to 8 bits grows as :math:`1/\alpha` at faint pixels.
    """
    alpha = frame[..., 3]
    partial = (alpha > 0) & (alpha < 255)
    if not partial.any():
        return frame
    out = frame.copy()
    a = alpha[partial].astype(np.float32)[:, None] / np.float32(255.0)
    background = np.asarray(clear_color[:3], np.float32) * np.float32(255.0)
    colour = (frame[partial][:, :3].astype(np.float32) - (1.0 - a) * background) / a
    out[partial, :3] = np.clip(np.rint(colour), 0, 255).astype(np.uint8)
    return out
