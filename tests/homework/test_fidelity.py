"""The starting files draw bumpkit's ggsample09 frames pixel for pixel, and the maps load
as the original loads them (TGA rows in file order)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.homework import build_student_program, homework_maps, homework_scene, render_frame
from bumpkit.homework.hints import MISTAKES, MistakeGallery
from bumpkit.homework.starter import starter_maps
from bumpkit.homework.tga import read_tga, write_tga
from bumpkit.render import builtin_maps

from .conftest import ANSWER

PHASES = (0.0, 0.07, 0.125, 0.31, 0.5, 0.83)


@pytest.fixture
def starter_program(renderer, starter_dir, tmp_path):
    """Build the starting vertex shader with a starting fragment shader or the answer."""
    programs = []

    def build(frag_name: str):
        frag = ANSWER if frag_name == ANSWER.name else starter_dir / frag_name
        programs.append(build_student_program(renderer.ctx, starter_dir / "ggsample09.vert", frag))
        return programs[-1]

    yield build
    for program in programs:
        program.release()


def test_starter_maps_are_the_builtin_planet(starter_dir):
    planet = builtin_maps("planet")
    maps = homework_maps(starter_dir / "color.tga", starter_dir / "height.tga")
    assert np.array_equal(maps.color, planet.color)
    assert np.array_equal(maps.height, planet.height)
    color = read_tga(starter_dir / "color.tga")
    height = read_tga(starter_dir / "height.tga")
    # like the original's files: 1024 x 512, top-left origin, BGRA colour, grey + alpha height
    assert color.stored.shape == (512, 1024, 4) and color.top_origin
    assert height.stored.shape == (512, 1024, 2) and height.top_origin
    assert (height.stored[..., 1] == 255).all()


@pytest.mark.parametrize("technique, frag", [("ggsample09", "ggsample09.frag"), ("ggsample09-bump", ANSWER.name)])
def test_starter_shaders_reproduce_the_techniques_exactly(renderer, starter_dir, starter_program, technique, frag):
    scene = homework_scene(homework_maps(starter_dir / "color.tga", starter_dir / "height.tga"))
    program = starter_program(frag)
    for phase in PHASES:
        expected = renderer.render(scene, technique, phase)
        got = render_frame(renderer, program, scene, phase)
        assert np.array_equal(got, expected), f"{frag} differs from {technique} at t = {phase}: " \
            f"{int(np.abs(got.astype(int) - expected).max())}/255 at most, on {np.mean((got != expected).any(axis=2)):.3%} of the pixels"
    assert (expected[..., 3] == 255).mean() > 0.3  # the sphere is there


def test_flat_mistake_is_the_shipped_shader_exactly(renderer, starter_dir, starter_program):
    """The hint "normal map not used" rests on this: the flat variant is ggsample09 itself."""
    scene = homework_scene(builtin_maps("planet"))
    gallery = MistakeGallery(renderer)
    try:
        flat = next(m for m in MISTAKES if m.name == "flat")
        for phase, frame in zip(PHASES[:3], gallery.frames(flat, scene, PHASES[:3])):
            assert np.array_equal(frame, renderer.render(scene, "ggsample09", phase))
    finally:
        gallery.release()


def test_bottom_left_tga_lands_upside_down_as_in_the_original(renderer, tmp_path, starter_program, starter_dir):
    """A bottom-left-origin file's first stored row (the picture's bottom) goes to t = 0."""
    color, grey_alpha = starter_maps()
    color, grey_alpha = color[::8, ::8], grey_alpha[::8, ::8]  # 128 x 64 is enough here
    top = homework_maps(write_tga(tmp_path / "ct.tga", color), write_tga(tmp_path / "ht.tga", grey_alpha))
    bottom = homework_maps(write_tga(tmp_path / "cb.tga", color, top_origin=False, rle=True),
                           write_tga(tmp_path / "hb.tga", grey_alpha, top_origin=False, rle=True))
    flipped = homework_maps(write_tga(tmp_path / "cf.tga", color[::-1]), write_tga(tmp_path / "hf.tga", grey_alpha[::-1]))
    assert np.array_equal(bottom.color, top.color[::-1]) and np.array_equal(bottom.height, top.height[::-1])
    program = starter_program(ANSWER.name)
    frames = {name: render_frame(renderer, program, homework_scene(maps), 0.1) for name, maps in
              (("top", top), ("bottom", bottom), ("flipped", flipped))}
    assert np.array_equal(frames["bottom"], frames["flipped"])
    assert np.mean(np.abs(frames["bottom"].astype(int) - frames["top"]).max(axis=2) > 8) > 0.05


def test_a_students_program_gets_the_originals_uniforms_and_vertices(renderer, starter_dir, starter_program):
    """What the driver holds after a homework draw: mw, mc, mg and the sphere's pv, nv, tv
    as the original computes them (gg.cpp and makeSphere transcribed in the render and
    mesh tests), bit for bit."""
    from tests.mesh.test_sphere import original_make_sphere
    from tests.render.gg_original import frame_uniforms

    scene = homework_scene(builtin_maps("planet"))
    program = starter_program("ggsample09.frag")
    for size in ((160, 120), (640, 480)):
        renderer.resize(size)
        for seconds in (0.15, 1.655, 3.999):
            render_frame(renderer, program, scene, scene.phase_at(seconds))
            expected = frame_uniforms(seconds, *size)
            for name in ("mw", "mc", "mg"):
                assert program[name].read() == expected[name], (name, size, seconds)
    rows = np.frombuffer(renderer.resources.gpu_mesh(scene.mesh).vbo.read(), np.float32).reshape(scene.mesh.vertex_count, -1)
    pv, nv, tv, faces = original_make_sphere(1.0, 64, 32)
    assert np.array_equal(rows[:, 0:8].view(np.uint32), np.hstack([pv, nv, tv]).view(np.uint32))
    assert np.array_equal(np.frombuffer(renderer.resources.gpu_mesh(scene.mesh).ibo.read(), np.uint32), faces.ravel())
