"""What ``bumpkit bake`` does with one task: read its input, bake with :mod:`bumpkit.maps`,
write its outputs. It runs in worker processes too (:func:`~bumpkit.commands._bake_batch.run_tasks`
spawns them), so everything here is module-level and picklable, and it imports what it
uses on first use: a worker starts fast."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

from bumpkit.commands._bake_batch import Outcome, Task
from bumpkit.errors import InputError, message
from bumpkit.i18n import N_, Text


def work(task: Task) -> Outcome:
    """Bake one task; the maps module's ValueErrors become errors naming the input."""
    bake = {"normal": _bake_normal, "blinn": _bake_blinn, "height": _bake_height, "mips": _bake_mips,
            "cubemap": _bake_cubemap}[task.kind]
    try:
        return bake(task)
    except InputError:
        raise  # (a ValueError too) it names its file already
    except ValueError as exc:
        where = task.source if task.source is not None else task.outputs[0]
        raise InputError(Text(N_("{where}: {reason}"), where=where, reason=' '.join(str(exc).split()))) from exc


def _read_pixels(path: Path):
    """Samples as stored: integer ``(H, W, C)`` from image files, float32 from .exr/.npy."""
    from bumpkit.io.map_files import read_map_pixels

    return read_map_pixels(path)


def _read_height(task: Task):
    from bumpkit.maps import alpha_samples, height_from_pixels

    pixels = _read_pixels(task.source)
    height = height_from_pixels(pixels, channel=task.options["channel"])
    return pixels, height, alpha_samples(pixels)


def _read_normal_map(path: Path):
    """A normal map as signed float32 ``(H, W, 3|4)``: PNG samples decoded by 2 c / T - 1."""
    from bumpkit.io.map_files import read_normal_map

    return read_normal_map(path)


def _encoded(values, options: dict, *, signed: int):
    """What goes into the file: integer samples for PNG, the float array otherwise."""
    from bumpkit.maps import encode_map

    if options["suffix"] == ".png":
        return encode_map(values, bits=options["bits"], signed=signed)
    return values


def _write(path: Path, payload, options: dict, *, protect) -> None:
    """Write :func:`_encoded` output. Callers drop their float map first, so an 8192 x
    8192 bake never holds the float map and a 16-bit copy of it at once."""
    from bumpkit.io import write_float_image, write_png

    if options["suffix"] == ".png":
        write_png(path, payload, bits=options["bits"], compression=options["compression"], protect=protect)
    else:
        write_float_image(path, payload, half=options["half"], protect=protect)


def _megapixels(array) -> float:
    return array.shape[0] * array.shape[1] / 1e6


def _bake_normal(task: Task) -> Outcome:
    from bumpkit.maps import normal_from_height

    o = task.options
    pixels, height, own_alpha = _read_height(task)
    alpha = o["alpha"]
    if alpha == "keep":
        if own_alpha is None:
            raise InputError(Text(N_("{source}: has no alpha channel to keep (--alpha keep); use --alpha "
                                       "height or none"), source=task.source))
        alpha = own_alpha
    normal = normal_from_height(
        height, method=o["method"], strength=o["strength"], nz=o["nz"], invert=o["invert"],
        border=o["border"], y=o["y"], blur=o["blur"], alpha=alpha,
    )
    payload = _encoded(normal, o, signed=3)
    del normal
    _write(task.outputs[0], payload, o, protect=[task.source])
    return Outcome(task, written=task.outputs, megapixels=_megapixels(height))


def _offset_range(offsets, requested: float | None) -> float:
    """The PNG scale R: as requested, or the smallest power of two >= max |b| (>= 2**-10)."""
    if requested is not None:
        return float(requested)
    peak = float(abs(offsets).max())
    return 2.0 ** max(-10, math.ceil(math.log2(peak))) if peak > 0 else 1.0


def _bake_blinn(task: Task) -> Outcome:
    import numpy as np

    from bumpkit.io import write_png
    from bumpkit.maps import blinn_offsets, encode_map

    o = task.options
    _, height, _ = _read_height(task)
    offsets = blinn_offsets(
        height, method=o["method"], strength=o["strength"], nz=o["nz"], invert=o["invert"],
        border=o["border"], y=o["y"], blur=o["blur"],
    )
    out = task.outputs[0]
    if o["suffix"] != ".png":
        _write(out, offsets, o, protect=[task.source])
        return Outcome(task, written=task.outputs, megapixels=_megapixels(height))
    scale = _offset_range(offsets, o["offset_range"])
    notes_warnings = []
    clipped = np.count_nonzero(np.abs(offsets) > scale)
    if clipped:
        notes_warnings.append(Text(N_("{source}: {share} of the offsets exceed +-{scale} and were clipped (raise "
                                      "--offset-range)"), source=task.source, share=f"{clipped / offsets.size:.1%}",
                                   scale=f"{scale:g}"))
    bits = o["bits"]
    samples = encode_map(offsets / np.float32(scale), bits=bits, signed=2)
    rgb = np.concatenate([samples, np.zeros(samples.shape[:2] + (1,), samples.dtype)], axis=2)
    write_png(out, rgb, bits=bits, compression=o["compression"], protect=[task.source])
    top = (1 << bits) - 1
    note = Text(N_("{path}: b = (2 c / {top} - 1) * {scale}  (R = b_u, G = b_v)"), path=out, top=top, scale=f"{scale:g}")
    return Outcome(task, written=task.outputs, megapixels=_megapixels(height), warnings=tuple(notes_warnings),
                   notes=(note,))


def _warned(task: Task, call):
    """Run ``call``; NormalMapWarnings become warning lines naming the input."""
    from bumpkit.maps import NormalMapWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NormalMapWarning)
        result = call()
    lines = tuple(Text(N_("{source}: {warning}"), source=task.source, warning=message(w.message))
                  for w in caught if issubclass(w.category, NormalMapWarning))
    return result, lines


def _bake_height(task: Task) -> Outcome:
    from bumpkit.maps import height_from_normal, rescale_to_unit

    o = task.options
    normal = _read_normal_map(task.source)
    height, lines = _warned(task, lambda: height_from_normal(
        normal, method=o["method"], strength=o["strength"], nz=o["nz"], border=o["border"], y=o["y"],
        invert=o["invert"],
    ))
    if o["rescale"]:
        height = rescale_to_unit(height)
    _write(task.outputs[0], _encoded(height, o, signed=0), o, protect=[task.source])
    return Outcome(task, written=task.outputs, megapixels=_megapixels(normal), warnings=lines)


def _bake_mips(task: Task) -> Outcome:
    from bumpkit.maps import normal_mip_chain, not_unit_fraction

    o = task.options
    normal = _read_normal_map(task.source)
    lines = ()
    fraction = not_unit_fraction(normal)
    if fraction > 0.01:
        lines = (Text(N_("{source}: {share} of the texels are not unit normals facing out: this does not look like "
                         "a normal map; renormalising them anyway"), source=task.source, share=f"{fraction:.1%}"),)
    chain = normal_mip_chain(normal, levels=o["levels"], toksvig=o["toksvig"], shininess=o["shininess"])
    if len(chain) != len(task.outputs):
        # The header gave no size (or another one) when the outputs were planned.
        raise InputError(Text(N_("{source}: cannot tell the image size from its header"), source=task.source))
    for level, path in zip(chain, task.outputs):
        _write(path, _encoded(level, o, signed=3), o, protect=[task.source])
    return Outcome(task, written=task.outputs, megapixels=_megapixels(normal), warnings=lines)


def _bake_cubemap(task: Task) -> Outcome:
    from bumpkit.maps import cross_image, cube_face_directions

    o = task.options
    faces = cube_face_directions(o["size"])
    if o["layout"] == "cross":
        _write(task.outputs[0], _encoded(cross_image(faces), o, signed=3), o, protect=[])
    else:
        for face, path in zip(faces, task.outputs):
            _write(path, _encoded(face, o, signed=3), o, protect=[])
    return Outcome(task, written=task.outputs, megapixels=6 * o["size"] ** 2 / 1e6)
