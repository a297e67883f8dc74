"""A glTF file in the playground (``playground.html?model=URL``, the file button, a drop):
drawn in headless Chromium as ``bumpkit render --mesh FILE`` draws it (>= 40 dB PSNR) with
the programs and defines the Python rules give each object, posed by its animation at a
time as ``--seconds`` poses it; what the page cannot draw is a one-line reason that leaves
the previous frame; nothing is logged as an error; the page's MikkTSpace tangents and
animation samples are bumpkit's."""

from __future__ import annotations

import itertools
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from tests.web.frames import decode, page_frame

MODELS = Path(__file__).resolve().parents[1] / "data" / "conformance"
SIZE = (640, 480)  # bumpkit render's default, as the other web tests
MIN_PSNR = 40.0
MIN_PSNR_MINIFIED_TEXT = {"TextureSettingsTest/TextureSettingsTest.glb": 38.0}
"""Where the file's trilinear filter minifies fine text (the labels), each GPU reads mip
levels it built itself (glGenerateMipmap: llvmpipe's natively, SwiftShader's here): 39.1 dB
apart on the labels only, every cell's colour equal. A wrong wrap or filter costs 15 dB and more."""
DRAWN = ("TextureCoordinateTest/TextureCoordinateTest-embedded.gltf",  # data: URIs, five materials
         "MultiUVTest/MultiUVTest.glb",  # TEXCOORD_1 chosen per texture
         "TextureSettingsTest/TextureSettingsTest.glb",  # wrap modes (GL's mirrored repeat) and filters
         "TextureTransformTest/TextureTransformTest.gltf",  # KHR_texture_transform, external images
         "NormalTangentTest/NormalTangentTest.glb",  # no TANGENT: MikkTSpace tangents made by the page
         "SimpleMorph/SimpleMorph.gltf",  # a morph target at the mesh's default weights
         "MorphPrimitivesTest/MorphPrimitivesTest.glb",  # targets on several primitives, node weights
         "RiggedSimple/RiggedSimple.glb")  # a skin at rest: placed by its joints, not its node
DROPPED = "OrientationTest/OrientationTest.glb"  # node rotations as quaternions and as matrices
OPENED = ("Box/Box.gltf", "Box/Box0.bin")  # a .gltf with a separate .bin, a node matrix


@pytest.fixture(scope="module")
def folder(site, tmp_path_factory):
    """The site with the conformance models copied under ``models/`` (same origin)."""
    out = tmp_path_factory.mktemp("gltf") / "site"
    shutil.copytree(site.folder, out)
    shutil.copytree(MODELS, out / "models")
    return out


@pytest.fixture(scope="module")
def page(folder):
    from tests.web.conftest import browser_on

    with browser_on(folder) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def renderer():
    from bumpkit.render import Renderer

    with Renderer(size=SIZE) as r:
        yield r


def native(renderer, path: Path, seconds: float | None = None):
    """``bumpkit render --mesh PATH [--seconds SECONDS]`` at the renderer's size, and the defines of its
    objects' programs in the order the page lists them (the static objects, then the scene's
    own): a file with an animation posed in the vertex stage as ``--animate`` poses it
    (:meth:`~bumpkit.scenes.Built.scene_at`), as the page plays it."""
    from bumpkit import scenes
    from bumpkit.render.draws import ObjectView

    built = scenes.build(mesh=str(path), aspect=renderer.size[0] / renderer.size[1], seconds=seconds)
    scene = built.scene_at(seconds or 0.0)
    defines = [dict(o.technique.bind(dict(o.params)).recipe(ObjectView(o, scene)).defines) for o in scene.extras]
    defines.append(dict(built.binding.recipe(scene).defines))
    return np.asarray(built.render(renderer)), defines


@pytest.mark.parametrize("model", DRAWN)
def test_a_model_is_drawn_as_bumpkit_render_draws_it(page, renderer, model):
    picture, data, problems = page_frame(page, f"model=models/{model}&size={SIZE[0]}x{SIZE[1]}")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    want, defines = native(renderer, MODELS / model)
    assert json.loads(data["bumpkitDefines"]) == defines
    assert _scored(model, picture, want) >= MIN_PSNR_MINIFIED_TEXT.get(model, MIN_PSNR)


def test_the_page_puts_each_program_together_as_the_python_injector_does(page, folder):
    """programFor (gltf_draw.js) against :func:`es_program` of the probe's recipe, for every
    property alone, every pair and all at once (of those a primitive can have together:
    one alpha mode; an unlit material has no layers, ``properties`` drops them): the define
    block and the text of the chunk list and text class."""
    from bumpkit.web.glsl_es import es_program
    from bumpkit.web.gltf_programs import _MATERIAL_CHANGES, features, probe

    _, table = features()
    layers = {p for p, change in _MATERIAL_CHANGES.items() if "layers" in change}
    apart = [{"alpha_mode=MASK", "alpha_mode=BLEND"}, *({"unlit", p} for p in layers)]
    together = lambda props: not any(pair <= set(props) for pair in apart)
    sets = [()] + [(p,) for p in table] + [pair for pair in itertools.combinations(table, 2) if together(pair)]
    sets += [tuple(p for p in table if p not in leave) for leave in ({"alpha_mode=MASK", "unlit"}, {"alpha_mode=BLEND", "unlit"},
                                                                     {"alpha_mode=MASK", *layers})]  # all at once
    # a layer's texture comes with its layer (gltf_draw.js's layerProperties)
    sets = list(dict.fromkeys(tuple(dict.fromkeys([*(table[p]["under"] for p in props if "under" in table[p]), *props]))
                              for props in sets))
    assert all(together(props) for props in sets)
    page.visit(page.base + "index.html")
    made = page.evaluate("import('./gltf_draw.js').then(async m => { const d = await m.gltfData(); "
                         f"return {json.dumps([list(s) for s in sets])}.map(p => m.programFor(d, p)); }})")
    for props, program in zip(sets, made):
        scene, binding, _ = probe(props)
        want = es_program(binding.recipe(scene))
        assert (program["vertex"], program["fragment"], program["defaults"]) == \
            (want["vertex"], want["fragment"], want["defaults"]), props


DEFORMATIONS = (("skin",), ("rigid",), ("skin", "morph_targets"), ("rigid", "morph_targets"),
                ("rigid", "morph_targets", "morph_normals"), ("rigid", "morph_targets", "morph_tangents"),
                ("skin", "morph_targets", "morph_normals", "morph_tangents"), ("rigid", "morph_targets", "morph_flat"))
"""How a mesh posed in the vertex stage may deform (gltf_pose.js's properties)."""


def test_the_page_puts_a_posed_meshs_program_together_as_the_python_injector_does(page):
    """programFor with a deformation (its properties and numbers, a smaller and a larger
    probe, with and without a material property that adds chunks) against
    :func:`es_program` of the probe's recipe: the deformation chunk and the defines with
    the mesh's numbers."""
    from bumpkit.web.glsl_es import es_program
    from bumpkit.web.gltf_programs import _probe_deformation, probe

    cases = [(props, size, extra) for props in DEFORMATIONS for size in (0, 1) for extra in ((), ("normal_map", "tangents"))]
    asked = [[list(extra), {"props": list(props), "numbers": _probe_deformation(props, size)[1]}] for props, size, extra in cases]
    page.visit(page.base + "index.html")
    made = page.evaluate("import('./gltf_draw.js').then(async m => { const d = await m.gltfData(); "
                         f"return {json.dumps(asked)}.map(([p, deformation]) => m.programFor(d, p, deformation)); }})")
    for (props, size, extra), program in zip(cases, made):
        scene, binding, _ = probe((*props, *extra), size)
        want = es_program(binding.recipe(scene))
        assert (program["vertex"], program["fragment"], program["defaults"]) == \
            (want["vertex"], want["fragment"], want["defaults"]), (props, size, extra)


def _choose(page, paths: list[Path]) -> None:
    """The file button given ``paths`` (as a person picks them), its change event fired."""
    root = page.call("DOM.getDocument", session=True)["root"]["nodeId"]
    node = page.call("DOM.querySelector", session=True, nodeId=root, selector="#model-file")["nodeId"]
    page.call("DOM.setFileInputFiles", session=True, nodeId=node, files=[str(p) for p in paths])


def _wait(page, check, what: str):
    import time

    deadline = time.monotonic() + page.timeout
    while True:
        data = page.evaluate("Object.assign({}, document.documentElement.dataset)")
        if check(data):
            return data
        assert time.monotonic() < deadline, what
        time.sleep(0.05)


def test_a_dropped_glb_or_opened_gltf_replaces_the_frame_and_a_bad_file_leaves_it(page, renderer, folder, tmp_path):
    """On a preset's page: files the page cannot draw (a cut GLB, a .gltf without its .bin,
    one that requires an extension the page does not read, points: the importer's words)
    each give one line and leave the frame;
    a drag orbits as ``--view`` does; a real drop of a .glb and the file
    button given a .gltf and its .bin each draw the model as bumpkit render does."""
    _, first, _ = page_frame(page, f"preset=ggsample09-bump&size={SIZE[0]}x{SIZE[1]}")
    bad = tmp_path / "bad.glb"
    bad.write_bytes((folder / "models" / DROPPED).read_bytes()[:100])
    box = folder / "models/Box"
    unread = tmp_path / "unread.gltf"  # an extension neither the page nor bumpkit render reads
    unread.write_text(json.dumps({**json.loads((box / "Box.gltf").read_text()),
                                  "extensionsRequired": ["EXT_lights_image_based"]}), encoding="utf-8")
    for files, reason in (([bad], "bad.glb: not a valid GLB file: its header says"),
                          ([box / "Box.gltf"], "Box.gltf: it refers to Box0.bin, which was not dropped with it"),
                          ([unread, box / "Box0.bin"],
                           "unread.gltf: requires the glTF extension(s) EXT_lights_image_based, which the page"),
                          ([_points(tmp_path)], "points.gltf: " + _native_error(tmp_path / "points.gltf"))):
        page.evaluate("delete document.documentElement.dataset.bumpkitError")
        _choose(page, files)
        data = _wait(page, lambda d: "bumpkitError" in d, f"no error for {files}")
        assert data["bumpkitError"].startswith(reason) and "\n" not in data["bumpkitError"]
        assert page.evaluate("document.getElementById('status').textContent") == data["bumpkitError"]
        assert data["bumpkitFrame"] == first["bumpkitFrame"] and "bumpkitModel" not in data
    glb = folder / "models" / DROPPED
    # a real drop: Chromium's drag and drop of a file from the desktop onto the canvas
    for kind in ("dragEnter", "dragOver", "drop"):
        page.call("Input.dispatchDragEvent", session=True, type=kind, x=100, y=100,
                  data={"items": [], "files": [str(glb)], "dragOperationsMask": 1})
    data = _wait(page, lambda d: d.get("bumpkitModel") == glb.name, "no frame of the drop")
    assert "bumpkitError" not in data
    want, defines = native(renderer, glb)
    assert json.loads(data["bumpkitDefines"]) == defines
    assert _scored(DROPPED, decode(data["bumpkitFrame"]), want) >= MIN_PSNR
    _choose(page, [folder / "models" / name for name in OPENED])
    data = _wait(page, lambda d: d.get("bumpkitModel") == "Box.gltf", "no frame of the files")
    box = folder / "models" / OPENED[0]
    assert _scored(OPENED[0], decode(data["bumpkitFrame"]), native(renderer, box)[0]) >= MIN_PSNR
    # a drag of 50 pixels to the right turns the orbit by 0.5 radians: bumpkit render --view of that azimuth
    x, y = page.evaluate("(r => [r.left + r.width / 2, r.top + r.height / 2])(document.getElementById('frame').getBoundingClientRect())")
    frames = int(data["bumpkitFrames"])
    for kind, at in (("mousePressed", x), ("mouseMoved", x + 50), ("mouseReleased", x + 50)):
        page.call("Input.dispatchMouseEvent", session=True, type=kind, x=at, y=y, button="left", buttons=1, clickCount=1)
    turned = decode(_wait(page, lambda d: int(d.get("bumpkitFrames", 0)) > frames, "no frame of the drag")["bumpkitFrame"])
    from bumpkit import scenes

    camera = scenes.build(mesh=str(box), aspect=SIZE[0] / SIZE[1]).scene.camera
    distance = float(np.linalg.norm(np.subtract(camera.eye, camera.target)))
    want = np.asarray(scenes.build(mesh=str(box), aspect=SIZE[0] / SIZE[1], view=(30.0 - np.degrees(0.5), 20.0),
                                   distance=distance).render(renderer))
    assert _scored("Box.gltf turned", turned, want) >= MIN_PSNR
    assert psnr(turned, decode(data["bumpkitFrame"])) < MIN_PSNR - 15  # the drag did turn it
    assert page.problems() == []


def _points(folder: Path) -> Path:
    """A .gltf whose one primitive is three POINTS, its buffer a data: URI."""
    import base64

    data = np.float32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]).tobytes()
    gltf = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"name": "dots", "primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 1, 0]}],
            "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
            "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64,"
                         + base64.b64encode(data).decode()}]}
    path = folder / "points.gltf"
    path.write_text(json.dumps(gltf), encoding="utf-8")
    return path


def _native_error(path: Path) -> str:
    """What bumpkit's importer says of the file, without the file's name."""
    from bumpkit.errors import InputError
    from bumpkit.mesh.load import load_model

    with pytest.raises(InputError) as caught:
        load_model(path)
    return str(caught.value).split(": ", 1)[1]


def _scored(model: str, picture, want) -> float:
    score = psnr(picture, want)
    print(f"{model}: {score:.2f} dB")
    return score


def _awkward_mesh():
    """A sphere (poles where triangles meet at one point, a uv seam) with the uvs of its
    left half mirrored (a second orientation), a cube (hard edges: corners welded apart),
    and a degenerate triangle and a zero-area uv triangle on shared vertices."""
    from bumpkit.mesh.mesh import Mesh
    from bumpkit.mesh.primitives import cube
    from bumpkit.mesh.sphere import ggsample09_sphere

    sphere, box = ggsample09_sphere(slices=12, stacks=6), cube(segments=2)
    uvs = sphere.uvs.copy()
    left = sphere.positions[:, 0] < 0
    uvs[left, 0] = 1.0 - uvs[left, 0]
    n = sphere.vertex_count
    extra = np.array([[0, 0, 1], [5, 6, 7]], np.uint32)  # two equal corners; three corners of one uv row
    return Mesh(positions=np.vstack([sphere.positions, box.positions]), normals=np.vstack([sphere.normals, box.normals]),
                uvs=np.vstack([uvs, box.uvs]).astype(np.float32),
                indices=np.vstack([sphere.indices, box.indices + n, extra]).astype(np.uint32))


def test_the_page_makes_the_tangents_bumpkit_makes(page):
    """gltf_tangents.js against :func:`bumpkit.mesh.tangents.generate_tangents`: the same
    vertices split off, each vertex's tangent within float32 rounding and its handedness."""
    from bumpkit.mesh.tangents import generate_tangents

    mesh = _awkward_mesh()
    want = generate_tangents(mesh)
    page.visit(page.base + "index.html")
    arrays = {name: [float(v) for v in np.asarray(getattr(mesh, name)).ravel()]
              for name in ("positions", "normals", "uvs", "indices")}
    made = page.evaluate("import('./gltf_tangents.js').then(m => { const a = " + json.dumps(arrays) + "; const out = "
                         "m.generateTangents({ positions: Float32Array.from(a.positions), normals: Float32Array.from(a.normals), "
                         "uvs: Float32Array.from(a.uvs), indices: Uint32Array.from(a.indices), uvs1: null, colors: null }); "
                         "return { positions: [...out.positions], tangents: [...out.tangents], indices: [...out.indices] }; })")
    assert len(made["positions"]) == want.positions.size and made["indices"] == want.indices.ravel().tolist()
    np.testing.assert_array_equal(np.float32(made["positions"]).reshape(-1, 3), want.positions)
    tangents = np.float32(made["tangents"]).reshape(-1, 4)
    np.testing.assert_array_equal(tangents[:, 3], want.tangents[:, 3])
    np.testing.assert_allclose(tangents[:, :3], want.tangents[:, :3], atol=2e-6)
    assert (want.tangents[:, 3] < 0).any() and len(want.positions) > mesh.vertex_count  # the mesh does split and mirror


ANIMATED = {"RiggedSimple/RiggedSimple.glb": (0.7, 1.6),  # a skin's joints rotated, scaled, moved (LINEAR, slerp)
            "AnimatedMorphCube/AnimatedMorphCube.glb": (1.3, 3.1),  # morph weights (LINEAR)
            "SimpleMorph/SimpleMorph.gltf": (2.5,)}
"""Models with an animation and the times (seconds) they are drawn at, between keys."""


@pytest.mark.parametrize("model", ANIMATED)
def test_a_model_is_posed_at_a_time_as_bumpkit_render_seconds_poses_it(page, renderer, model):
    """``?model=URL&time=T``, posed in the vertex stage, against ``bumpkit render --mesh M
    --seconds T`` (posed on the CPU, the reference): the frame at each time, which the
    frame at rest would not pass, and the programs' defines those ``--animate`` compiles."""
    rest = native(renderer, MODELS / model)[0]
    for seconds in ANIMATED[model]:
        picture, data, problems = page_frame(page, f"model=models/{model}&size={SIZE[0]}x{SIZE[1]}&time={seconds}")
        assert "bumpkitError" not in data, data["bumpkitError"]
        assert problems == []
        want, defines = native(renderer, MODELS / model, seconds)
        assert json.loads(data["bumpkitDefines"]) == defines
        assert "USE_SKINNING" in defines[-1], "posed in the vertex stage (a mesh without a skin: one joint, its node)"
        assert _scored(f"{model} at {seconds} s", picture, want) >= MIN_PSNR
        assert psnr(want, rest) < MIN_PSNR - 5  # the frame at rest would fail: the pose does show


def test_time_on_a_model_without_an_animation_is_refused_in_one_line(page):
    _, data, _ = page_frame(page, "model=models/Box/Box.gltf&size=64x48&time=1")
    assert data["bumpkitError"] == "model=models/Box/Box.gltf: time=1: Box.gltf has no animation, so every time draws the same picture"


def _tracks_in_page(page, tracks: list[dict], times: list[float]) -> list[list[list[float]]]:
    """gltf_animation.js's sample of each track (the page's shape: keys as lists) at ``times``."""
    page.visit(page.base + "index.html")
    return page.evaluate("import('./gltf_animation.js').then(m => " + json.dumps(tracks) + ".map(t => "
                         + json.dumps(times) + ".map(s => m.sample(t, s))))")


def _as_page_track(track) -> dict:
    return {"node": track.node, "path": track.path, "times": track.times.tolist(), "values": track.values.tolist(),
            "interpolation": track.interpolation}


def test_the_page_samples_the_animations_as_bumpkit_does(page):
    """gltf_animation.js against :class:`bumpkit.mesh.gltf_animation.Track`: the conformance
    models' tracks read by the page (readClips) equal Python's, and every track, theirs and
    made-up ones of each interpolation and path (STEP, CUBICSPLINE, slerp across the
    shorter arc), sampled at the same times (before the first key, on keys, between, after
    the last) agree to float64 rounding."""
    from bumpkit.mesh.gltf_animation import Track, read_clips
    from bumpkit.mesh.gltf_document import GltfDocument

    page.visit(page.base + "index.html")
    tracks = []
    for model in ANIMATED:
        clips = read_clips(GltfDocument(MODELS / model))
        read = page.evaluate("import('./gltf_read.js').then(m => m.openGltf('models/" + model + "')).then(d => "
                             "d.clips.map(c => ({ name: c.name, duration: c.duration, tracks: c.tracks })))")
        assert [(c["name"], c["duration"]) for c in read] == [(c.name, c.duration) for c in clips]
        for got, clip in zip(read, clips):
            assert got["tracks"] == [_as_page_track(t) for t in clip.tracks], model
        tracks += [t for clip in clips for t in clip.tracks]
    rng = np.random.default_rng(7)
    times = np.array([0.25, 0.5, 1.5, 2.0])
    for interpolation, path, width in (("STEP", "translation", 3), ("STEP", "weights", 2), ("CUBICSPLINE", "translation", 3),
                                       ("CUBICSPLINE", "rotation", 4), ("CUBICSPLINE", "weights", 3), ("LINEAR", "rotation", 4)):
        shape = (len(times), 3, width) if interpolation == "CUBICSPLINE" else (len(times), width)
        values = rng.normal(size=shape)
        if path == "rotation" and interpolation == "LINEAR":
            values /= np.linalg.norm(values, axis=1, keepdims=True)
            values[2] = -values[1] + 1e-3  # nearly opposite keys: the shorter arc, then the chord
        tracks.append(Track(node=0, path=path, times=times, values=values, interpolation=interpolation))
    at = sorted({-1.0, 10.0, *np.linspace(0, max(float(t.times[-1]) for t in tracks), 23).tolist(),
                 *tracks[0].times[:3].tolist()})
    made = _tracks_in_page(page, [_as_page_track(t) for t in tracks], at)
    for track, samples in zip(tracks, made):
        want = np.array([track.at(s) for s in at])
        np.testing.assert_allclose(np.array(samples), want, rtol=1e-12, atol=1e-12, err_msg=f"{track.path} {track.interpolation}")


def test_the_panel_plays_the_clip_as_bumpkit_render_animate_does(page, renderer):
    """The panel's time moved to T redraws the model posed at T with the camera as opened,
    as ``bumpkit render --animate`` draws its frame at T (``Built.scene_at``); play runs
    the clock, and where it stops the still frame is the pose at the time shown."""
    import time

    from bumpkit import scenes

    model = "RiggedSimple/RiggedSimple.glb"
    built = scenes.build(mesh=str(MODELS / model), aspect=SIZE[0] / SIZE[1])
    _, data, _ = page_frame(page, f"model=models/{model}&size={SIZE[0]}x{SIZE[1]}")
    frames = int(data["bumpkitFrames"])
    from bumpkit.web.playground_labels import LABELS

    legend = page.evaluate("document.querySelector('input[name=time]').closest('fieldset').querySelector('legend').textContent")
    assert legend.startswith(LABELS["clip_time"] + ": ") and LABELS["clip_time"] != LABELS["time"], legend  # seconds, not t
    page.evaluate("(() => { const t = document.querySelector('input[name=time]'); t.value = '1.6'; "
                  "t.dispatchEvent(new Event('input')); })()")
    data = _wait(page, lambda d: int(d.get("bumpkitFrames", 0)) > frames, "no frame of the time")
    assert data["bumpkitSeconds"] == "1.6"
    want = np.asarray(renderer.render(built.scene_at(1.6), built.binding, built.phase))
    assert _scored(f"{model} moved to 1.6 s", decode(data["bumpkitFrame"]), want) >= MIN_PSNR
    frames = int(data["bumpkitFrames"])
    page.evaluate("(() => { const p = document.querySelector('input[name=play]'); p.checked = true; "
                  "p.dispatchEvent(new Event('change')); })()")
    time.sleep(0.5)
    page.evaluate("(() => { const p = document.querySelector('input[name=play]'); p.checked = false; "
                  "p.dispatchEvent(new Event('change')); })()")
    data = _wait(page, lambda d: int(d.get("bumpkitFrames", 0)) > frames, "no still frame where play stopped")
    seconds = float(data["bumpkitSeconds"])
    assert seconds != 1.6 and 0 <= seconds < built.clip_seconds
    want = np.asarray(renderer.render(built.scene_at(seconds), built.binding, built.phase))
    assert _scored(f"{model} stopped at {seconds} s", decode(data["bumpkitFrame"]), want) >= MIN_PSNR


LAYERS = {"specular": {"KHR_materials_ior": {"ior": 1.8}, "KHR_materials_specular": {"specularFactor": 0.7, "specularColorFactor": [1.0, 0.6, 0.3]}},
          "clearcoat": {"KHR_materials_clearcoat": {"clearcoatFactor": 0.9, "clearcoatRoughnessFactor": 0.15}},
          "sheen": {"KHR_materials_sheen": {"sheenColorFactor": [0.9, 0.4, 0.2], "sheenRoughnessFactor": 0.5}},
          "transmission": {"KHR_materials_transmission": {"transmissionFactor": 0.8}},
          "volume": {"KHR_materials_transmission": {"transmissionFactor": 0.8},
                     "KHR_materials_volume": {"thicknessFactor": 0.6, "attenuationDistance": 0.5, "attenuationColor": [0.9, 0.5, 0.2]}}}
"""A material of each extension layer (the last sphere has them all)."""


def _layered_spheres(folder: Path, layers: bool = True) -> Path:
    """A row of spheres, each a material of :data:`LAYERS` over the same rough dielectric,
    and one with every layer (``layers`` false: the dielectric alone); their nodes scaled by
    0.8, which scales the volumes' thickness (bumpkit.mesh.gltf_volume_scale) on both sides."""
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import GltfBuilder

    sphere, b = ggsample09_sphere(slices=32, stacks=16), GltfBuilder()
    attributes = {"POSITION": sphere.positions, "NORMAL": sphere.normals, "TEXCOORD_0": sphere.uvs}
    every = {k: v for layer in LAYERS.values() for k, v in layer.items()}
    for k, (name, extensions) in enumerate([*LAYERS.items(), ("every layer", every)]):
        material = b.material(name=name, extensions=extensions if layers else {}, pbrMetallicRoughness={
            "baseColorFactor": [0.5, 0.55, 0.7, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.55})
        b.node(mesh=b.mesh(attributes, indices=sphere.indices.astype(np.uint32).ravel(), material=material),
               translation=[2.2 * (k % 3) - 2.2, 1.1 - 2.2 * (k // 3), 0.0], scale=[0.8, 0.8, 0.8])
    b.json["extensionsUsed"] = sorted({k for layer in LAYERS.values() for k in layer})
    return b.write_glb(folder / ("layers.glb" if layers else "plain.glb"))


def _page_and_native(page, renderer, path: Path):
    """The page's frame of the model file ``path`` (no error, nothing logged) and native's,
    the page's programs' defines checked equal to native's: (picture, want, defines)."""
    picture, data, problems = page_frame(page, f"model={path.name}&size={SIZE[0]}x{SIZE[1]}")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    want, defines = native(renderer, path)
    assert json.loads(data["bumpkitDefines"]) == defines
    return picture, want, defines


def test_a_files_material_layers_are_drawn_as_bumpkit_render_draws_them(page, renderer, folder):
    """Each extension layer (ior and specular, clearcoat, sheen with its albedo table,
    transmission, volume) and all at once: the native programs' defines, and the frame."""
    path = _layered_spheres(folder)
    picture, want, defines = _page_and_native(page, renderer, path)
    assert {"MATERIAL_SPECULAR", "MATERIAL_CLEARCOAT", "MATERIAL_SHEEN", "MATERIAL_VOLUME"} <= set().union(*defines)
    assert _scored("layers.glb", picture, want) >= MIN_PSNR
    assert psnr(native(renderer, _layered_spheres(folder, layers=False))[0], want) < MIN_PSNR - 10  # the layers show


def test_the_page_scales_a_volumes_thickness_by_its_node_as_the_importer_does(page, folder):
    """gltf_read.js's scaledVolume and gltf_draw.js's materialLayers against the importer:
    each mesh's thickness under nodes of scales 1, 2, (1, 2, 3) and a mirror
    (bumpkit.mesh.gltf_volume_scale: the mean column length)."""
    from bumpkit.mesh import load_model
    from tests.mesh.test_gltf_volume_scale import SCALES, expected_thickness, thicknesses, volume_file

    path = volume_file(folder / "volumes.glb", SCALES)
    page.visit(page.base + "index.html")
    got = page.evaluate("Promise.all([import('./gltf_read.js'), import('./gltf_draw.js')]).then(async ([r, d]) => { "
                        "const data = await d.gltfData(), model = await r.readGltf('volumes.glb'); "
                        "return model.meshes.map(m => d.materialLayers(data, model.materials[m.material]).thickness); })")
    assert got == pytest.approx(thicknesses(load_model(path)), rel=1e-12)
    assert got == pytest.approx([expected_thickness(s) for s in SCALES], rel=1e-12)
    # a clip that scales a volume's node: the vertex stage gives way to the CPU, as natively
    volume_file(folder / "grow.glb", [(1.0, 1.0, 1.0)], animated=True)
    why = page.evaluate("Promise.all([import('./gltf_read.js'), import('./gltf_draw.js'), import('./gltf_pose.js'), "
                        "import('./words.js')]).then(async ([r, d, p, w]) => { "
                        "w.pageWords(await (await fetch('site.json')).json()); "
                        "const data = await d.gltfData(), doc = await r.openGltf('grow.glb'); "
                        "return (await p.vertexStage(doc, data.deformation_limits)).whyNot; })")
    assert why == "grow.glb: an animated scale changes its volume's thickness"


def test_the_page_points_a_light_on_a_node_scaled_to_zero_as_the_importer_does(page, folder):
    """gltf_lights.js against bumpkit.mesh.gltf_lights: a spot on a node scaled to 0 (as
    stored, and by a clip at 1 s) shines down its node chain's rotations of -Z; a flattened
    ``matrix`` node is still the importer's one line."""
    from bumpkit.mesh import load_model
    from tests.mesh.test_gltf_lights import HIDDEN_POINTING, hidden_light_file, with_lights

    cases = {"hidden.glb": (hidden_light_file(folder / "hidden.glb", "spot", [1.0, 1.0, 0.0]), None),
             "hiding.glb": (hidden_light_file(folder / "hiding.glb", "spot", [0.0, 0.0, 0.0], animated=True), 1)}
    page.visit(page.base + "index.html")
    for name, (path, seconds) in cases.items():
        got = page.evaluate(f"import('./gltf_read.js').then(r => r.readGltf('{name}', {json.dumps(seconds)}))"
                            ".then(m => m.lights.map(l => ({ position: l.position, direction: l.direction })))")
        (light,) = load_model(path, seconds=seconds).lights
        np.testing.assert_allclose(got[0]["direction"], light.direction, atol=1e-12)
        np.testing.assert_allclose(got[0]["direction"], HIDDEN_POINTING, atol=1e-12)
        np.testing.assert_allclose(got[0]["position"], light.position, atol=1e-12)
    flat = with_lights([{"type": "directional"}], [{"extensions": {"KHR_lights_punctual": {"light": 0}},
                                                    "matrix": [0.0] * 15 + [1.0]}]).write_glb(folder / "flat.glb")
    _, data, _ = page_frame(page, "model=flat.glb&size=64x48")
    assert data["bumpkitError"] == "model=flat.glb: flat.glb: " + _native_error(flat)


def test_the_page_draws_the_scene_behind_a_transmissive_surface(page, renderer, folder):
    """The clear plane in front of the red quad (tests/render/test_transmission_behind.py):
    the page draws the quad behind first (pages/gltf_behind.js), as bumpkit render does, and
    reads it through the plane: the frame within MIN_PSNR of the native one, red through
    the plane where the quad is behind it."""
    from tests.render.test_transmission_behind import SIZE as SMALL, UPPER_LEFT, transmissive_file

    path = transmissive_file(folder, roughness=0.3, ior=1.5)
    picture, want, defines = _page_and_native(page, renderer, path)
    assert _scored(path.name, picture, want) >= MIN_PSNR
    x, y = (int(c * SIZE[0] / SMALL[0]) for c in UPPER_LEFT)  # the same view, 4:3 both
    red, green = picture[y, x, :2].astype(int)
    assert red > green + 60, (red, green)  # the quad, not the environment


def _textured_layers(folder: Path, textures: bool = True, only: tuple[str, ...] | None = None) -> Path:
    """Spheres whose layers are drawn through their textures: a clearcoat (R) with its
    roughness (G) in one image and a coat normal; a sheen colour (sRGB) with its roughness
    (A) at another size; a specular colour and weight; a transmission with a volume's
    thickness (G): each image a pattern of stripes and rings, of its own size (``textures``
    false: the same factors without them; ``only``: those of the materials named)."""
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import GltfBuilder

    sphere, b = ggsample09_sphere(slices=32, stacks=16), GltfBuilder()
    attributes = {"POSITION": sphere.positions, "NORMAL": sphere.normals, "TEXCOORD_0": sphere.uvs}
    rng = np.random.default_rng(5)

    def image(size, sampler=None):
        v, u = np.mgrid[0:size[0], 0:size[1]] / np.float32(size)[:, None, None]
        bands = [np.sin(u * 12 * np.pi), np.cos(v * 8 * np.pi), np.sin((u + v) * 6 * np.pi), np.cos(u * 4 * np.pi)]
        pixels = np.stack([0.5 + 0.45 * c for c in bands], axis=2) * 255
        return b.texture(b.png_image((pixels + rng.uniform(-6, 6, pixels.shape)).clip(0, 255).astype(np.uint8)), sampler=sampler)

    coat, normal, sheen, specular = image((32, 32)), image((16, 32)), image((24, 24)), image((32, 16))
    # the packed map is read with its first texture's sampler and coordinates: nearest, mirrored, moved
    glass = image((16, 16), {"magFilter": 9728, "minFilter": 9728, "wrapS": 33648, "wrapT": 33071})
    moved = {"KHR_texture_transform": {"offset": [0.25, 0.1], "scale": [2.0, 1.5], "rotation": 0.3}}
    materials = {
        "coat": {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatTexture": {"index": coat},
                                             "clearcoatRoughnessFactor": 0.6, "clearcoatRoughnessTexture": {"index": coat},
                                             "clearcoatNormalTexture": {"index": normal, "scale": 0.8}}},
        "sheen": {"KHR_materials_sheen": {"sheenColorFactor": [1.0, 0.8, 0.6], "sheenColorTexture": {"index": sheen},
                                          "sheenRoughnessFactor": 0.8, "sheenRoughnessTexture": {"index": sheen}}},
        "specular": {"KHR_materials_specular": {"specularTexture": {"index": specular},
                                                "specularColorTexture": {"index": specular}}},
        "glass": {"KHR_materials_transmission": {"transmissionFactor": 0.9, "transmissionTexture": {"index": glass, "extensions": moved}},
                  "KHR_materials_volume": {"thicknessFactor": 0.8, "thicknessTexture": {"index": glass},
                                           "attenuationColor": [0.9, 0.5, 0.3], "attenuationDistance": 0.7}}}
    if only is not None:
        materials = {name: extensions for name, extensions in materials.items() if name in only}
    if not textures:
        materials = {name: {e: {k: v for k, v in props.items() if not isinstance(v, dict)} for e, props in extensions.items()}
                     for name, extensions in materials.items()}
    for k, (name, extensions) in enumerate(materials.items()):
        material = b.material(name=name, extensions=extensions, pbrMetallicRoughness={
            "baseColorFactor": [0.5, 0.55, 0.7, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.55})
        b.node(mesh=b.mesh(attributes, indices=sphere.indices.astype(np.uint32).ravel(), material=material),
               translation=[2.2 * (k % 2) - 1.1, 1.1 - 2.2 * (k // 2), 0.0])
    b.json["extensionsUsed"] = sorted({"KHR_texture_transform", *(k for e in materials.values() for k in e)})
    return b.write_glb(folder / ("layer_maps.glb" if textures else "layer_factors.glb"))


def test_a_files_layer_textures_are_packed_and_drawn_as_bumpkit_render_draws_them(page, renderer, folder):
    """The extensions' textures (every one a layer map reads) packed by the page as
    bumpkit render packs them: the defines of their maps, and the frame; without their
    textures the frame differs."""
    path = _textured_layers(folder)
    picture, want, defines = _page_and_native(page, renderer, path)
    from bumpkit.techniques.material_layers import LAYER_MAPS

    assert set(LAYER_MAPS) <= set().union(*defines)  # every layer texture is drawn
    assert _scored("layer_maps.glb", picture, want) >= MIN_PSNR
    assert psnr(native(renderer, _textured_layers(folder, textures=False))[0], want) < MIN_PSNR - 10  # the textures show


def test_the_page_packs_the_layer_textures_as_layer_maps_does(page):
    """packLayers (gltf_layers.js) against :func:`bumpkit.scenes.layer_maps.layer_maps` on
    random images of different sizes in every slot: the same (layers, H, W, 4) floats (the
    sRGB colour decoded alike), each layer's fill where no texture gives a channel."""
    from bumpkit.mesh.model import MaterialDesc, TextureRef
    from bumpkit.scenes.layer_maps import PACKED_KINDS, layer_maps

    rng = np.random.default_rng(11)
    for drop in ((), ("clearcoat_roughness_texture", "sheen_color_texture", "specular_weight_texture")):
        fields = [f for kind in PACKED_KINDS.values() for f in kind.material_fields if f not in drop]
        images = {f: rng.integers(0, 256, (int(rng.integers(1, 7)), int(rng.integers(1, 7)), 4), dtype=np.uint8) for f in fields}
        refs = {f: TextureRef(image=im, source=f, srgb=any(k.is_colour(f) for k in PACKED_KINDS.values())) for f, im in images.items()}
        want = layer_maps(MaterialDesc(name="packed", **refs))
        page.visit(page.base + "index.html")
        asked = {f: {"width": im.shape[1], "height": im.shape[0], "texels": im.ravel().tolist()} for f, im in images.items()}
        made = page.evaluate("Promise.all([import('./gltf_layers.js'), import('./gltf_draw.js')]).then(async ([l, d]) => { "
                             "const data = await d.gltfData(); const images = " + json.dumps(asked) + "; "
                             "return data.layers.packed.map(k => { const p = l.packLayers(k, images); "
                             "return [k.sampler, p.layers, p.height, p.width, Array.from(p.data)]; }); })")
        for sampler, layers, height, width, values in made:
            name = next(k.name for k in PACKED_KINDS.values() if k.sampler == sampler)
            got = np.float32(values).reshape(layers, height, width, 4)
            assert got.shape == want[name].shape, sampler
            np.testing.assert_allclose(got, want[name], rtol=0, atol=2e-7, err_msg=f"{sampler} {drop}")


def _specular_glossy(folder: Path, sampler: dict | None = None, file_name: str = "glossy_spheres.glb") -> Path:
    """Spheres of KHR_materials_pbrSpecularGlossiness: factors alone; a diffuse texture with
    a specular-glossiness texture of another size (the glossiness in A), each read with
    ``sampler`` (None: the default, trilinear)."""
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import GltfBuilder

    sphere, b = ggsample09_sphere(slices=32, stacks=16), GltfBuilder()
    attributes = {"POSITION": sphere.positions, "NORMAL": sphere.normals, "TEXCOORD_0": sphere.uvs}
    v, u = np.mgrid[0:32, 0:32] / np.float32(32)
    diffuse = np.stack([0.5 + 0.4 * np.sin(u * 8 * np.pi), 0.4 + 0.3 * np.cos(v * 6 * np.pi), 0.6 + 0.3 * np.sin((u + v) * 4 * np.pi),
                        np.ones_like(u)], axis=2)
    v, u = np.mgrid[0:16, 0:24] / np.float32([16, 24])[:, None, None]
    glossy = np.stack([0.3 + 0.25 * np.sin(u * 6 * np.pi), 0.3 + 0.25 * np.cos(v * 4 * np.pi), 0.2 + 0.1 * u, 0.2 + 0.7 * v], axis=2)
    textures = [b.texture(b.png_image((image * 255).round().astype(np.uint8)), sampler=sampler) for image in (diffuse, glossy)]
    extension = "KHR_materials_pbrSpecularGlossiness"
    materials = {"factors": {"diffuseFactor": [0.6, 0.3, 0.2, 1.0], "specularFactor": [0.5, 0.4, 0.2], "glossinessFactor": 0.7},
                 "textured": {"diffuseFactor": [1.0, 0.9, 0.8, 1.0], "specularFactor": [0.9, 0.8, 1.0], "glossinessFactor": 0.9,
                              "diffuseTexture": {"index": textures[0]}, "specularGlossinessTexture": {"index": textures[1]}}}
    for k, (name, glossy_props) in enumerate(materials.items()):
        material = b.material(name=name, extensions={extension: glossy_props})
        b.node(mesh=b.mesh(attributes, indices=sphere.indices.astype(np.uint32).ravel(), material=material),
               translation=[2.2 * k - 1.1, 0.0, 0.0])
    b.json["extensionsUsed"] = [extension]
    return b.write_glb(folder / file_name)


def test_a_specular_glossiness_file_is_converted_and_drawn_as_bumpkit_render_draws_it(page, renderer, folder):
    """Specular-glossiness converted by the page (gltf_specgloss.js) as the importer
    converts it: the defines (the specular layer and its texture) and the frame."""
    path = _specular_glossy(folder)
    picture, want, defines = _page_and_native(page, renderer, path)
    assert any("MATERIAL_SPECULAR_MAP" in d for d in defines)
    assert _scored("glossy_spheres.glb", picture, want) >= MIN_PSNR


def test_the_page_converts_specular_glossiness_texels_as_the_importer_does(page):
    """convertedTexels (gltf_specgloss.js) against
    :func:`bumpkit.mesh.specular_glossiness.converted_textures` on random images of
    different sizes, with and without a diffuse texture: the same base colour and
    roughness floats."""
    from bumpkit.mesh.model import TextureRef
    from bumpkit.mesh.specular_glossiness import converted_textures

    rng = np.random.default_rng(3)
    page.visit(page.base + "index.html")
    for with_diffuse in (True, False):
        images = [rng.integers(0, 256, (int(rng.integers(1, 6)), int(rng.integers(1, 6)), 4), dtype=np.uint8) for _ in range(2)]
        specular, glossiness = [0.9, 0.5, 0.7], 0.8
        refs = [TextureRef(image=im, source="random", srgb=True) for im in images]
        base, rough = converted_textures(refs[0] if with_diffuse else None, refs[1], specular, glossiness)
        asked = [{"width": im.shape[1], "height": im.shape[0], "srgb": True, "texels": im.ravel().tolist()} for im in images]
        made = page.evaluate("import('./gltf_specgloss.js').then(m => { const [d, g] = " + json.dumps(asked) + "; "
                             f"const r = m.convertedTexels({'d' if with_diffuse else 'null'}, g, {specular}, {glossiness}); "
                             "return [r.base.height, r.base.width, Array.from(r.base.data), Array.from(r.roughness.data)]; })")
        height, width, got_base, got_rough = made
        want_base = np.concatenate([base.image, np.ones(base.image.shape[:2] + (1,), np.float32)], axis=2) \
            if base.image.shape[2] == 3 else base.image
        np.testing.assert_allclose(np.float32(got_base).reshape(height, width, 4), want_base, rtol=0, atol=3e-7)
        np.testing.assert_allclose(np.float32(got_rough).reshape(height, width, 4), rough.image, rtol=0, atol=3e-7)


def test_a_layer_factor_out_of_range_is_the_importers_one_line(page, folder):
    """... a specular-glossiness factor out of range too."""
    from tests.mesh.gltf_builder import quad_builder

    b = quad_builder()
    b.json["materials"] = [{"name": "coated", "extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 2}}}]
    b.json["meshes"][0]["primitives"][0]["material"] = 0
    path = b.write_glb(folder / "bad_coat.glb")
    _, data, _ = page_frame(page, "model=bad_coat.glb&size=64x48")
    assert data["bumpkitError"] == "model=bad_coat.glb: bad_coat.glb: " + _native_error(path)
    b.json["materials"][0]["extensions"] = {"KHR_materials_pbrSpecularGlossiness": {"glossinessFactor": 1.5}}
    path = b.write_glb(folder / "glossy.glb")
    _, data, _ = page_frame(page, "model=glossy.glb&size=64x48")
    assert data["bumpkitError"] == "model=glossy.glb: glossy.glb: " + _native_error(path)


def _lit_sphere(folder: Path) -> Path:
    """A sphere over a floor lit by a point light (a range) and a spot light of KHR_lights_punctual;
    an animation moves the point light's node across in 2 s."""
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import (
        QUAD_INDICES,
        QUAD_NORMALS,
        QUAD_POSITIONS,
        QUAD_UVS,
        GltfBuilder,
    )

    sphere, b = ggsample09_sphere(slices=32, stacks=16), GltfBuilder()
    material = b.material(name="clay", pbrMetallicRoughness={"baseColorFactor": [0.8, 0.7, 0.6, 1.0], "metallicFactor": 0.0,
                                                             "roughnessFactor": 0.5})
    b.node(mesh=b.mesh({"POSITION": sphere.positions, "NORMAL": sphere.normals, "TEXCOORD_0": sphere.uvs},
                       indices=sphere.indices.astype(np.uint32).ravel(), material=material))
    b.node(mesh=b.mesh({"POSITION": QUAD_POSITIONS * 3, "NORMAL": QUAD_NORMALS, "TEXCOORD_0": QUAD_UVS}, indices=QUAD_INDICES,
                       material=material), translation=[0.0, -1.0, 0.0], rotation=[-0.7071068, 0.0, 0.0, 0.7071068])
    b.json["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "name": "warm", "color": [1.0, 0.8, 0.6], "intensity": 12.0, "range": 8.0},
        {"type": "spot", "name": "cone", "intensity": 20.0, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}}]}}
    b.json["extensionsUsed"] = ["KHR_lights_punctual"]
    for light, place in ((0, {"translation": [1.5, 1.5, 2.0]}),
                         (1, {"translation": [-1.5, 2.5, 1.0], "rotation": [-0.5, -0.2, 0.0, 0.84]})):
        b.node(**place)
        b.json["nodes"][-1]["extensions"] = {"KHR_lights_punctual": {"light": light}}
    point = next(k for k, node in enumerate(b.json["nodes"]) if node.get("extensions", {}).get("KHR_lights_punctual") == {"light": 0})
    b.json["animations"] = [{"channels": [{"sampler": 0, "target": {"node": point, "path": "translation"}}],
                             "samplers": [{"input": b.accessor(np.float32([0.0, 2.0]), minmax=True),
                                           "output": b.accessor(np.float32([[1.5, 1.5, 2.0], [-2.5, 0.5, 1.0]]))}]}]
    return b.write_glb(folder / "lit.glb")


def test_a_file_with_lights_is_lit_by_them_as_bumpkit_render_lights_it(page, renderer, folder):
    """bumpkit render's default for a file with KHR_lights_punctual (its lights, not the
    directional one: the probe's defines), the lights in eye space for the page's view:
    the frame and each object's defines; the frame lit by bumpkit's light differs."""
    from bumpkit import scenes

    path = _lit_sphere(folder)
    picture, want, defines = _page_and_native(page, renderer, path)
    assert all(d.get("PUNCTUAL_LIGHTS") == 2 and "DEFAULT_LIGHT_OFF" in d for d in defines)
    assert _scored("lit.glb", picture, want) >= MIN_PSNR
    default = np.asarray(scenes.build(mesh=str(path), aspect=SIZE[0] / SIZE[1], lights="default").render(renderer))
    assert psnr(default, want) < MIN_PSNR - 5  # bumpkit's light alone would fail
    # the point light moved by the animation: placed by its node at that time, as --seconds places it
    moved, data, _ = page_frame(page, f"model=lit.glb&size={SIZE[0]}x{SIZE[1]}&time=1.5")
    assert "bumpkitError" not in data, data["bumpkitError"]
    there = native(renderer, path, 1.5)[0]
    assert _scored("lit.glb at 1.5 s", moved, there) >= MIN_PSNR
    assert psnr(there, want) < MIN_PSNR - 5


def _many_joints(folder: Path) -> Path:
    """A sphere skinned to the first of 49 joints (one more than the vertex stage takes),
    which an animation turns about +y."""
    from bumpkit.mesh.deformation import JOINT_LIMIT
    from bumpkit.mesh.sphere import ggsample09_sphere
    from tests.mesh.gltf_builder import GltfBuilder

    sphere, b = ggsample09_sphere(slices=16, stacks=8), GltfBuilder()
    n = len(sphere.positions)
    joints = [b.node(root=False) for _ in range(JOINT_LIMIT + 1)]
    b.json["nodes"][joints[0]]["children"] = joints[1:]
    b.json["scenes"][0]["nodes"].append(joints[0])
    weights = np.zeros((n, 4), np.float32)
    weights[:, 0] = 1.0
    b.json["skins"] = [{"joints": joints}]
    b.node(mesh=b.mesh({"POSITION": sphere.positions * np.float32([1.0, 0.5, 1.0]), "NORMAL": sphere.normals,
                        "JOINTS_0": np.zeros((n, 4), np.uint8), "WEIGHTS_0": weights}, indices=sphere.indices.astype(np.uint32).ravel()),
           skin=0)
    turn = np.float32([[0, 0, 0, 1], [0, 0.7071068, 0, 0.7071068], [0, 0, 0.7071068, 0.7071068]])
    b.json["animations"] = [{"channels": [{"sampler": 0, "target": {"node": joints[0], "path": "rotation"}}],
                             "samplers": [{"input": b.accessor(np.float32([0.0, 1.0, 2.0]), minmax=True), "output": b.accessor(turn)}]}]
    return b.write_glb(folder / "joints.glb")


def test_a_file_beyond_the_vertex_stage_is_posed_on_the_cpu_and_says_why_it_is_not_played(page, renderer, folder):
    """A skin of more joints than :data:`~bumpkit.mesh.deformation.JOINT_LIMIT`: as in
    ``bumpkit render`` the pose at a time is drawn all the same (the CPU path), and the
    status says why the panel does not play it."""
    path = _many_joints(folder)
    picture, data, problems = page_frame(page, f"model=joints.glb&size={SIZE[0]}x{SIZE[1]}&time=1.5")
    assert "bumpkitError" not in data, data["bumpkitError"]
    assert problems == []
    want, defines = native(renderer, path, 1.5)
    assert json.loads(data["bumpkitDefines"]) == defines and "USE_SKINNING" not in defines[-1]
    assert _scored("joints.glb at 1.5 s", picture, want) >= MIN_PSNR
    assert psnr(want, native(renderer, path)[0]) < MIN_PSNR - 5  # the pose does show
    status = page.evaluate("document.getElementById('status').textContent")
    assert status.endswith("; not played (the vertex stage cannot pose it: joints.glb: its skin has 49 joints "
                           "(the vertex stage takes 48))"), status
    assert page.evaluate("document.querySelector('input[name=play]')") is None
