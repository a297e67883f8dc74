"""Texture fetches per pixel: the counting rewrite, and counts drawn by the real shaders
on scenes where the answer follows from the shader's loop bounds."""

import numpy as np
import pytest

from bumpkit.bench.fetches import FetchCounter, counting_source, decode_counts


def test_counting_source_wraps_sampling_calls_only():
    text = ("#version 410 core\n"
            "// texture(x) in a comment\n"
            "vec4 f() { vec2 size = vec2(textureSize(height_map, 0));\n"
            "  return texture(color, uv) + textureLod(height_map, uv, 0.0) + textureGrad (height_map, uv, a, b); }\n")
    out = counting_source("chunks/x.glsl", text)
    assert "bumpkit_counted_texture(color, uv)" in out
    assert "bumpkit_counted_textureLod(height_map, uv, 0.0)" in out
    assert "bumpkit_counted_textureGrad(height_map, uv, a, b)" in out
    assert "textureSize(height_map, 0)" in out
    assert out.startswith("#version 410 core\n") and "int bumpkit_fetches = 0;" in out
    assert "void main" not in out  # not a fragment stage file with a main


def test_counting_source_replaces_fragment_main():
    text = "#version 410 core\nlayout (location = 0) out vec4 fc;\nvoid main()\n{\n    fc = texture(color, tc);\n}\n"
    out = counting_source("programs/x.frag.glsl", text)
    assert "void bumpkit_shaded_main()" in out
    assert out.count("void main()") == 1 and "bumpkit_shaded_main();" in out
    assert "fc = vec4(float(count / 256), float(count % 256), 0.0, 255.0) / 255.0;" in out


def test_counting_source_refuses_uncounted_sampling():
    with pytest.raises(ValueError, match=r"chunks/p\.glsl: the fetch counter does not count textureProj"):
        counting_source("chunks/p.glsl", "vec4 f() { return textureProj(color, p); }\n")
    with pytest.raises(ValueError, match="no 'layout"):
        counting_source("programs/y.frag.glsl", "#version 410 core\nout vec4 fc;\nvoid main() { fc = vec4(1); }\n")


def test_decode_counts_sixteen_bits():
    image = np.zeros((1, 3, 4), np.uint8)
    image[0, 0] = (1, 44, 0, 255)   # 300
    image[0, 1] = (0, 7, 0, 255)
    image[0, 2] = (255, 255, 255, 0)  # the clear colour: nothing written
    counts, written = decode_counts(image)
    assert counts.tolist() == [[300, 7, 0]] and written.tolist() == [[True, True, False]]


def _flat_scene(height: float):
    from bumpkit.analysis.scenes import accuracy_scene
    from bumpkit.render.scene import SurfaceMaps

    maps = SurfaceMaps(color=np.ones((8, 8, 4), np.float32), height=np.full((8, 8), height, np.float32),
                       name=f"flat-{height}", color_wrap="repeat")
    return accuracy_scene(maps, 30.0)


@pytest.mark.parametrize(("technique", "params", "expected"), [
    ("phong", {}, 1),                      # colour map
    ("normal-map", {}, 2),                 # + normal map
    ("height-bump", {}, 5),                # colour + four neighbours
    ("emboss", {}, 2),                     # pass 1 and pass 2 read the height, pass 3 nothing
    ("dot3", {}, 3),                       # colour + normal + normalisation cube
    ("parallax", {}, 3),                   # one height lookup + colour + normal
    # relief on a surface flush with the top of the volume: the first sample is on it,
    # no linear step, 6 halvings, colour, normal
    ("relief", {"shadow": "off"}, 1 + 6 + 2),
])
def test_counts_on_a_flat_top_surface(renderer, technique, params, expected):
    counter = FetchCounter(renderer)
    try:
        result = counter.count(_flat_scene(1.0), technique, params)
    finally:
        counter.release()
    assert result.pixels > 1000
    assert result.mean == result.max == expected
    assert np.all(result.counts[result.counts > 0] == expected)


@pytest.mark.parametrize("steps", [4, 20])
def test_relief_count_follows_its_step_count(renderer, steps):
    # at h = 0 every ray runs the whole linear search down to the floor
    counter = FetchCounter(renderer)
    try:
        result = counter.count(_flat_scene(0.0), "relief", {"shadow": "off", "relief_linear_steps": float(steps)})
    finally:
        counter.release()
    assert result.mean == result.max == 1 + steps + 6 + 2
