"""Vertex colours (glTF COLOR_0) reach every technique's program: a white, opaque vertex
colour changes no pixel, and a grey one darkens what the colour map lights."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bumpkit.mesh.tangents import generate_tangents
from bumpkit.render import Scene
from bumpkit.techniques import CATALOGUE

from .quad_scene import SIZE, constant_maps, quad

ALBEDO = (0.8, 0.45, 0.2, 1.0)


def coloured(mesh, rgba):
    return replace(mesh, colors=np.tile(np.float32(rgba), (mesh.vertex_count, 1)))


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_white_vertex_colours_change_nothing(renderer, name):
    mesh = generate_tangents(quad())  # the model path: MikkTSpace tangents, as loaded models get
    maps = constant_maps(ALBEDO, 0.5)
    renderer.resize(SIZE)
    plain = renderer.render(Scene(mesh=mesh, maps=maps, light_eye=(0.3, 0.4, 1.0)), name, 0.0)
    white = renderer.render(Scene(mesh=coloured(mesh, (1, 1, 1, 1)), maps=maps, light_eye=(0.3, 0.4, 1.0)), name, 0.0)
    np.testing.assert_array_equal(white, plain)


def test_vertex_colour_multiplies_the_colour_map(renderer):
    mesh = generate_tangents(quad())
    renderer.resize(SIZE)
    grey = renderer.render(Scene(mesh=coloured(mesh, (0.5, 0.5, 0.5, 1)), maps=constant_maps(ALBEDO, 0.0),
                                 light_eye=(0.0, 0.0, 1.0)), "phong", 0.0, {"kspec": 0.0})
    half = renderer.render(Scene(mesh=mesh, maps=constant_maps((0.4, 0.225, 0.1, 1.0), 0.0), light_eye=(0.0, 0.0, 1.0)),
                           "phong", 0.0, {"kspec": 0.0})
    assert np.abs(grey.astype(int) - half.astype(int)).max() <= 1
    assert (grey[..., 3] == 255).sum() > 1000
