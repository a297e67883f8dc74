"""The playground's built-in stages, materials and techniques (``stage=``, ``material=``,
``technique=``) and its compare split (``compare=``), in headless Chromium against
``bumpkit render --mesh S --material M --technique T``: the menus come from the scene
library and the catalogue, a sample that holds every stage and every material matches the
native frame at >= 40 dB, each menu changes the frame, a bad name is one line naming it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from bumpkit.scenes.names import MATERIAL_NAMES, STAGE_NAMES
from bumpkit.techniques import CATALOGUE
from bumpkit.web.blobs import read_json
from tests.web.frames import canvas, decode, page_frame, pick

SIZE = (640, 480)  # at 320x240 a few pairs score 37-39 dB (docs/reference/web.md: minified maps alias)
MIN_PSNR = 40.0


def library(site) -> dict:
    return json.loads((site.folder / "site.json").read_text())["library"]


def native(renderer, size=SIZE, **choices) -> np.ndarray:
    from bumpkit import scenes

    renderer.resize(size)
    return np.asarray(scenes.build(**choices).render(renderer))


def sample(index: dict) -> list[tuple[str, str, str]]:
    """Every stage and every material at least once, each with a different technique
    (stepping through the catalogue), skipping the pairs the site does not draw."""
    techniques = list(index["techniques"])
    out, step = [], 0
    for i in range(max(len(STAGE_NAMES), len(MATERIAL_NAMES))):
        stage, material = STAGE_NAMES[i % len(STAGE_NAMES)], MATERIAL_NAMES[i % len(MATERIAL_NAMES)]
        while material in index["pairs_not_drawn"].get(techniques[step % len(techniques)], {}):
            step += 1
        out.append((stage, material, techniques[step % len(techniques)]))
        step += 7  # co-prime with the catalogue's length: the sample walks all of it
    return out


def test_the_library_is_the_scene_library_and_the_catalogue(site):
    index = library(site)
    assert list(index["stages"]) == list(STAGE_NAMES) and list(index["materials"]) == list(MATERIAL_NAMES)
    drawn_or_not = [*index["techniques"], *(k.split("=", 1)[1] for k in index["not_drawn"] if k.startswith("technique="))]
    assert sorted(drawn_or_not) == sorted(CATALOGUE)
    assert "no tessellation" in index["not_drawn"]["technique=displacement"]
    table = (site.folder / "index.html").read_text()
    for technique, materials in index["pairs_not_drawn"].items():
        for material, why in materials.items():
            assert f"technique={technique} material={material}</td><td>{why.replace(chr(39), '&#x27;')}" in table


def test_a_material_changes_no_program():
    """The page takes a technique's program by the stage's scene features alone: no
    built-in material may add one (a mirrored wrap, uv transforms would)."""
    from bumpkit import scenes
    from bumpkit.techniques.model import scene_defines

    for stage in STAGE_NAMES:
        alone = scene_defines(scenes.build(mesh=stage).scene)
        for material in MATERIAL_NAMES:
            assert scene_defines(scenes.build(mesh=stage, material=material).scene) == alone, (stage, material)


def test_every_stage_and_material_draws_the_native_frame(site, browser, renderer):
    scores, failures = {}, []
    for stage, material, technique in sample(library(site)):
        query = f"stage={stage}&material={material}&technique={technique}"
        picture, data, problems = page_frame(browser, f"{query}&size={SIZE[0]}x{SIZE[1]}")
        if picture is None or problems:
            failures.append(f"{query}: {data.get('bumpkitError')} {problems}")
            continue
        scores[query] = psnr(picture, native(renderer, mesh=stage, material=material, technique=technique))
        if scores[query] < MIN_PSNR:
            failures.append(f"{query}: {scores[query]:.2f} dB")
    print("PSNR (dB):", json.dumps({k: round(v, 2) for k, v in scores.items()}))
    assert not failures, "; ".join(failures)


def test_the_menus_are_generated_and_each_changes_the_frame(site, browser):
    picture, data, problems = page_frame(browser, "stage=plane&material=bricks&technique=normal-map&size=96x72")
    assert picture is not None and not problems, data.get("bumpkitError")
    def options(name):
        return browser.evaluate(f"[...document.querySelectorAll('select[name={name}] option')].map(o => o.value)")

    assert options("stage") == list(STAGE_NAMES) and options("material") == list(MATERIAL_NAMES)
    assert set(library(site)["techniques"]) <= set(options("technique"))
    frames = [picture]
    for menu, value in (("stage", "sphere"), ("material", "planet"), ("technique", "phong"), ("compare", "normal-map")):
        data = pick(browser, menu, value)
        assert "bumpkitError" not in data, (menu, data["bumpkitError"])
        shown = canvas(browser) if menu == "compare" else decode(data["bumpkitFrame"])
        assert psnr(shown, frames[-1]) < MIN_PSNR - 5, f"{menu}={value} hardly changes the frame"
        frames.append(shown)
    assert browser.evaluate("location.search") == "?stage=sphere&material=planet&technique=phong&size=96x72"
    assert browser.problems() == []


def test_the_compare_split_shows_the_other_technique_on_the_left(browser, renderer):
    """compare=NAME: left of the divider NAME on the page's stage and material, right the
    page's technique (on the pixels both native frames cover); the page's frame is its own."""
    query = "stage=plane-grazing&material=bricks&technique=pom&compare=normal-map"
    picture, data, problems = page_frame(browser, f"{query}&size={SIZE[0]}x{SIZE[1]}")
    assert picture is not None and not problems, data.get("bumpkitError")
    assert data["bumpkitSplit"] == "compare:normal-map"
    shown = canvas(browser)
    scene = {"mesh": "plane-grazing", "material": "bricks"}
    left, right = native(renderer, technique="normal-map", **scene), native(renderer, technique="pom", **scene)
    half = SIZE[0] // 2
    covered = (left[..., 3] == 255) & (right[..., 3] == 255)
    on_left, on_right = np.zeros_like(covered), np.zeros_like(covered)
    on_left[:, :half], on_right[:, half:] = covered[:, :half], covered[:, half:]
    assert psnr(shown, left, on_left) >= MIN_PSNR and psnr(shown, right, on_right) >= MIN_PSNR
    assert psnr(left, right, on_left) < MIN_PSNR - 10  # the two techniques do differ there
    assert psnr(picture, right) >= MIN_PSNR


def test_pbr_lighting_draws_the_native_frame(browser, renderer):
    """lighting=pbr (the glTF core: the colour map in linear light, the environment's light),
    by link on a preset and from the panel's menu on a stage and material."""
    picture, data, problems = page_frame(browser, f"preset=pom-shadows&set=lighting:pbr&size={SIZE[0]}x{SIZE[1]}")
    assert picture is not None and not problems, data.get("bumpkitError")
    pbr = native(renderer, preset="pom-shadows", params={"lighting": "pbr"})
    assert psnr(picture, pbr) >= MIN_PSNR and psnr(native(renderer, preset="pom-shadows"), pbr) < MIN_PSNR - 10
    scene = {"mesh": "wall", "material": "bricks", "technique": "pom"}
    picture, data, problems = page_frame(browser, "stage=wall&material=bricks&technique=pom&size=640x480")
    assert picture is not None and not problems, data.get("bumpkitError")
    data = pick(browser, "lighting", "pbr")
    assert psnr(decode(data["bumpkitFrame"]), native(renderer, params={"lighting": "pbr"}, **scene)) >= MIN_PSNR
    assert browser.problems() == []


@pytest.mark.parametrize("query, words", [
    ("stage=nope", "stage=nope: unknown; choose from: sphere, sphere-low"),
    ("material=nope", "material=nope: unknown; choose from: planet, bricks"),
    ("stage=plane&technique=displacement", "technique=displacement: not drawn in the browser: WebGL2 has no tessellation"),
    ("stage=plane&preset=phong", "preset=phong: stage= and material= draw with preset=ggsample09-bump's settings"),
    ("preset=phong&compare=nope", "compare=nope: unknown; choose from:"),
    ("material=planet&technique=blinn", "technique=blinn: not drawn on material=planet: not in the site: its"),
])
def test_a_bad_name_is_one_line_naming_it(browser, query, words):
    picture, data, problems = page_frame(browser, query)
    assert picture is None and not problems
    assert data["bumpkitError"].startswith(words) and "\n" not in data["bumpkitError"], data["bumpkitError"]


def test_every_library_page_loads_at_most_5_mb(site):
    """A stage, material and technique's page: the site's own files, the three parts and the
    blobs they read (the material's textures only for the samplers the technique reads)."""
    from bumpkit.web.library_data import blob_files

    index, folder = library(site), site.folder
    def part(path):
        return read_json(folder, path)

    def size(files):
        return sum(site.sizes[f] for f in files)

    pages = sum(s for name, s in site.sizes.items() if "/" not in name)
    stages = {name: part(path) for name, path in index["stages"].items()}
    materials = {name: part(path)["textures"] for name, path in index["materials"].items()}
    largest = 0
    for technique, files in index["techniques"].items():
        for stage_name, stage in stages.items():
            frame = part(files[stage["features"]])
            keys = {s["key"] for d in frame["draws"] for s in d["samplers"].values()}
            for material, textures in materials.items():
                if material in index["pairs_not_drawn"].get(technique, {}):
                    continue
                blobs = blob_files(stage) | blob_files(frame) | set().union(*(blob_files(textures[k]) for k in keys))
                largest = max(largest, pages + size(blobs) + site.sizes[index["stages"][stage_name]]
                              + site.sizes[files[stage["features"]]] + site.sizes[index["materials"][material]])
    assert 0 < largest <= 5 * 2**20, f"a library page loads {largest / 2**20:.1f} MiB"
