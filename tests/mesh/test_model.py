"""Model and material types: bounds, derived values, validation."""

from pathlib import Path

import numpy as np
import pytest

from bumpkit.mesh import MaterialDesc, Model, TextureRef
from bumpkit.mesh.primitives import cube, plane


def test_bounds_over_all_meshes():
    a = cube(size=2.0)
    b = plane(size=(1.0, 6.0))
    model = Model(meshes=[(a, 0), (b, 0)], materials=[MaterialDesc()], source=Path("x.glb"))
    lo, hi = model.bounds()
    assert lo.tolist() == [-1.0, -3.0, -1.0] and hi.tolist() == [1.0, 3.0, 1.0]
    assert model.triangle_count == a.triangle_count + b.triangle_count
    assert model.vertex_count == a.vertex_count + b.vertex_count


def test_material_index_must_exist():
    with pytest.raises(ValueError, match="uses material 1"):
        Model(meshes=[(cube(), 1)], materials=[MaterialDesc()], source=Path("x.glb"))


def test_material_derived_values():
    m = MaterialDesc(base_color=(0.5, 0.25, 1.0, 0.4), metallic=0.5)
    assert m.alpha == 0.4 and m.diffuse == (0.25, 0.125, 0.5)
    assert not m.needs_tangents and m.textures() == {}
    image = np.zeros((2, 2, 3), np.float32)
    n = MaterialDesc(normal_texture=TextureRef(image, "n.png"))
    assert n.needs_tangents and list(n.textures()) == ["normal_texture"]
    with pytest.raises(ValueError, match="alpha_mode"):
        MaterialDesc(alpha_mode="CUTOUT")


def test_texture_ref_validation():
    image = np.zeros((2, 2, 4), np.float32)
    assert TextureRef(image, "a.png").size == (2, 2)
    with pytest.raises(ValueError, match="wrap_s"):
        TextureRef(image, "a.png", wrap_s="border")
    with pytest.raises(ValueError, match="mag_filter"):
        TextureRef(image, "a.png", mag_filter="linear_mipmap_linear")
    with pytest.raises(ValueError, match="float32"):
        TextureRef(image.astype(np.float64), "a.png")


def test_alpha_is_one_product_of_factor_map_and_vertex_colour():
    """coverage = base_color alpha · alpha map · vertex alpha; OPAQUE: 1 (MaterialDesc)."""
    rgba = np.zeros((2, 3, 4), np.float32)
    rgba[..., 3] = [[0.0, 0.5, 1.0], [0.25, 0.75, 1.0]]
    texture = TextureRef(rgba, "a.png")
    colors = np.float32([[1, 1, 1, 0.5], [0.2, 0.4, 0.6, 0.25]])
    for mode in ("MASK", "BLEND"):
        m = MaterialDesc(base_color=(1, 1, 1, 0.8), base_color_texture=texture, alpha_texture=texture, alpha_mode=mode)
        np.testing.assert_allclose(m.alpha_map(), 0.8 * rgba[..., 3])  # the texture's alpha once, times the factor
        np.testing.assert_array_equal(m.vertex_alpha(colors), colors)
        plain = MaterialDesc(base_color=(1, 1, 1, 0.3), alpha_mode=mode)
        np.testing.assert_allclose(plain.alpha_map(), [[0.3]])
    opaque = MaterialDesc(base_color=(1, 1, 1, 0.3), base_color_texture=texture, alpha_texture=texture)
    np.testing.assert_array_equal(opaque.alpha_map(), [[1.0]])
    np.testing.assert_array_equal(opaque.vertex_alpha(colors), np.float32([[1, 1, 1, 1], [0.2, 0.4, 0.6, 1]]))
    assert opaque.vertex_alpha(None) is None
    assert TextureRef(np.tile(np.float32([0.1, 0.2, 0.3]), (2, 2, 1)), "rgb.png").single()[0, 0] == np.float32(0.1)
