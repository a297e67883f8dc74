"""ggsample09's matrices computed as its gg.cpp computes them, written independently of
bumpkit: 16-element column-major lists of float32 scalars, the loops and statements of
``GgMatrix::multiply``, ``loadLookat``, ``loadPerspective``, ``loadRotateY`` and
``loadNormal``, and the main loop's clock; ``cosf``/``sinf``/``tanf`` called from the C
library with ctypes (numpy's float32 ones are not the C library's)."""

from __future__ import annotations

import ctypes
import ctypes.util
import math
from fractions import Fraction

import numpy as np
import pytest

F32 = np.float32


def c_float_literal(text: str) -> np.float32:
    """A C ``float`` literal: the nearest float32 to the decimal, ties to even."""
    exact = Fraction(text)
    guess = F32(float(text))
    candidates = (np.nextafter(guess, F32(-np.inf)), guess, np.nextafter(guess, F32(np.inf)))
    return min(candidates, key=lambda c: (abs(Fraction(float(c)) - exact), int(np.array(c).view(np.uint32)) & 1))


def _libm():
    name = ctypes.util.find_library("m")
    if name is None:
        pytest.skip("no C maths library to compute the original's cosf/sinf/tanf with")
    lib = ctypes.CDLL(name)
    for f in ("cosf", "sinf", "tanf"):
        getattr(lib, f).restype, getattr(lib, f).argtypes = ctypes.c_float, [ctypes.c_float]
    return lib


def cosf(x):
    return F32(_libm().cosf(float(F32(x))))


def sinf(x):
    return F32(_libm().sinf(float(F32(x))))


def tanf(x):
    return F32(_libm().tanf(float(F32(x))))


def multiply(a, b):
    c = [None] * 16
    for i in range(16):
        j, k = i & 3, i & ~3
        c[i] = a[0 + j] * b[k + 0] + a[4 + j] * b[k + 1] + a[8 + j] * b[k + 2] + a[12 + j] * b[k + 3]
    return c


def lookat(ex, ey, ez, tx, ty, tz, ux, uy, uz):
    ex, ey, ez, tx, ty, tz, ux, uy, uz = (F32(v) for v in (ex, ey, ez, tx, ty, tz, ux, uy, uz))
    zx, zy, zz = ex - tx, ey - ty, ez - tz
    z = np.sqrt(zx * zx + zy * zy + zz * zz)
    xx = uy * zz - uz * zy
    xy = uz * zx - ux * zz
    xz = ux * zy - uy * zx
    x = np.sqrt(xx * xx + xy * xy + xz * xz)
    yx = zy * xz - zz * xy
    yy = zz * xx - zx * xz
    yz = zx * xy - zy * xx
    y = np.sqrt(yx * yx + yy * yy + yz * yz)
    m = [F32(0.0)] * 16
    m[0], m[1], m[2], m[3] = xx / x, yx / y, zx / z, F32(0.0)
    m[4], m[5], m[6], m[7] = xy / x, yy / y, zy / z, F32(0.0)
    m[8], m[9], m[10], m[11] = xz / x, yz / y, zz / z, F32(0.0)
    m[12] = -(ex * m[0] + ey * m[4] + ez * m[8])
    m[13] = -(ex * m[1] + ey * m[5] + ez * m[9])
    m[14] = -(ex * m[2] + ey * m[6] + ez * m[10])
    m[15] = F32(1.0)
    return m


def perspective(fovy, aspect, z_near, z_far):
    fovy, aspect, z_near, z_far = F32(fovy), F32(aspect), F32(z_near), F32(z_far)
    dz = z_far - z_near
    f = F32(1.0) / tanf(fovy * F32(0.5))
    zero = F32(0.0)
    return [f / aspect, zero, zero, zero,
            zero, f, zero, zero,
            zero, zero, -(z_far + z_near) / dz, F32(-1.0),
            zero, zero, F32(-2.0) * z_far * z_near / dz, zero]


def rotate_y(a):
    c, s = cosf(a), sinf(a)
    zero, one = F32(0.0), F32(1.0)
    return [c, zero, -s, zero, zero, one, zero, zero, s, zero, c, zero, zero, zero, zero, one]


def normal(m):
    zero = F32(0.0)
    return [m[5] * m[10] - m[6] * m[9], m[6] * m[8] - m[4] * m[10], m[4] * m[9] - m[5] * m[8], zero,
            m[9] * m[2] - m[10] * m[1], m[10] * m[0] - m[8] * m[2], m[8] * m[1] - m[9] * m[0], zero,
            m[1] * m[6] - m[2] * m[5], m[2] * m[4] - m[0] * m[6], m[0] * m[5] - m[1] * m[4], zero,
            zero, zero, zero, F32(1.0)]


def frame_uniforms(seconds: float, width: int, height: int) -> dict:
    """The main loop's mw, mc, mg at ``seconds`` in a ``width`` x ``height`` window, as
    float32 column-major bytes (what glUniformMatrix4fv gets)."""
    mv = lookat(0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    t = F32(math.fmod(seconds, 5.0) / 5.0)
    mw = multiply(mv, rotate_y(c_float_literal("12.56637") * t))
    mg = normal(mw)
    aspect = F32(width) / F32(height)
    mp = perspective(0.5, aspect, 1.0, 15.0)
    mc = multiply(mp, mw)
    return {name: np.array(m, F32).tobytes() for name, m in (("mw", mw), ("mc", mc), ("mg", mg))}


def as_bytes(matrix: np.ndarray) -> bytes:
    """A bumpkit (row, column) matrix as column-major float32 bytes."""
    return np.ascontiguousarray(np.asarray(matrix).T, dtype=F32).tobytes()
