"""Every surface-detail technique on a loaded model: ``--mesh wall.glb --technique pom
--height h.png`` draws the technique on the model's material (its maps kept) with its
MikkTSpace frame, lit by either core; an OBJ's ``bump`` / ``disp`` map feeds the parallax
family as a height given on the command line does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpkit import scenes
from bumpkit.errors import InputError
from bumpkit.mesh.primitives import plane
from bumpkit.techniques import CATALOGUE

from ..mesh.gltf_builder import GltfBuilder

SIZE = (96, 72)
VIEW = "0,35"  # from above the wall's normal: parallax shifts, the light grazes the bricks
RED, BLUE = (200, 40, 40), (40, 60, 200)
BUMP_AND_PARALLAX = sorted(name for name, t in CATALOGUE.items() if t.family in ("classic-bump", "parallax"))
UNTEXTURED = {"emboss"}  # the lecture's emboss shades the untextured surface (§5.2)
OWN_SHADING = {"emboss", "dot3"}  # diffuse-only shading of their own (§5.2, §5.6), not the core's


def halves_texture(size: int = 32) -> np.ndarray:
    """RGB8: the left half red, the right half blue."""
    image = np.empty((size, size, 3), np.uint8)
    image[:, : size // 2] = RED
    image[:, size // 2:] = BLUE
    return image


def write_wall(path: Path, **material) -> Path:
    """A 2 x 2 wall of 16 x 16 quads facing +z, base colour texture red | blue, no normal map."""
    mesh = plane(segments=(16, 16))
    b = GltfBuilder()
    pbr = {"baseColorTexture": {"index": b.texture(b.png_image(halves_texture()))}, "metallicFactor": 0.0,
           "roughnessFactor": 0.6, **material.pop("pbr", {})}
    if "metallic_roughness" in material:
        mr = np.broadcast_to(np.uint8(material.pop("metallic_roughness")), (4, 4, 3)).copy()
        pbr["metallicRoughnessTexture"] = {"index": b.texture(b.png_image(mr))}
    index = b.material(name="wall", pbrMetallicRoughness=pbr, **material)
    attributes = {"POSITION": mesh.positions, "NORMAL": mesh.normals, "TEXCOORD_0": mesh.uvs}
    b.node(mesh=b.mesh(attributes, indices=mesh.indices.reshape(-1).astype(np.uint32), material=index, name="wall"))
    return b.write_glb(path)


def bricks_height(size: int = 64) -> np.ndarray:
    """uint8 heights: raised bricks (255) in mortar (0), 4 x 8 bricks, rows offset."""
    rows, cols = np.mgrid[0:size, 0:size]
    brick_h, brick_w = size // 8, size // 4
    shift = np.where((rows // brick_h) % 2 == 1, brick_w // 2, 0)
    mortar = (rows % brick_h < 2) | ((cols + shift) % brick_w < 2)
    return np.where(mortar, 0, 255).astype(np.uint8)


@pytest.fixture(scope="module")
def assets(tmp_path_factory):
    folder = tmp_path_factory.mktemp("walls")
    height = folder / "bricks_height.png"
    Image.fromarray(bricks_height()).save(height)
    return {"wall": write_wall(folder / "wall.glb"), "height": height, "folder": folder}


def draw(renderer, **choices) -> np.ndarray:
    renderer.resize(SIZE)
    return scenes.build(view=VIEW, aspect=SIZE[0] / SIZE[1], **choices).render(renderer)


def unclamped(renderer, **choices) -> np.ndarray:
    """The technique's program drawn into a float target (:meth:`Renderer.draw_data`):
    what it computes before 8 bits would clamp a NaN or an infinity away."""
    from bumpkit.render.uniforms import binding_uniforms

    renderer.resize(SIZE)
    built = scenes.build(view=VIEW, aspect=SIZE[0] / SIZE[1], **choices)
    binding = built.binding
    program = renderer.programs.get(binding.recipe(built.scene))
    return renderer.draw_data(program, built.scene, built.phase, binding_uniforms(binding, built.scene),
                              binding.draw_options(built.scene.maps), patches=built.technique.patches)


def halves_mean(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean RGB of the covered pixels of the left and the right half of the picture."""
    width = image.shape[1] // 2
    out = []
    for part in (image[:, :width], image[:, width:]):
        covered = part[..., 3] > 0
        out.append(part[covered][:, :3].astype(float).mean(axis=0))
    return out[0], out[1]


@pytest.mark.parametrize("lighting", ["blinn-phong", "pbr"])
@pytest.mark.parametrize("technique", BUMP_AND_PARALLAX)
def test_every_bump_and_parallax_technique_runs_on_the_models_material(renderer, assets, technique, lighting):
    params = {"lighting": lighting}
    plain = draw(renderer, mesh=assets["wall"], params=params)
    flat = draw(renderer, mesh=assets["wall"], technique=technique, params=params)
    image = draw(renderer, mesh=assets["wall"], technique=technique, height=assets["height"], params=params)
    covered = image[..., 3] > 0
    assert covered.mean() > 0.3, "the wall fills the frame"
    assert np.isfinite(unclamped(renderer, mesh=assets["wall"], technique=technique, height=assets["height"],
                                 params=params)).all(), "no NaN or infinity anywhere"
    both = covered & (flat[..., 3] > 0)
    assert np.abs(image[both][:, :3].astype(int) - flat[both][:, :3]).mean() > 3, "the heights change the picture"
    if technique not in OWN_SHADING:
        # without heights (flat and flush with the polygon at the default bias) the
        # technique is the material as its own technique draws it
        level_flat = draw(renderer, mesh=assets["wall"], technique=technique, params=params)
        same = (plain[..., 3] > 0) & (level_flat[..., 3] > 0)
        difference = np.abs(level_flat[same][:, :3].astype(int) - plain[same][:, :3])
        # (a march's texture lookups differ from a plain one's in the last bits, a few
        # levels on a few edge pixels)
        assert difference.mean() < 1.0 and (difference.max(axis=1) > 4).mean() < 0.05, (difference.mean(), difference.max())
    if technique not in UNTEXTURED:
        left, right = halves_mean(image)
        assert left[0] > left[2] + 30 and right[2] > right[0] + 30, "the base colour texture still shows"


def test_the_technique_keeps_the_models_material_maps(renderer, assets):
    """Emission and the metallic-roughness texture reach a catalogue technique drawn on the material."""
    folder = assets["folder"]
    choices = {"technique": "pom", "height": assets["height"], "params": {"lighting": "pbr", "environment_intensity": 0}}
    base = draw(renderer, mesh=assets["wall"], **choices).astype(int)
    glowing = draw(renderer, mesh=write_wall(folder / "glow.glb", emissiveFactor=[0.5, 0.5, 0.0]), **choices).astype(int)
    covered = base[..., 3] > 0
    gain = (glowing - base)[covered][:, :3].mean(axis=0)
    assert gain[0] > 20 and gain[1] > 20 and abs(gain[2]) < 3, "the emission (yellow) is added"
    metal = draw(renderer, mesh=write_wall(folder / "metal.glb", pbr={"metallicFactor": 1.0},
                                           metallic_roughness=(0, 150, 255)), **choices).astype(int)
    assert np.abs(metal - base)[covered][:, :3].mean() > 10, "the metallic-roughness texture makes it metal"


def test_the_command_line_draws_what_the_api_draws(renderer, assets, tmp_path, capsys):
    from bumpkit.cli import main

    out = tmp_path / "pom.png"
    code = main(["render", "--mesh", str(assets["wall"]), "--technique", "pom", "--height", str(assets["height"]),
                 "--view", VIEW, "--size", f"{SIZE[0]}x{SIZE[1]}", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    expected = draw(renderer, mesh=assets["wall"], technique="pom", height=assets["height"])
    np.testing.assert_array_equal(np.asarray(Image.open(out)), expected)


def test_a_height_without_a_technique_is_refused(assets):
    with pytest.raises(InputError, match="bricks_height.png: a model's materials read no height map; .*--technique pom"):
        scenes.request(mesh=assets["wall"], height=assets["height"])


def write_obj(folder: Path, name: str, map_line: str) -> Path:
    """A wall as OBJ + MTL: 2 x 2 quad facing +z, the colour texture red | blue, and ``map_line``."""
    Image.fromarray(halves_texture()).save(folder / "kd.png")
    (folder / f"{name}.mtl").write_text(f"newmtl wall\nKd 1 1 1\nmap_Kd kd.png\n{map_line}\n", encoding="utf-8")
    mesh = plane(segments=(8, 8))
    lines = [f"mtllib {name}.mtl", "o wall"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in mesh.positions]
    lines += [f"vt {s:.6f} {1.0 - t:.6f}" for s, t in mesh.uvs]  # OBJ's v runs up the image
    lines += ["vn 0 0 1", "usemtl wall"]
    lines += [f"f {a + 1}/{a + 1}/1 {b + 1}/{b + 1}/1 {c + 1}/{c + 1}/1" for a, b, c in mesh.indices.reshape(-1, 3)]
    path = folder / f"{name}.obj"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("keyword", ["bump", "disp"])
def test_an_objs_bump_or_disp_map_drives_pom_as_a_given_height_does(renderer, assets, tmp_path, keyword):
    Image.fromarray(bricks_height()).save(tmp_path / "h.png")
    with_map = write_obj(tmp_path, "mapped", f"{keyword} h.png")
    plain = write_obj(tmp_path, "plain", "")
    from_mtl = draw(renderer, mesh=with_map, technique="pom")
    from_option = draw(renderer, mesh=plain, technique="pom", height=tmp_path / "h.png")
    flat = draw(renderer, mesh=plain, technique="pom")
    covered = from_mtl[..., 3] > 0
    assert covered.mean() > 0.3
    assert np.abs(from_mtl.astype(int) - flat)[covered][:, :3].mean() > 3, "the MTL's heights are marched"
    np.testing.assert_allclose(from_mtl.astype(int), from_option, atol=1)


@pytest.mark.parametrize("technique", BUMP_AND_PARALLAX)
def test_a_flat_model_height_lies_on_the_polygon_for_every_technique(technique):
    """Without heights the flat field sits where the technique puts the polygon, whatever
    its placement parameters: s h + b = 0 (parallax: h = -b / s; displacement: -b / s;
    LearnOpenGL's depth 1 - h: h = 1)."""
    from bumpkit.techniques.placement import flush_height

    tech = CATALOGUE[technique]
    names = {p.name for p in tech.all_parameters()}
    h = flush_height(tech, {})
    if {"height_scale", "height_bias"} <= names:
        for scale, bias in ((0.05, -0.05), (0.1, -0.05), (0.08, 0.0)):
            assert flush_height(tech, {"height_scale": scale, "height_bias": bias}) == pytest.approx(
                min(1.0, max(0.0, -bias / scale)))
        assert h == pytest.approx(1.0)
    elif {"displacement_scale", "displacement_bias"} <= names:
        assert h == 0.0 and flush_height(tech, {"displacement_scale": 0.2, "displacement_bias": -0.1}) == 0.5
    elif "height_scale" in names:
        assert h == 1.0
    else:
        assert h == 0.0


def _placed(technique) -> dict:
    """Placement values whose flush height is neither default nor an end of [0, 1]."""
    from bumpkit.techniques.placement import HEIGHT_PLACEMENTS

    names = {p.name for p in CATALOGUE[technique].all_parameters()}
    for scale, bias in HEIGHT_PLACEMENTS:
        if {scale, bias} <= names:
            return {scale: 0.1, bias: -0.03}
    return {"height_scale": 0.07} if "height_scale" in names else {}


@pytest.mark.parametrize("technique", BUMP_AND_PARALLAX)
def test_a_model_without_heights_is_drawn_as_a_constant_height_map_at_its_flush_height(renderer, tmp_path, technique):
    """The one flat-field rule, for the values as drawn (given as params, placed after the
    scene is assembled): a material without heights draws as the same model with a
    constant height map at the technique's flush height would."""
    from bumpkit.techniques.placement import flush_height

    plain = write_obj(tmp_path, "plain", "")
    params = _placed(technique)
    h = flush_height(CATALOGUE[technique], params)
    constant = tmp_path / "constant.npy"
    np.save(constant, np.full((8, 8), h, np.float32))
    flat = draw(renderer, mesh=plain, technique=technique, params=params)
    given = draw(renderer, mesh=plain, technique=technique, params=params, height=constant)
    assert (flat[..., 3] > 0).mean() > 0.3
    assert np.abs(flat.astype(int) - given).max() <= 1


def test_only_the_binding_decides_a_flat_field():
    """No module makes a flat height field of its own (a 1 x 1 height map, a "flat"
    texture option): the binding's draw_options is the one place."""
    import re

    source = Path(__file__).resolve().parents[2] / "src" / "bumpkit"
    makers = [str(p.relative_to(source)) for p in source.rglob("*.py")
              if re.search(r"[\"']flat[\"']\s*:", p.read_text(encoding="utf-8"))]
    assert makers == ["techniques/model.py"]
