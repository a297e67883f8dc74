"""Float images: OpenEXR (via the ``OpenEXR`` package) and numpy ``.npy``, read and written.

The signed float maps bumpkit bakes (normals without the ``0.5 n + 0.5`` bias, Blinn
offsets, integrated heights) go to files that keep them as they are: OpenEXR, which
image tools and engines open, as 32-bit float (or 16-bit half) channels; and ``.npy``
for numpy users. Conventions as for :mod:`bumpkit.io.images`: arrays are
``(H, W, C)`` with row 0 the top of the image; reading raises
:class:`~bumpkit.errors.InputError`, writing :class:`~bumpkit.errors.OutputError`, each
with a one-line message that starts with the path; outputs are written atomically and
never over an input.

EXR channel names: 1 channel is ``Y``, 2 are ``R, G``, 3 ``R, G, B``, 4 ``R, G, B, A``.
Reading accepts any subset of ``R, G, B, A`` (returned in that order) or ``Y`` with an
optional ``A``.
"""

from __future__ import annotations

import pathlib
from collections.abc import Iterable

import numpy as np

from bumpkit.budget import check_memory, row_blocks
from bumpkit.io._arrays import image_planes
from bumpkit.io._c_output import captured_c_output as _captured_c_output
from bumpkit.io._text import cannot_read, describe, show_path
from bumpkit.io.atomic import PathLike, atomic_output, cannot_write
from bumpkit.io.image_files import MAX_PIXELS, check_size, input_error, read_head
from bumpkit.i18n import N_, Text

__all__ = [
    "FLOAT_SUFFIXES",
    "is_float_image_path",
    "read_float_image",
    "write_exr",
    "write_float_image",
    "write_npy",
]

#: File name suffixes of the float formats.
FLOAT_SUFFIXES = (".exr", ".npy")

_EXR_MAGIC = b"\x76\x2f\x31\x01"
_NPY_MAGIC = b"\x93NUMPY"
_WRITE_NAMES = {1: ("Y",), 2: ("R", "G"), 3: ("R", "G", "B"), 4: ("R", "G", "B", "A")}
_RGBA = ("R", "G", "B", "A")


def is_float_image_path(path: PathLike) -> bool:
    """True when the suffix names a float format (``.exr`` or ``.npy``)."""
    return pathlib.Path(path).suffix.lower() in FLOAT_SUFFIXES


def read_float_image(path: PathLike, *, max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """Read an OpenEXR or ``.npy`` image as float32 ``(H, W, C)``, C in 1..4.

    Parameters
    ----------
    path
        ``.exr`` (scanline or tiled, any compression, half/float/uint channels) or
        ``.npy`` (a float array of shape ``(H, W)`` or ``(H, W, C)``; no pickles).
    max_pixels
        Refuse images with more pixels (or a side over :data:`MAX_SIDE`), checked from
        the header before the pixels are read.

    Raises
    ------
    InputError
        Missing, empty, truncated or corrupt file; the wrong format for its suffix;
        unsupported channels, dtype or shape; too large, or over the memory budget
        (:mod:`bumpkit.budget`, estimated from the header); non-finite values.

    Notes
    -----
    The result is filled channel by channel (EXR) or copied from a memory map (``.npy``),
    so reading needs the result plus, for EXR, the channels as the library returns them.
    """
    file = pathlib.Path(path)
    suffix = file.suffix.lower()
    if suffix == ".exr":
        pixels = _read_exr(file, max_pixels)
    elif suffix == ".npy":
        pixels = _read_npy(file, max_pixels)
    else:
        raise input_error(file, Text(N_("not a float image file (expected {names})"), names=' or '.join(FLOAT_SUFFIXES)))
    if not _all_finite(pixels):
        raise input_error(file, Text(N_("contains non-finite values (NaN or infinity)")))
    return pixels


def _all_finite(pixels: np.ndarray) -> bool:
    """No NaN or infinity, checked block by block (no full-size mask)."""
    row_bytes = pixels.shape[1] * pixels.shape[2]
    return all(np.isfinite(pixels[rows]).all() for rows in row_blocks(pixels.shape[0], row_bytes))


def _read_exr(path: pathlib.Path, max_pixels: int) -> np.ndarray:
    if read_head(path, 4) != _EXR_MAGIC:
        raise input_error(path, Text(N_("not an OpenEXR file (wrong magic number)")))
    import OpenEXR

    def header_layout():
        with OpenEXR.File(str(path), header_only=True) as exr:
            header = exr.header()
            return header["dataWindow"], [channel.name for channel in header.get("channels") or ()]

    def pixel_arrays():
        # not separate_channels: the library then gives R, G, B (, A) interleaved, in that
        # order, as one array: as float32 files store them, that is the result itself
        with OpenEXR.File(str(path)) as exr:
            return {name: np.asarray(ch.pixels) for name, ch in exr.channels().items()}

    (low, high), stored = _exr_call(path, header_layout)
    width, height = int(high[0] - low[0] + 1), int(high[1] - low[1] + 1)
    check_size(path, width, height, max_pixels)
    # the library returns every stored channel (up to 4 bytes a sample), then up to 4
    # float32 channels are filled from them
    check_memory(path, width * height * 4 * (max(len(stored), 1) + min(len(stored), 4)),
                 Text(N_("reading this {width}x{height} OpenEXR image with {count} channel(s)"), width=width, height=height, count=len(stored)))
    arrays = _exr_call(path, pixel_arrays)
    channels = {}
    for key, array in arrays.items():
        if key not in stored and array.ndim == 3 and len(key) == array.shape[2] and set(key) <= set(stored):
            channels.update({letter: array[:, :, k] for k, letter in enumerate(key)})
        else:
            channels[key] = array
    names = set(channels)
    if names and names <= set(_RGBA):
        order = [name for name in _RGBA if name in names]
    elif names in ({"Y"}, {"Y", "A"}):
        order = ["Y", "A"] if "A" in names else ["Y"]
    else:
        listed = ", ".join(sorted(names)) or "none"
        raise input_error(path, Text(N_("unsupported OpenEXR channels ({listed}); expected R, G, B, A or Y"), listed=listed))
    if any(channels[name].shape != (height, width) for name in order):
        raise input_error(path, Text(N_("OpenEXR channels with subsampling are not supported")))
    whole = arrays.get("".join(order))
    if len(arrays) == 1 and whole is not None and whole.ndim == 3 and whole.dtype == np.float32:
        return np.ascontiguousarray(whole)
    out = np.empty((height, width, len(order)), dtype=np.float32)
    for k, name in enumerate(order):
        out[:, :, k] = channels[name]
    return out


def _exr_call(path: pathlib.Path, call):
    """Run an OpenEXR read; a failure becomes one InputError with the library's reason."""
    error = None
    with _captured_c_output() as lines:
        try:
            result = call()
        except MemoryError:
            raise
        except Exception as exc:
            error = exc
    if error is not None:
        # The library's own first line is the most specific; drop the path it repeats.
        reason = (lines[0] if lines else describe(error)).replace(f"{path}: ", "")
        raise input_error(path, Text(N_("truncated or corrupt OpenEXR file ({reason})"), reason=reason)) from error
    return result


def _read_npy(path: pathlib.Path, max_pixels: int) -> np.ndarray:
    if read_head(path, 6) != _NPY_MAGIC:
        raise input_error(path, Text(N_("not a numpy .npy file (wrong magic number)")))
    try:
        array = np.load(path, mmap_mode="r", allow_pickle=False)
    except OSError as exc:
        raise cannot_read(path, exc) from exc
    except MemoryError:
        raise
    except Exception as exc:
        # numpy evaluates the header as a Python literal: a corrupt one raises whatever
        # its parser raises (ValueError, SyntaxError, tokenize's TokenError, ...)
        raise input_error(path, Text(N_("truncated or corrupt .npy file ({describe})"), describe=describe(exc))) from exc
    if array.ndim not in (2, 3) or (array.ndim == 3 and not 1 <= array.shape[2] <= 4):
        raise input_error(path, Text(N_("expected an array of shape (H, W) or (H, W, 1..4), got {shape}"), shape=array.shape))
    if array.dtype.kind != "f":
        raise input_error(path, Text(N_("expected a float array, got dtype {dtype}"), dtype=array.dtype))
    check_size(path, array.shape[1], array.shape[0], max_pixels)
    planes = 1 if array.ndim == 2 else array.shape[2]
    check_memory(path, array.shape[0] * array.shape[1] * planes * 4,
                 Text(N_("reading this {shape}x{shape2} .npy image as float32"), shape=array.shape[1], shape2=array.shape[0]))
    if array.ndim == 2:
        array = array[:, :, np.newaxis]
    try:
        # copied from the memory map: the file's own bytes are never held twice
        return np.array(array, dtype=np.float32)
    except OSError as exc:
        raise cannot_read(path, exc) from exc


def _float_planes(array: np.ndarray) -> np.ndarray:
    data = image_planes(array)
    if data.dtype.kind != "f":
        raise ValueError(f"expected a float array, got dtype {data.dtype}")
    if not np.isfinite(data).all():
        raise ValueError("image array contains NaN or infinite values")
    return data


def write_exr(
    path: PathLike, array: np.ndarray, *, half: bool = False, protect: Iterable[PathLike] = ()
) -> pathlib.Path:
    """Write a float array as an OpenEXR file (ZIP compression, lossless), atomically.

    Parameters
    ----------
    path
        Output file; its folder must exist.
    array
        ``(H, W)`` or ``(H, W, C)`` float, C in 1..4; values are stored as they are
        (signed, unbounded). Channel names as in the module notes.
    half
        Store 16-bit half floats (``RGB16F``-like) instead of 32-bit floats.
    protect
        Input files that must not be overwritten.

    Raises
    ------
    ValueError
        Unsupported shape or dtype, non-finite values.
    OutputError
        As for :func:`bumpkit.io.atomic_output`, or when the library fails to write.
    """
    import OpenEXR

    data = _float_planes(array)
    dtype = np.float16 if half else np.float32
    # max and -min rather than abs().max(): no full-size temporary.
    if half and max(float(data.max()), -float(data.min())) > float(np.finfo(np.float16).max):
        raise ValueError("values exceed the range of half floats (65504); write 32-bit floats")
    names = _WRITE_NAMES[data.shape[2]]
    if len(names) >= 3:
        # The library takes RGB(A) interleaved under one key: no per-channel copies, so a
        # float32 map is written without a second copy of it in memory.
        channels = {"".join(names): np.ascontiguousarray(data, dtype=dtype)}
    else:
        # Each channel contiguous: the library misreads strided views.
        channels = {name: np.ascontiguousarray(data[:, :, i], dtype=dtype) for i, name in enumerate(names)}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    target = pathlib.Path(path)
    with atomic_output(target, protect=protect) as temp:
        error = None
        with _captured_c_output() as lines:
            try:
                with OpenEXR.File(header, channels) as exr:
                    exr.write(str(temp))
            except Exception as exc:
                error = exc
        if error is not None:
            # the library names the temporary file; the user knows the output's name
            reason = (lines[0] if lines else describe(error)).replace(str(temp), str(target))
            raise cannot_write(target, reason) from error
    return target


def write_npy(path: PathLike, array: np.ndarray, *, protect: Iterable[PathLike] = ()) -> pathlib.Path:
    """Write a float array as a ``.npy`` file (dtype kept; float32 is usual), atomically.

    Raises as :func:`write_exr`.
    """
    data = _float_planes(array)
    if np.asarray(array).ndim == 2:
        data = data[:, :, 0]
    target = pathlib.Path(path)
    with atomic_output(target, protect=protect) as temp, open(temp, "wb") as stream:
        np.save(stream, np.ascontiguousarray(data), allow_pickle=False)
    return target


def write_float_image(
    path: PathLike, array: np.ndarray, *, half: bool = False, protect: Iterable[PathLike] = ()
) -> pathlib.Path:
    """:func:`write_exr` or :func:`write_npy`, chosen by the suffix (``half``: EXR only)."""
    suffix = pathlib.Path(path).suffix.lower()
    if suffix == ".exr":
        return write_exr(path, array, half=half, protect=protect)
    if suffix == ".npy":
        if half:
            array = np.asarray(array, dtype=np.float16)
        return write_npy(path, array, protect=protect)
    raise ValueError(f"{show_path(path)}: not a float image suffix (expected {' or '.join(FLOAT_SUFFIXES)})")
