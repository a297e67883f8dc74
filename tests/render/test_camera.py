"""The ggsample09 camera, turn and matrix products to the bit: against gg.cpp's
statements transcribed in float32 (tests/render/gg_original.py), and against matrices
the compiled original printed."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from bumpkit.render import Camera, ggsample09_scene
from bumpkit.render.camera import aspect_ratio, look_at, multiply, normal_matrix, perspective, rotate_y
from bumpkit.render.scene import TWO_TURNS

from . import gg_original as gg
from .gg_original import F32, as_bytes, c_float_literal


def _uniforms(scene, phase, size):
    """mw, mc, mg as bumpkit's Renderer computes them, as upload bytes."""
    mw = multiply(scene.camera.view(), scene.model(phase))
    mc = multiply(scene.camera.projection(aspect_ratio(*size)), mw)
    return {"mw": as_bytes(mw), "mc": as_bytes(mc), "mg": as_bytes(normal_matrix(mw))}


def test_constants_are_the_c_literals():
    assert np.float32(TWO_TURNS).view(np.uint32) == c_float_literal("12.56637").view(np.uint32)
    assert ggsample09_scene().spin_rate.view(np.uint32) == c_float_literal("12.56637").view(np.uint32)
    assert F32(TWO_TURNS) != F32(4 * np.pi) and F32(TWO_TURNS) != F32(4) * c_float_literal("3.141593")


@pytest.mark.parametrize("seconds", [0.0, 0.35, 1.0, 1.655, 2.5, 3.999, 4.15, 7.3, 12345.678])
@pytest.mark.parametrize("size", [(640, 480), (160, 120), (333, 187)])
def test_frame_matrices_are_the_originals(seconds, size):
    scene = ggsample09_scene()
    expected = gg.frame_uniforms(seconds, *size)
    assert _uniforms(scene, scene.phase_at(seconds), size) == expected


def test_turn_angle_is_computed_in_float32():
    scene = ggsample09_scene()
    for phase in (0.03, 0.331, 0.7071, 0.999999):
        assert scene.spin_angle(phase) == c_float_literal("12.56637") * F32(phase)
        assert isinstance(scene.spin_angle(phase), np.float32)


# mw, mc, mg (column-major float32 words) that the original program, built with g++ 12 on
# glibc 2.36 (x86-64) and run in a 640x480 window, passed to glUniformMatrix4fv at
# t = 0.03 and t = 0.331: phases where glibc's sinf / cosf differ in the last bit both
# from numpy's float32 sin / cos and from the correctly rounded value
ORIGINAL_UNIFORMS = {
    0.03: {
        "mw": "3f6e05d5 00000000 bebc7ad2 00000000 00000000 3f800000 00000000 00000000 "
              "3ebc7ad2 00000000 3f6e05d5 00000000 00000000 00000000 c0a00000 3f800000",
        "mc": "402ec84b 00000000 3ed767cc 3ebc7ad2 00000000 407aa4f2 00000000 00000000 "
              "3f8a6709 00000000 bf880356 bf6e05d5 00000000 00000000 4064924a 40a00000",
        "mg": "3f6e05d5 00000000 bebc7ad2 00000000 80000000 3f800000 00000000 00000000 "
              "3ebc7ad2 80000000 3f6e05d5 00000000 00000000 00000000 00000000 3f800000",
    },
    0.331: {
        "mw": "bf0671d8 00000000 3f59dac6 00000000 00000000 3f800000 00000000 00000000 "
              "bf59dac6 00000000 bf0671d8 00000000 00000000 00000000 c0a00000 3f800000",
        "mc": "bfc572b3 00000000 bf78fa08 bf59dac6 00000000 407aa4f2 00000000 00000000 "
              "c01ff902 00000000 3f19a6ae 3f0671d8 00000000 00000000 4064924a 40a00000",
        "mg": "bf0671d8 00000000 3f59dac6 00000000 00000000 3f800000 00000000 00000000 "
              "bf59dac6 00000000 bf0671d8 00000000 00000000 00000000 00000000 3f800000",
    },
}


@pytest.mark.parametrize("phase", sorted(ORIGINAL_UNIFORMS))
def test_known_uniforms_of_the_compiled_original(phase):
    got = _uniforms(ggsample09_scene(), phase, (640, 480))
    for name, words in ORIGINAL_UNIFORMS[phase].items():
        expected = np.array([int(w, 16) for w in words.split()], np.uint32).view(np.float32).tobytes()
        assert got[name] == expected, name


@pytest.mark.parametrize("eye, target, up", [((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
                                             ((0.0, 4.0, 3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
                                             ((0.3, 0.4, 6.0), (0.0, -0.3, 0.0), (0.0, 1.0, 0.0)),
                                             ((2.1, -1.7, 0.9), (0.2, 0.1, -0.4), (0.1, 0.9, 0.3))])
def test_look_at_is_ggs_for_any_camera(eye, target, up):
    assert as_bytes(look_at(eye, target, up)) == np.array(gg.lookat(*eye, *target, *up), F32).tobytes()
    # and it is a look-at: the eye goes to the origin, the target onto -z
    view = look_at(eye, target, up).astype(np.float64)
    np.testing.assert_allclose(view @ [*eye, 1.0], [0, 0, 0, 1], atol=1e-5)
    ahead = view @ [*target, 1.0]
    np.testing.assert_allclose(ahead[:2], 0.0, atol=1e-5)
    assert ahead[2] < 0


def test_look_at_along_up_is_an_error():
    with pytest.raises(ValueError, match="up vector"):
        look_at((0.0, 3.0, 0.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))


@pytest.mark.parametrize("fovy, aspect, near, far", [(0.5, 4 / 3, 1.0, 15.0), (0.9, 1.0, 0.3, 20.0), (0.7, 16 / 9, 0.05, 120.0)])
def test_perspective_is_ggs(fovy, aspect, near, far):
    assert as_bytes(perspective(fovy, aspect, near, far)) == np.array(gg.perspective(fovy, aspect, near, far), F32).tobytes()


@pytest.mark.parametrize("angle", [0.0, 0.3769911, 3.0033624, 4.1594687, -1.25, 25.0])
def test_rotation_is_ggs(angle):
    assert as_bytes(rotate_y(angle)) == np.array(gg.rotate_y(angle), F32).tobytes()


def test_multiply_and_normal_are_ggs_for_any_matrix():
    rng = np.random.default_rng(9)
    for _ in range(20):
        a, b = rng.normal(size=(4, 4)).astype(F32), rng.normal(size=(4, 4)).astype(F32)
        gg_a, gg_b = list(a.T.ravel()), list(b.T.ravel())
        assert as_bytes(multiply(a, b)) == np.array(gg.multiply(gg_a, gg_b), F32).tobytes()
        if np.linalg.det(a[:3, :3].astype(np.float64)) > 0:
            assert as_bytes(normal_matrix(a)) == np.array(gg.normal(gg_a), F32).tobytes()


def test_normal_matrix_is_the_scaled_inverse_transpose_and_keeps_mirrored_normals_outwards():
    rng = np.random.default_rng(3)
    for _ in range(10):
        m = np.identity(4)
        m[:3, :3] = rng.normal(size=(3, 3))
        m[:3, 3] = rng.normal(size=3)
        det = np.linalg.det(m[:3, :3])
        expected = abs(det) * np.linalg.inv(m[:3, :3]).T
        got = normal_matrix(m.astype(F32)).astype(np.float64)
        np.testing.assert_allclose(got[:3, :3], expected, rtol=1e-4, atol=1e-4 * abs(det))
        np.testing.assert_array_equal(got[3], [0, 0, 0, 1])
        np.testing.assert_array_equal(got[:3, 3], 0)


def test_other_scenes_turn_and_place_as_before():
    """Not ggsample09's numbers, the same meaning: turns per cycle, a base placed first."""
    tilt = np.identity(4)
    tilt[1:3, 1:3] = [[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]]
    scene = ggsample09_scene(turns_per_cycle=0.5, base_model=tuple(tilt.ravel()))
    for phase in (0.0, 0.25, 0.6):
        angle = 2 * np.pi * 0.5 * phase
        spin = np.identity(4)
        spin[0, 0], spin[0, 2], spin[2, 0], spin[2, 2] = np.cos(angle), np.sin(angle), -np.sin(angle), np.cos(angle)
        np.testing.assert_allclose(scene.model(phase), spin @ tilt, atol=2e-6)
    assert Camera().view().dtype == np.float32


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's libm.so.6 is a Linux name")
def test_the_c_maths_library_is_opened_without_a_search(monkeypatch):
    """find_library runs ldconfig in a child process: start-up opens libm by its usual name."""
    import ctypes.util

    from bumpkit.render import c_float

    def no_search(name):
        raise AssertionError(f"find_library({name!r}) called")

    monkeypatch.setattr(ctypes.util, "find_library", no_search)
    c_float._library.cache_clear()
    try:
        assert set(c_float._library()) == {"cosf", "sinf", "tanf"}
    finally:
        c_float._library.cache_clear()
