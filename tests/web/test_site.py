"""The site ``bumpkit web`` writes, in a real browser (headless Chromium, WebGL2 on
SwiftShader): every preset it draws matches ``bumpkit render`` of the same preset, size
and time at >= 40 dB PSNR; time= and set= change the frame as they change the native one;
a bad option is one line naming it; nothing fails to load, nothing is logged as an
error; the page records when its first frame came (the benchmark times it); the site stays small."""

from __future__ import annotations

import base64
import io
import json

import numpy as np
import pytest

from bumpkit.analysis.metrics import psnr
from bumpkit.techniques import PRESETS
from bumpkit.web.blobs import descriptors, read_json
from tests.web.frames import page_frame

SIZE = (640, 480)  # bumpkit render's default; see docs/reference/web.md for why not smaller
MIN_PSNR = 40.0


def native(renderer, preset: str, **choices) -> np.ndarray:
    from bumpkit import scenes

    renderer.resize(SIZE)
    return np.asarray(scenes.build(preset=preset, **choices).render(renderer))


def test_the_site_lists_every_preset_drawn_or_why_not(site):
    assert sorted(site.drawn + list(site.not_drawn)) == sorted(PRESETS)
    assert "no tessellation" in site.not_drawn["bump-vs-displacement"]
    assert "displacement-vertex" in site.drawn  # the vertex form stands in for it
    index = json.loads((site.folder / "site.json").read_text())
    assert set(index["presets"]) == set(site.drawn) and index["not_drawn"] == site.not_drawn
    table = (site.folder / "index.html").read_text()
    assert all(f"preset={name}" in table for name in site.drawn)
    assert all(why in table for why in {w.replace("'", "&#x27;") for w in site.not_drawn.values()})


def test_the_site_is_small(site):
    assert site.total_bytes <= 10 * 2**20, f"site {site.total_bytes / 2**20:.1f} MiB"
    pages = sum(size for name, size in site.sizes.items() if "/" not in name)
    for name in site.drawn:
        frame = read_json(site.folder, f"frames/{name}.json.gz")
        blobs = {d["file"]: d["packed"] for d in descriptors(frame)}
        page = pages + site.sizes[f"frames/{name}.json.gz"] + sum(blobs.values())
        assert page <= 5 * 2**20, f"{name}: the page loads {page / 2**20:.1f} MiB"


def test_every_drawn_preset_matches_bumpkit_render(site, browser, renderer):
    scores, failures = {}, []
    for name in site.drawn:
        picture, data, problems = page_frame(browser, f"preset={name}&size={SIZE[0]}x{SIZE[1]}")
        if picture is None or problems:
            failures.append(f"{name}: {data.get('bumpkitError')} {problems}")
            continue
        scores[name] = psnr(picture, native(renderer, name))
        if scores[name] < MIN_PSNR:
            failures.append(f"{name}: {scores[name]:.2f} dB")
    print("PSNR (dB):", json.dumps({k: round(v, 2) for k, v in scores.items()}))
    assert not failures, "; ".join(failures)


def test_the_page_records_when_its_first_frame_came(browser):
    """The page's own figure, which ``bumpkit bench --only web`` reports against the 1.5 s
    aim (a benchmark: no time is asserted here): milliseconds after navigation, set once."""
    picture, data, problems = page_frame(browser, "")
    assert picture is not None and not problems
    first = float(data["bumpkitFirstFrameMs"])
    assert 0 < first < float(browser.evaluate("performance.now()"))


def test_every_technique_no_preset_draws_is_drawn_on_the_planet(site, browser, renderer):
    """technique=NAME for a technique without a drawn preset: bumpkit render --preset
    ggsample09-bump --technique NAME; every catalogue technique is drawn or says why not."""
    from bumpkit.techniques import CATALOGUE
    from bumpkit.web.site_writer import TECHNIQUE_STAGE

    assert sorted([*site.techniques, *site.techniques_not_drawn]) == sorted(CATALOGUE)
    assert set(site.techniques_not_drawn) == {"displacement"}
    own = [name for name, entry in site.techniques.items() if "frame" in entry]
    assert own  # gouraud-gloss, uv-scroll, pom-learnopengl have no preset of their own
    for name in own:
        picture, data, problems = page_frame(browser, f"technique={name}&size={SIZE[0]}x{SIZE[1]}")
        assert picture is not None and not problems, (name, data.get("bumpkitError"), problems)
        assert psnr(picture, native(renderer, TECHNIQUE_STAGE, technique=name)) >= MIN_PSNR, name


def test_time_and_set_draw_the_native_frame_of_those_values(browser, renderer):
    checks = [
        ("preset=ggsample09-bump&time=0.3", dict(preset="ggsample09-bump", time=0.3)),
        ("preset=normal-map&set=kshi:5,light_eye:-2;1;3,kdiff:0.9",
         dict(preset="normal-map", params={"kshi": 5.0, "light_eye": "-2,1,3", "kdiff": 0.9})),
        ("preset=pom-shadows&set=height_scale:0.08,shadow_softness:0.2",
         dict(preset="pom-shadows", params={"height_scale": 0.08, "shadow_softness": 0.2})),
    ]
    for query, choices in checks:
        picture, data, problems = page_frame(browser, f"{query}&size={SIZE[0]}x{SIZE[1]}")
        assert picture is not None and not problems, (query, data.get("bumpkitError"), problems)
        changed = native(renderer, choices["preset"])
        expected = native(renderer, **choices)
        assert psnr(picture, expected) >= MIN_PSNR, query
        assert psnr(expected, changed) < psnr(picture, expected) - 3.0, f"{query} hardly changes the frame"


@pytest.mark.parametrize("query, words", [
    ("preset=nope", "preset=nope: unknown; choose from:"),
    ("preset=bump-vs-displacement", "preset=bump-vs-displacement: not drawn in the browser: WebGL2 has no tessellation"),
    ("preset=phong&size=0x10", "size=0x10: must be WxH, both sides 1..4096"),
    ("preset=phong&time=-1", "time=-1: must be a finite number >= 0"),
    ("preset=phong&set=kshi:5000", "set=kshi:5000: takes 1 number(s) in 1..1024"),
    ("preset=phong&set=bogus:1", "set=bogus: the technique phong has no such parameter"),
    ("preset=phong&technique=pom", "technique=pom: drawn on preset=pom-shadows's scene"),
    ("technique=displacement", "technique=displacement: not drawn in the browser: WebGL2 has no tessellation"),
    ("technique=nope", "technique=nope: unknown; choose from:"),
])
def test_a_bad_option_is_one_line_naming_it(browser, query, words):
    picture, data, problems = page_frame(browser, query)
    assert picture is None and not problems
    assert data["bumpkitError"].startswith(words) and "\n" not in data["bumpkitError"]


def test_the_page_matrices_are_the_native_ones(site, browser):
    """pages/matrices.js against bumpkit.render.camera, at a few times and sizes."""
    from bumpkit import scenes
    from bumpkit.render.camera import aspect_ratio, multiply, normal_matrix

    browser.visit(browser.base + "index.html", settle=0)
    for name, phase, size in (("ggsample09", 0.37, (640, 480)), ("parallax", 0.0, (333, 100)), ("pom-shadows", 0.9, (64, 200))):
        scene = scenes.build(preset=name).scene
        mw = multiply(scene.camera.view(), scene.model(phase))
        expected = {"mw": mw, "mc": multiply(scene.camera.projection(aspect_ratio(*size)), mw), "mg": normal_matrix(mw)}
        got = browser.evaluate(f"""(async () => {{
            const m = await import('./matrices.js');
            const frame = await (await import('./data.js')).fetchJSON('frames/{name}.json.gz');
            return m.frameMatrices(frame, {phase}, {size[0]}, {size[1]});
        }})()""")
        for key, matrix in expected.items():
            # float32 step for step; the browser's cos/sin/tan may differ from the C library's in the last bit
            np.testing.assert_allclose(np.reshape(got[key], (4, 4)), matrix, rtol=0, atol=4e-7 * max(1, np.abs(matrix).max()),
                                       err_msg=f"{name} {key}")


def test_the_products_the_page_forms_are_the_renderers():
    from bumpkit.render.uniforms import lighting_products
    from bumpkit.web.scene_data import PRODUCTS

    values = {"kamb": (0.3, 0.7, 0.11, 1.0), "lamb": (0.9, 0.2, 0.33, 1.0), "kdiff": (0.1, 0.2, 0.3, 1.0),
              "ldiff": (3.0, 1.5, 0.7, 0.0), "kspec": (0.5, 0.6, 0.7, 1.0), "lspec": (0.1, 1.1, 2.1, 0.0)}
    products = lighting_products(values)
    assert set(products) == set(PRODUCTS)
    for name, (k, l) in PRODUCTS.items():
        assert products[name] == tuple(float(np.float32(a) * np.float32(b)) for a, b in zip(values[k], values[l]))


def test_blobs_round_trip(tmp_path):
    """What Blobs.put writes, unpacked by its descriptor, is the array's bytes: a smooth RGBA8
    map takes the delta of one texel (and packs smaller for it), noise none; stored once."""
    import gzip

    from bumpkit.web.blobs import Blobs, delta, shuffle, undelta, unpack

    y, x = np.mgrid[0:64, 0:64]
    ramp = np.stack([x * 4, y * 4, (x + y) * 2, np.full_like(x, 255)], axis=-1).astype(np.uint8)  # RGBA8 gradients
    noise = np.random.default_rng(1).integers(0, 256, 5000, dtype=np.uint8)
    floats = np.linspace(0, 1, 300, dtype=np.float32)
    blobs = Blobs(tmp_path)
    for array, width in ((ramp, 1), (noise, 1), (floats, 4), (floats.astype(np.float16), 2)):
        desc = blobs.put(array, width=width)
        packed = (tmp_path / desc["file"]).read_bytes()
        assert desc["packed"] == len(packed) and desc["bytes"] == array.nbytes
        assert unpack(packed, desc) == array.tobytes()
    assert blobs.put(floats.copy(), width=4)["file"] == blobs.put(floats, width=4)["file"] and len(blobs.written) == 4
    ramp_desc, noise_desc = blobs.put(ramp, width=1), blobs.put(noise, width=1)
    assert ramp_desc["delta"] == 4 and "delta" not in noise_desc
    assert ramp_desc["packed"] < len(gzip.compress(ramp.tobytes(), 9, mtime=0))
    assert shuffle(b"abcdef", 2) == b"acebdf" and delta(bytes([5, 7, 2, 1, 0]), 2) == bytes([5, 7, 253, 250, 254])
    rng = np.random.default_rng(2)
    for length, stride in ((0, 1), (1, 4), (7, 4), (4096, 8), (999, 2)):
        data = rng.integers(0, 256, length, dtype=np.uint8).tobytes()
        assert undelta(delta(data, stride), stride) == data
    with pytest.raises(ValueError, match="not whole 4-byte values"):
        blobs.put(b"abc", width=4)


def test_the_page_unpacks_every_blob_to_its_bytes(site, browser):
    """pages/data.js's fetchBytes of each blob of a frame (deltas of every stride, shuffles of
    every width) gives the bytes whose SHA-1 names the file; fetchJSON reads the frame."""
    name = "brick-wall" if "brick-wall" in site.drawn else site.drawn[0]
    frame = read_json(site.folder, f"frames/{name}.json.gz")
    blobs = list({d["file"]: d for d in descriptors(frame)}.values())
    assert {d.get("delta", 0) for d in blobs} >= {0, 1, 4} and {d["width"] for d in blobs} >= {1, 4}
    browser.visit(browser.base + "index.html", settle=0)
    got = browser.evaluate(f"""(async () => {{
        const data = await import('./data.js');
        const frame = await data.fetchJSON('frames/{name}.json.gz');
        const hex = async d => [...new Uint8Array(await crypto.subtle.digest('SHA-1', await data.fetchBytes(d)))]
            .map(b => b.toString(16).padStart(2, '0')).join('');
        return [frame.technique, await Promise.all({json.dumps(blobs)}.map(hex))];
    }})()""")
    assert got == [frame["technique"], [d["file"][len("data/"):-len(".bin")] for d in blobs]]


def test_the_docs_table_has_one_row_per_preset(site):
    """docs/reference/web.md: each drawn preset with a PSNR of 40 dB or more (measured by
    test_every_drawn_preset_matches_bumpkit_render), each other one with the site's reason."""
    import re
    from pathlib import Path

    page = (Path(__file__).parents[2] / "docs/reference/web.md").read_text(encoding="utf-8")
    rows = {m.group(1): (m.group(2), m.group(3)) for m in re.finditer(r"^\| `([a-z0-9-]+)` \| ([a-z0-9-]+) \| (.+) \|$",
                                                                     page, re.M)}
    assert list(rows) == list(PRESETS)
    for name, (technique, value) in rows.items():
        assert technique == PRESETS[name].technique
        if name in site.drawn:
            assert float(value) >= MIN_PSNR, name
        else:
            assert value == f"not drawn: {site.not_drawn[name]}", name


def _move(browser, control: str, value: float) -> float:
    """Move the panel's slider ``control`` to ``value`` as a person would (an input event);
    the value it took (a slider snaps to its step), once the page has drawn it."""
    before = int(browser.evaluate("document.documentElement.dataset.bumpkitFrames"))
    took = browser.evaluate(f"""(() => {{
        const input = document.querySelector('input[name="{control}"]');
        input.value = '{value}';
        input.dispatchEvent(new Event('input'));
        return Number(input.value);
    }})()""")
    deadline = __import__("time").monotonic() + browser.timeout
    while int(browser.evaluate("document.documentElement.dataset.bumpkitFrames")) <= before:
        assert __import__("time").monotonic() < deadline, f"{control}: no new frame"
    return took


def _shown(browser) -> np.ndarray:
    from PIL import Image

    url = browser.evaluate("document.documentElement.dataset.bumpkitFrame")
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGBA"))


def test_the_generated_controls_draw_the_native_frame_of_their_values(browser, renderer):
    """The panel is built from the catalogue (a slider per parameter component, the time);
    moving one redraws the frame bumpkit render draws with that value."""
    picture, data, problems = page_frame(browser, f"preset=normal-map&size={SIZE[0]}x{SIZE[1]}")
    assert picture is not None and not problems
    names = set(browser.evaluate("[...document.querySelectorAll('#controls input[type=range]')].map(i => i.name)"))
    from bumpkit.techniques import get_technique
    from bumpkit.techniques.model import Parameter

    expected = {f"{p.name}.{i}" for p in get_technique("normal-map").all_parameters()
                if isinstance(p, Parameter) and p.uniform and p.texture is None for i in range(p.components)}
    assert names == expected | {"time", "divide"}
    kshi = _move(browser, "kshi.0", 5.0)
    light = [_move(browser, "light_eye.0", -2.0), *PRESETS["normal-map"].params["light_eye"][1:]]
    shown = _shown(browser)
    want = native(renderer, "normal-map", params={"kshi": kshi, "light_eye": light})
    assert psnr(shown, want) >= MIN_PSNR
    assert psnr(native(renderer, "normal-map"), want) < MIN_PSNR - 10  # the controls did change the frame
    phase = _move(browser, "time", 0.3)
    assert psnr(_shown(browser), native(renderer, "normal-map", time=phase,
                                        params={"kshi": kshi, "light_eye": light})) >= MIN_PSNR
    assert browser.problems() == []


def test_the_orbit_view_starts_from_the_native_view(site, browser):
    """pages/matrices.js lookAt of the exported camera is the exported (native) view, to the bit."""
    browser.visit(browser.base + "index.html", settle=0)
    for name in ("ggsample09", "parallax", "brick-wall" if "brick-wall" in site.drawn else "relief"):
        same = browser.evaluate(f"""(async () => {{
            const m = await import('./matrices.js');
            const frame = await (await import('./data.js')).fetchJSON('frames/{name}.json.gz');
            const view = m.lookAt(frame.camera.eye, frame.camera.target, frame.camera.up);
            return view.map((v, i) => v - frame.view[i]);
        }})()""")
        assert same == [0.0] * 16, name


def test_the_split_view_shows_both_value_sets(browser, renderer):
    """Split view: left of the divider the frame of the values the page opened with, right
    of it the panel's (compared on the pixels both native frames cover)."""
    from PIL import Image

    picture, data, problems = page_frame(browser, f"preset=normal-map&size={SIZE[0]}x{SIZE[1]}")
    assert picture is not None and not problems
    browser.evaluate("(() => { const s = document.querySelector('input[name=split]'); s.checked = true;"
                     " s.dispatchEvent(new Event('change')); })()")
    # the split's own frame first (its redraw ends by saying so): else _move may take it for the slider's
    deadline = __import__("time").monotonic() + browser.timeout
    while browser.evaluate("document.documentElement.dataset.bumpkitSplit") != "values":
        assert __import__("time").monotonic() < deadline, "the split view was never drawn"
    kshi = _move(browser, "kshi.0", 3.0)
    url = browser.evaluate("document.getElementById('frame').toDataURL('image/png')")
    shown = np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGBA"))
    before, after = native(renderer, "normal-map"), native(renderer, "normal-map", params={"kshi": kshi})
    half = SIZE[0] // 2
    covered = (before[..., 3] == 255) & (after[..., 3] == 255)
    left, right = np.zeros_like(covered), np.zeros_like(covered)
    left[:, :half], right[:, half:] = covered[:, :half], covered[:, half:]
    assert psnr(shown, before, left) >= MIN_PSNR and psnr(shown, after, right) >= MIN_PSNR
    assert psnr(before, after, right) < MIN_PSNR - 10  # the halves do differ
    assert psnr(_shown(browser), after) >= MIN_PSNR  # the checkable frame is the panel's


def test_a_choice_switches_the_program(browser, renderer):
    """set=choice:option and the panel's select draw the native frame of that option;
    one the site has no program for says why."""
    picture, data, problems = page_frame(browser, f"preset=pom-shadows&set=shadow:off&size={SIZE[0]}x{SIZE[1]}")
    assert picture is not None and not problems, data.get("bumpkitError")
    off = native(renderer, "pom-shadows", params={"shadow": "off"})
    assert psnr(picture, off) >= MIN_PSNR and psnr(native(renderer, "pom-shadows"), off) < MIN_PSNR - 10
    before = int(browser.evaluate("document.documentElement.dataset.bumpkitFrames"))
    browser.evaluate("(() => { const s = document.querySelector('select[name=shadow]'); s.value = 'hard';"
                     " s.dispatchEvent(new Event('change')); })()")
    import time

    deadline = time.monotonic() + browser.timeout
    while int(browser.evaluate("document.documentElement.dataset.bumpkitFrames")) <= before:
        assert time.monotonic() < deadline, "no frame after the choice"
    assert psnr(_shown(browser), native(renderer, "pom-shadows", params={"shadow": "hard"})) >= MIN_PSNR
    assert browser.problems() == []
    for query, words in (("preset=pom-shadows&set=output:hit-uv", "set=output:hit-uv: not in the page: a data output"),
                         ("preset=pom-shadows&set=shadow:off,normal_y:down", "set=shadow:off,normal_y:down: one choice at a time"),
                         ("preset=pom-shadows&set=shadow:wobbly", "set=shadow:wobbly: choose from off, hard, soft")):
        picture, data, problems = page_frame(browser, query)
        assert picture is None and data["bumpkitError"].startswith(words), (query, data)


def test_the_panel_goes_to_every_preset_and_technique_and_says_what_stands_in(site, browser):
    picture, data, problems = page_frame(browser, "preset=displacement-vertex&size=64x48")
    assert picture is not None and not problems
    presets = browser.evaluate("[...document.querySelectorAll('select[name=preset] option')].map(o => o.value)")
    techniques = browser.evaluate("[...document.querySelectorAll('select[name=technique] option')].map(o => o.value)")
    assert presets == site.drawn and techniques == list(site.techniques)
    notes = browser.evaluate("[...document.querySelectorAll('#controls .note')].map(n => n.textContent)")
    assert notes == [f"displacement is not drawn in the browser: {site.techniques_not_drawn['displacement']}"]
