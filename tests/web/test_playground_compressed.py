"""Compressed glTF files in the playground: Draco primitives, meshopt buffer views (every mode
and filter of the conformance files, KHR_mesh_quantization's integers, the fallback buffers
left unread), KTX2 textures (UASTC, Zstandard) and WebP ones, each drawn in headless Chromium
as ``bumpkit render --mesh FILE`` draws it (>= 40 dB PSNR, the model visibly there), by
decoders loaded from the site itself only when a file needs them; a corrupt stream, a broken
rule of an extension or a decoder that cannot load is one line (the importer's words where
it has them) that leaves the previous frame."""

from __future__ import annotations

import io
import json
import shutil
import struct
from pathlib import Path

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from tests.web.frames import page_frame
from tests.web.test_playground_gltf import MIN_PSNR, MODELS, SIZE, native

COMPRESSED = {  # the file: its uncompressed original (the same picture, give or take quantisation)
    "Box/glTF-Draco/Box.gltf": "Box/Box.gltf",
    "RiggedSimple/glTF-meshopt/RiggedSimple.glb": "RiggedSimple/RiggedSimple.glb",  # octahedral, quaternion filters
    "TextureCoordinateTest/glTF-meshopt/TextureCoordinateTest.glb": "TextureCoordinateTest/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF-meshopt/TextureCoordinateTest-float.glb":  # the exponential filter
        "TextureCoordinateTest/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF-meshopt-fallback/TextureCoordinateTest.glb":  # its fallback .bin not fetched
        "TextureCoordinateTest/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF-meshopt-fallback/TextureCoordinateTest-unquantised.glb":
        "TextureCoordinateTest/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF-KTX2/TextureCoordinateTest.glb": "TextureCoordinateTest/TextureCoordinateTest.glb",
    "webp/TextureCoordinateTest-webp.glb": "TextureCoordinateTest/TextureCoordinateTest.glb",  # made below
}
LINES = Path(__file__).resolve().parents[1] / "data" / "meshopt" / "lines-meshopt.glb"


@pytest.fixture(scope="module")
def folder(site, tmp_path_factory):
    """The site with the conformance models under ``models/``, a WebP variant of one and the
    meshopt LINES file beside them."""
    out = tmp_path_factory.mktemp("compressed") / "site"
    shutil.copytree(site.folder, out)
    shutil.copytree(MODELS, out / "models")
    (out / "models" / "webp").mkdir()
    _as_webp(MODELS / "TextureCoordinateTest/TextureCoordinateTest.glb", out / "models/webp/TextureCoordinateTest-webp.glb")
    shutil.copy2(LINES, out / "models" / LINES.name)
    return out


@pytest.fixture(scope="module")
def page(folder):
    from tests.web.conftest import browser_on

    with browser_on(folder) as chromium:
        chromium.folder = folder
        yield chromium


@pytest.fixture(scope="module")
def renderer():
    from bumpkit.render import Renderer

    with Renderer(size=SIZE) as r:
        yield r


def _glb_parts(path: Path) -> tuple[dict, bytes]:
    data = path.read_bytes()
    length = struct.unpack_from("<I", data, 12)[0]
    json_part = json.loads(data[20:20 + length])
    rest = data[20 + length:]
    return json_part, rest[8:8 + struct.unpack_from("<I", rest, 0)[0]] if rest else b""


def _write_glb(path: Path, document: dict, binary: bytes) -> Path:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks)
    return path


def _as_webp(source: Path, target: Path) -> Path:
    """``source`` with each PNG image also stored as a lossless WebP (Pillow), each texture
    naming it by EXT_texture_webp (required), so that only a reader of WebP draws it."""
    from PIL import Image

    document, binary = _glb_parts(source)
    binary = bytearray(binary)
    first_webp = len(document["images"])
    for image in list(document["images"]):
        view = document["bufferViews"][image["bufferView"]]
        png = bytes(binary[view.get("byteOffset", 0):view.get("byteOffset", 0) + view["byteLength"]])
        webp = io.BytesIO()
        Image.open(io.BytesIO(png)).save(webp, "WEBP", lossless=True, exact=True)
        binary += b"\0" * (-len(binary) % 4)
        document["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(webp.getvalue())})
        binary += webp.getvalue()
        document["images"].append({"bufferView": len(document["bufferViews"]) - 1, "mimeType": "image/webp"})
    for texture in document["textures"]:
        texture.setdefault("extensions", {})["EXT_texture_webp"] = {"source": first_webp + texture["source"]}
    for key in ("extensionsUsed", "extensionsRequired"):
        document[key] = sorted(set(document.get(key, [])) | {"EXT_texture_webp"})
    document["buffers"][0]["byteLength"] = len(binary) + (-len(binary) % 4)
    return _write_glb(target, document, bytes(binary))


def _resources(page) -> list[str]:
    return page.evaluate("performance.getEntriesByType('resource').map(e => e.name)")


@pytest.mark.parametrize("model", COMPRESSED)
def test_a_compressed_file_is_drawn_as_bumpkit_render_draws_it(page, renderer, model):
    picture, data, problems = page_frame(page, f"model=models/{model}&size={SIZE[0]}x{SIZE[1]}")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    path = page.folder / "models" / model
    want, defines = native(renderer, path)
    assert json.loads(data["bumpkitDefines"]) == defines
    # the model is there: the frame is its uncompressed original's, not the empty stage's
    original = native(renderer, MODELS / COMPRESSED[model])[0]
    empty = np.broadcast_to(want[:1, :1], want.shape)  # the background's corner colour everywhere
    scores = [psnr(picture, want), psnr(picture, original), psnr(picture, empty)]
    print(f"{model}: {scores[0]:.2f} dB (the original's frame {scores[1]:.2f} dB, the empty stage {scores[2]:.2f} dB)")
    assert scores[0] >= MIN_PSNR
    assert scores[1] > scores[2] + 10
    # nothing fetched from outside the site; the fallback buffers (with or without a file) not at all
    origin = page.evaluate("location.origin")
    assert all(url.startswith(origin + "/") for url in _resources(page))
    assert not any(url.endswith(".fallback.bin") for url in _resources(page))


def _broken_files(folder: Path) -> dict[str, list[Path]]:
    """Files whose compressed data the decoders refuse: a Draco bitstream cut short, a meshopt
    view whose mode is none of the three."""
    out = folder / "broken"
    out.mkdir(exist_ok=True)
    shutil.copy2(MODELS / "Box/glTF-Draco/Box.gltf", out / "Box.gltf")
    stream = (MODELS / "Box/glTF-Draco/0.bin").read_bytes()
    (out / "0.bin").write_bytes(stream[:20] + bytes(len(stream) - 20))  # the header kept, the rest zeros
    document, binary = _glb_parts(MODELS / "RiggedSimple/glTF-meshopt/RiggedSimple.glb")
    view = next(v for v in document["bufferViews"] if "EXT_meshopt_compression" in v.get("extensions", {}))
    view["extensions"]["EXT_meshopt_compression"]["mode"] = "VERTICES"
    return {"Draco": [out / "Box.gltf", out / "0.bin"],
            "meshopt": [_write_glb(out / "RiggedSimple-mode.glb", document, binary)]}


def _vendor_loads(page) -> list[str]:
    return [url for url in _resources(page) if "/vendor/" in url]


def test_decoders_load_only_for_a_file_that_needs_them_and_a_failure_is_one_line(page, renderer, tmp_path):
    """A preset and a plain .gltf load no decoder; a corrupt Draco stream and a meshopt view of
    an unknown mode are the importer's words, a decoder that cannot start (its WebAssembly
    refused) one line naming it, each leaving the frame; the meshopt LINES file is decoded,
    then refused as the importer refuses it; the Draco file is drawn after all that."""
    from tests.web.frames import decode
    from tests.web.test_playground_gltf import _choose, _native_error, _wait

    _, first, _ = page_frame(page, f"preset=ggsample09-bump&size={SIZE[0]}x{SIZE[1]}")
    box = MODELS / "Box"
    _choose(page, [box / "Box.gltf", box / "Box0.bin"])
    plain = _wait(page, lambda d: d.get("bumpkitModel") == "Box.gltf", "no frame of Box.gltf")
    assert first["bumpkitFrame"] != plain["bumpkitFrame"] and _vendor_loads(page) == []
    broken = _broken_files(tmp_path)
    cases = [(broken["Draco"], "", "Box.gltf: " + _native_error(broken["Draco"][0]).split("): ")[0] + "): "),
             (broken["meshopt"], "", "RiggedSimple-mode.glb: " + _native_error(broken["meshopt"][0])),
             ([page.folder / "models" / LINES.name], "", f"{LINES.name}: " + _native_error(LINES)),
             ([MODELS / "TextureCoordinateTest/glTF-KTX2/TextureCoordinateTest.glb"],
              "WebAssembly.instantiate = () => Promise.reject(new Error('out of memory'))",
              "TextureCoordinateTest.glb: the page cannot load its decoder basis_transcoder (KHR_texture_basisu) (")]
    page.evaluate("window.realInstantiate = WebAssembly.instantiate")
    for files, before, reason in cases:
        page.evaluate(f"delete document.documentElement.dataset.bumpkitError; {before}")
        _choose(page, files)
        data = _wait(page, lambda d: "bumpkitError" in d, f"no error for {files}")
        assert data["bumpkitError"].startswith(reason) and "\n" not in data["bumpkitError"], (data["bumpkitError"], reason)
        assert page.evaluate("document.getElementById('status').textContent") == data["bumpkitError"]
        assert data["bumpkitFrame"] == plain["bumpkitFrame"]
    assert "out of memory" in data["bumpkitError"]  # the transcoder's own reason, last
    assert any(url.endswith("/meshopt_decoder.mjs") for url in _vendor_loads(page))
    page.evaluate("WebAssembly.instantiate = window.realInstantiate")
    page.evaluate("delete document.documentElement.dataset.bumpkitModel")
    _choose(page, [box / "glTF-Draco/Box.gltf", box / "glTF-Draco/0.bin"])
    data = _wait(page, lambda d: d.get("bumpkitModel") == "Box.gltf", "no frame of the Draco file")
    assert psnr(decode(data["bumpkitFrame"]), native(renderer, box / "glTF-Draco/Box.gltf")[0]) >= MIN_PSNR
    # what was logged: only the transcoder's own words as its WebAssembly was refused
    assert [p for p in page.problems() if "out of memory" not in p] == []


def test_the_page_transcodes_a_ktx2_image_to_the_importers_rgba8(page):
    """The page's KTX2 picture (UASTC, Zstandard) is the importer's (alktx2), texel for texel:
    the same transcoder (another build), the same rows."""
    import base64

    from bumpkit.mesh.gltf_ktx2 import decode_ktx2

    document, binary = _glb_parts(MODELS / "TextureCoordinateTest/glTF-KTX2/TextureCoordinateTest.glb")
    image = next(i for i in document["images"] if i.get("mimeType") == "image/ktx2")
    view = document["bufferViews"][image["bufferView"]]
    ktx2 = binary[view.get("byteOffset", 0):view.get("byteOffset", 0) + view["byteLength"]]
    want = decode_ktx2(ktx2, "ktx2")
    page_frame(page, "preset=ggsample09-bump&size=64x48")
    texels = page.evaluate(f"""(async () => {{
        const {{ decodeKtx2 }} = await import('./gltf_ktx2.js');
        const bytes = Uint8Array.from(atob('{base64.b64encode(ktx2).decode()}'), c => c.charCodeAt(0));
        const bitmap = await decodeKtx2(bytes, 'ktx2', 'ktx2');
        const context = new OffscreenCanvas(bitmap.width, bitmap.height).getContext('2d');
        context.drawImage(bitmap, 0, 0);
        const rgba = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
        let text = '';
        for (let i = 0; i < rgba.length; i += 8192) text += String.fromCharCode(...rgba.subarray(i, i + 8192));
        return [bitmap.width, bitmap.height, btoa(text)];
    }})()""")
    got = np.frombuffer(base64.b64decode(texels[2]), np.uint8).reshape(texels[1], texels[0], 4)
    assert want[..., 3].min() == 255  # opaque: the canvas's premultiplied storage changes nothing
    assert np.array_equal(got, want)
