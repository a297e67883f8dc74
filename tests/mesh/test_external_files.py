"""Files stay inside the model's folder: every way a glTF or OBJ file names another file
(buffer URI, image URI, mtllib, an MTL map) x every way out of the folder (``../``, an
absolute path, a percent-encoded ``..``, a symbolic link pointing out) is refused with a
line that names the reference and the option; allowed, the same file loads; ``data:``
URIs, subfolders and links that stay inside work as before."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpkit.errors import InputError
from bumpkit.mesh import load_model
from bumpkit.mesh.gltf_document import GltfDocument
from tests.mesh.gltf_builder import quad_builder

TEXTURE = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]], np.uint8)
QUAD_OBJ = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"


def place(tmp_path: Path, how: str, name: str, data: bytes) -> str:
    """Put ``data`` outside the model folder ``tmp_path / 'model'`` and return the reference
    the model file uses to reach it in the way ``how`` says."""
    model, outside = tmp_path / "model", tmp_path / "elsewhere"
    model.mkdir(exist_ok=True)
    outside.mkdir(exist_ok=True)
    target = outside / name
    target.write_bytes(data)
    if how == "dotdot":
        return f"../elsewhere/{name}"
    if how == "absolute":
        return str(target)
    if how == "encoded":
        return f"..%2Felsewhere%2F{name}"
    if how == "symlink":
        (model / f"link-{name}").symlink_to(target)
        return f"link-{name}"
    if how == "linked-folder":
        if not (model / "shared").exists():
            (model / "shared").symlink_to(outside, target_is_directory=True)
        return f"shared/{name}"
    raise AssertionError(how)


ESCAPES = ["dotdot", "absolute", "encoded", "symlink", "linked-folder"]


def png_bytes(tmp_path) -> bytes:
    Image.fromarray(TEXTURE).save(tmp_path / "t.png")
    return (tmp_path / "t.png").read_bytes()


def gltf_with_buffer(tmp_path, how) -> Path:
    b = quad_builder()
    reference = place(tmp_path, how, "quad.bin", bytes(b.blob))
    path = tmp_path / "model" / "quad.gltf"
    b.write_gltf(path)  # writes model/quad.bin; the file is then pointed elsewhere
    (tmp_path / "model" / "quad.bin").unlink()
    text = path.read_text().replace('"uri": "quad.bin"', f'"uri": "{reference}"')
    path.write_text(text)
    return path


def gltf_with_image(tmp_path, how) -> Path:
    b = quad_builder(material=0)
    b.material(name="Painted", pbrMetallicRoughness={"baseColorTexture": {"index": b.texture(
        b.png_image(TEXTURE, uri="inside.png"))}})
    reference = place(tmp_path, how, "paint.png", png_bytes(tmp_path))
    path = tmp_path / "model" / "painted.glb"
    b.json["images"][0]["uri"] = reference
    b.external_images = {}
    return b.write_glb(path)


def obj_with_library(tmp_path, how) -> Path:
    reference = place(tmp_path, how, "m.mtl", b"newmtl red\nKd 1 0 0\n")
    path = tmp_path / "model" / "q.obj"
    path.write_text(f"mtllib {reference}\n" + QUAD_OBJ + "usemtl red\nf 1/1 2/2 3/3 4/4\n")
    return path


def obj_with_texture(tmp_path, how) -> Path:
    reference = place(tmp_path, how, "paint.png", png_bytes(tmp_path))
    model = tmp_path / "model"
    (model / "m.mtl").write_text(f"newmtl red\nmap_Kd {reference}\n")
    path = model / "q.obj"
    path.write_text("mtllib m.mtl\n" + QUAD_OBJ + "usemtl red\nf 1/1 2/2 3/3 4/4\n")
    return path


CASES = {
    "glTF buffer": (gltf_with_buffer, r"quad\.gltf: buffer 0 uri '{ref}' lies outside the model's folder"),
    "glTF image": (gltf_with_image, r"painted\.glb: material 'Painted' baseColorTexture: image 0 uri '{ref}' "
                                    r"lies outside the model's folder"),
    "OBJ mtllib": (obj_with_library, r"q\.obj:1: mtllib '{ref}' lies outside the model's folder"),
    "MTL map_Kd": (obj_with_texture, r"m\.mtl:2: material 'red': map_kd texture '{ref}' lies outside the model's "
                                     r"folder"),
}


def shown(reference: str, case: str) -> str:
    """The reference as the message quotes it (glTF URIs percent-decoded)."""
    text = reference.replace("%2F", "/") if case.startswith("glTF") else reference
    return text.replace(".", r"\.")


@pytest.mark.parametrize("case, how", [(case, how) for case in CASES for how in ESCAPES
                                       # OBJ and MTL paths are not URIs: %2F is no slash there
                                       if how != "encoded" or case.startswith("glTF")])
def test_references_out_of_the_folder_are_refused_and_allowed_with_the_option(tmp_path, case, how):
    make, pattern = CASES[case]
    path = make(tmp_path, how)
    reference = {"dotdot": "../elsewhere/", "absolute": str(tmp_path / "elsewhere") + "/", "encoded": "..%2Felsewhere%2F",
                 "symlink": "link-", "linked-folder": "shared/"}[how]
    name = {"glTF buffer": "quad.bin", "glTF image": "paint.png", "OBJ mtllib": "m.mtl", "MTL map_Kd": "paint.png"}[case]
    with pytest.raises(InputError) as got:
        load_model(path)
    message = str(got.value)
    assert "\n" not in message
    assert re.search(pattern.format(ref=shown(reference + name, case)), message), message
    assert "--allow-external-files" in message and "allow_external_files=True" in message
    model = load_model(path, allow_external_files=True)
    material = model.materials[model.meshes[0][1]]
    if case in ("glTF image", "MTL map_Kd"):
        np.testing.assert_array_equal(material.base_color_texture.image, TEXTURE)  # the 8-bit samples as stored
    if case == "OBJ mtllib":
        assert material.base_color[:3] == (1.0, 0.0, 0.0)


def test_data_uris_subfolders_and_links_inside_still_load(tmp_path):
    b = quad_builder(material=0)
    b.material(name="Painted", pbrMetallicRoughness={"baseColorTexture": {"index": b.texture(
        b.png_image(TEXTURE, uri="data"))}})
    embedded = b.write_gltf(tmp_path / "embedded.gltf", embed=True)
    assert load_model(embedded).materials[0].base_color_texture.image.shape == (2, 2, 3)

    (tmp_path / "textures").mkdir()
    Image.fromarray(TEXTURE).save(tmp_path / "textures" / "t.png")
    (tmp_path / "mats").mkdir()
    # an MTL in a subfolder may reach up to its siblings: they are still under the model's folder
    (tmp_path / "mats" / "m.mtl").write_text("newmtl red\nmap_Kd ../textures/t.png\n")
    (tmp_path / "link.png").symlink_to(tmp_path / "textures" / "t.png")
    (tmp_path / "mats" / "n.mtl").write_text("newmtl linked\nmap_Kd ../link.png\n")
    obj = tmp_path / "q.obj"
    obj.write_text("mtllib mats/m.mtl mats/n.mtl\n" + QUAD_OBJ + "usemtl red\nf 1/1 2/2 3/3\nusemtl linked\n"
                   "f 1/1 3/3 4/4\n")
    model = load_model(obj)
    for material in model.materials:
        np.testing.assert_array_equal(material.base_color_texture.image, TEXTURE)  # the 8-bit samples as stored


def test_a_model_found_through_a_link_reads_beside_the_link(tmp_path):
    """The folder is the one the model's path names (as for relative references)."""
    real = tmp_path / "real"
    real.mkdir()
    b = quad_builder()
    b.write_gltf(real / "quad.gltf")
    view = tmp_path / "view"
    view.mkdir()
    (view / "quad.gltf").symlink_to(real / "quad.gltf")
    shutil.copy(real / "quad.bin", view / "quad.bin")
    assert load_model(view / "quad.gltf").meshes[0][0].vertex_count == 4


def test_the_tangents_reader_applies_the_rule_to_buffers(tmp_path):
    path = gltf_with_buffer(tmp_path, "dotdot")
    with pytest.raises(InputError, match=r"buffer 0 uri '\.\./elsewhere/quad\.bin' lies outside"):
        GltfDocument(path)
    assert len(GltfDocument(path, allow_external_files=True).buffers[0]) > 0


def test_the_viewer_loads_models_under_the_same_rule(tmp_path):
    from bumpkit.viewer.sources import load_model_file

    path = obj_with_texture(tmp_path, "dotdot")
    with pytest.raises(InputError, match="lies outside the model's folder"):
        load_model_file(path)
    assert load_model_file(path, allow_external_files=True).vertex_count > 0


def run_cli(capsys, *args):
    from bumpkit.cli import main

    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("command", ["tangents", "render"])
def test_the_commands_refuse_and_allow_with_the_option(tmp_path, capsys, command):
    path = gltf_with_buffer(tmp_path, "dotdot") if command == "tangents" else obj_with_texture(tmp_path, "symlink")
    out = tmp_path / ("out.glb" if command == "tangents" else "out.png")
    args = ["tangents", path, "-o", out] if command == "tangents" else ["render", "--mesh", path, "--size", "32x24",
                                                                        "-o", out]
    code, _, err = run_cli(capsys, *args)
    assert code == 1 and err.count("\n") == 1 and err.startswith("bumpkit: "), err
    assert "lies outside the model's folder" in err and "--allow-external-files" in err
    assert not out.exists()
    code, _, err = run_cli(capsys, *args, "--allow-external-files")
    assert code == 0, err
    assert out.is_file()


def test_view_hands_the_option_to_the_viewer(tmp_path):
    from bumpkit.cli import build_parser
    from bumpkit.commands.view import view_options

    path = obj_with_texture(tmp_path, "dotdot")
    refused = view_options(build_parser().parse_args(["view", "--mesh", str(path)]))
    with pytest.raises(InputError, match="lies outside the model's folder"):
        refused.initial_state()
    allowed = view_options(build_parser().parse_args(["view", "--mesh", str(path), "--allow-external-files"]))
    state = allowed.initial_state()
    assert state.mesh_name == "q.obj" and state.mesh.vertex_count == 4
    # a model dropped on the window later follows the same choice
    from dataclasses import replace

    with pytest.raises(InputError, match="lies outside"):
        replace(refused, mesh=None).initial_state().drop(path)
    replace(allowed, mesh=None).initial_state().drop(path)
