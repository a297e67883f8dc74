"""The viewer's frame on a headless EGL context: the Renderer's pixels placed exactly, the
split view, the panel drawn by ImGui, scripted clicks on the real widgets, screenshots."""

import numpy as np
import pytest

from bumpkit.viewer.canvas import BACKGROUND, DIVIDER_COLOR
from bumpkit.viewer.layout import PANEL_WIDTH
from bumpkit.viewer.script import parse_script

PHASE = 0.125


@pytest.fixture
def app_for(make_app, scene):
    def make(**options):
        return make_app(**{"scene": scene, "view_size": (160, 120), "playing": False, "phase": PHASE,
                           "left": ("ggsample09-bump", {}), "right": ("ggsample09", {}), **options})

    return make


def run_frames(app, count=2):
    for _ in range(count):
        app.frame(app.options.window_size(), 1 / 60)


def test_view_is_the_renderers_frame_and_the_panel_is_drawn(app_for, renderer, scene):
    from imgui_bundle import imgui

    app = app_for()
    run_frames(app)
    assert app.layout.view_pixels == (PANEL_WIDTH, 0, 160, 120)
    view = app.canvas.read(app.layout.view_pixels)
    np.testing.assert_array_equal(view, renderer.render(scene, "ggsample09-bump", PHASE))  # texel for texel

    window = app.canvas.read()
    assert window.shape == (120, PANEL_WIDTH + 160, 4)
    panel = window[:, :PANEL_WIDTH, :3].astype(int)
    bg = imgui.get_style().color_(imgui.Col_.window_bg)
    # ImGui blends its window background over the canvas background
    expected = [round(255 * (c * bg.w + b * (1 - bg.w))) for c, b in zip((bg.x, bg.y, bg.z), BACKGROUND)]
    near_bg = np.all(np.abs(panel - expected) <= 2, axis=-1).mean()
    assert near_bg > 0.3, f"{near_bg:.0%} of the panel is its background colour {expected}"
    text = (panel.min(axis=-1) > 170).mean()       # light text and widget labels
    assert 0.005 < text < 0.3


def test_split_view_takes_each_half_from_its_technique(app_for, renderer, scene):
    app = app_for(split=True)
    app.state.set_divider(0.5)
    run_frames(app)
    view = app.canvas.read(app.layout.view_pixels)
    with_bump = renderer.render(scene, "ggsample09-bump", PHASE)
    without = renderer.render(scene, "ggsample09", PHASE)
    d = 80  # divider at 0.5 of 160 pixels: the line covers columns 79 and 80
    np.testing.assert_array_equal(view[:, :d - 1], with_bump[:, :d - 1])
    np.testing.assert_array_equal(view[:, d + 1:], without[:, d + 1:])
    line = np.round(np.asarray(DIVIDER_COLOR) * 255).astype(np.uint8)
    assert (view[:, d - 1:d + 1] == line).all()
    # the two techniques differ on the sphere (bump mapping moves the shading)
    sphere = without[..., 3] > 0
    assert sphere.mean() > 0.2
    assert np.abs(with_bump[sphere].astype(int) - without[sphere].astype(int))[:, :3].mean() > 2.0


def test_script_clicks_the_real_widgets_and_keys(app_for, tmp_path):
    script = tmp_path / "clicks.txt"
    script.write_text("frames 2\nclick split\nclick technique:left:phong\nclick tab:right\n"
                      "click technique:right:normal-map\ndrag param:right:normal_scale 0.0\nkey v\nkey escape\n", encoding="utf-8")
    app = app_for(script=parse_script(script), view_size=(160, 480))
    for _ in range(60):
        run_frames(app, 1)
        if app.state.quit_requested:
            break
    assert app.state.quit_requested                      # Esc
    assert app.state.left.technique == "phong"
    assert app.state.split is False                      # on by the checkbox, off by V
    assert app.state.right.technique == "normal-map"
    assert app.state.right.value("normal_scale") == -10.0  # the slider pressed at its left end


def test_texture_parameter_applies_when_the_slider_is_let_go(app_for, tmp_path):
    # height_blur pre-blurs the height map when its texture is built: one rebuild per release
    script = tmp_path / "blur.txt"
    script.write_text("frames 2\ndrag param:left:height_blur 0.5\nquit\n", encoding="utf-8")
    app = app_for(left=("height-bump", {}), script=parse_script(script), view_size=(160, 480))
    spec = app.state.left.spec.parameter("height_blur")
    assert spec.texture is not None
    held = []
    for _ in range(30):
        run_frames(app, 1)
        if len(app.runner.inputs) == 2:         # the press was given, the release not yet
            held.append(app.state.left.value("height_blur"))
        if app.state.quit_requested:
            break
    assert held == [spec.default]              # not applied while the button is down
    assert 0.3 * spec.maximum < app.state.left.value("height_blur") < 0.7 * spec.maximum


def test_screenshots_take_free_names_and_never_overwrite_inputs(app_for, tmp_path):
    from bumpkit.io import read_image

    shots = tmp_path / "shots"
    protected = tmp_path / "height.png"
    protected.write_bytes(b"not really a PNG")
    app = app_for(screenshot_dir=shots, protect=(protected,))
    app.state.request_screenshot("view")
    app.state.request_screenshot("window")
    run_frames(app, 1)
    assert [p.name for p in app.state.saved] == ["bumpkit-view-0001.png", "bumpkit-view-0002.png"]
    view = read_image(shots / "bumpkit-view-0001.png", channels=4)
    np.testing.assert_array_equal(np.round(view * 255).astype(np.uint8), app.canvas.read(app.layout.view_pixels))
    window = read_image(shots / "bumpkit-view-0002.png", channels=4)
    assert window.shape == (120, PANEL_WIDTH + 160, 4) and (window[..., 3] == 1.0).all()
    app.state.request_screenshot("view", protected)
    run_frames(app, 1)
    assert app.state.message.error and "height.png" in app.state.message.text
    assert protected.read_bytes() == b"not really a PNG"


def test_a_half_whose_draw_fails_shows_the_background_and_says_why(app_for, monkeypatch):
    from bumpkit.errors import ShaderCompileError

    app = app_for(split=True)
    real_render = app.renderer.draw_technique

    def render(scene, binding, phase, params=None):  # the viewer draws a half's Binding
        if binding.technique.name == "ggsample09":
            err = ShaderCompileError("chunks/x.frag.glsl:3: error: syntax error")
            err.lines = [str(err)]
            raise err
        return real_render(scene, binding, phase, params)

    monkeypatch.setattr(app.renderer, "draw_technique", render)
    run_frames(app)
    view = app.canvas.read(app.layout.view_pixels)
    background = np.round(np.asarray(BACKGROUND) * 255).astype(np.uint8)
    assert (view[:, 100:] == background).all()
    assert app.draw_failure("right").lines == ["chunks/x.frag.glsl:3: error: syntax error"]
    assert app.draw_failure("left") is None


def test_demo_viewer_is_split_without_and_with(app_for, renderer, tmp_path):
    from bumpkit.cli import build_parser
    from bumpkit.commands.demo import demo_viewer_options

    args = build_parser().parse_args(["demo", "--size", "160x120", "--output-dir", str(tmp_path)])
    options = demo_viewer_options(args)
    assert options.split and options.left[0] == "ggsample09" and options.right[0] == "ggsample09-bump"
    assert options.view_size == (160, 120) and options.screenshot_dir == tmp_path and options.playing
    app = app_for(**{**vars(options), "playing": False, "phase": PHASE})
    run_frames(app)
    view = app.canvas.read(app.layout.view_pixels)
    np.testing.assert_array_equal(view[:, :79], renderer.render(options.scene, "ggsample09", PHASE)[:, :79])
    np.testing.assert_array_equal(view[:, 81:], renderer.render(options.scene, "ggsample09-bump", PHASE)[:, 81:])


def test_mouse_on_the_view_orbits_zooms_and_drags_the_divider(app_for, tmp_path):
    from bumpkit.viewer.orbit import ORBIT_RADIANS_PER_PIXEL

    script = tmp_path / "idle.txt"
    script.write_text("frames 1000\n", encoding="utf-8")
    app = app_for(split=True, script=parse_script(script))
    run_frames(app, 2)
    vx, vy, vw, vh = app.layout.view

    def at(x, y, down=False, wheel=0.0):
        def event(io):
            io.add_mouse_pos_event(x, y)
            io.add_mouse_button_event(0, down)
            if wheel:
                io.add_mouse_wheel_event(0.0, wheel)
        return event

    def play(*events):
        app.runner.inputs.extend(events)
        run_frames(app, len(events))

    # a left drag of 50 window units to the right, away from the divider: orbit
    x0, y0 = vx + 0.2 * vw, vy + 0.5 * vh
    play(at(x0, y0), at(x0, y0, True), at(x0 + 50, y0, True), at(x0 + 50, y0))
    assert app.state.orbit.yaw == pytest.approx(-50 * ORBIT_RADIANS_PER_PIXEL)
    # the wheel: one notch closer
    play(at(x0, y0, wheel=1.0), at(x0, y0))
    assert app.state.orbit.distance == pytest.approx(5.0 * 0.9)
    # pressed on the divider line, dragged to a quarter of the view
    xd = vx + 0.5 * vw
    play(at(xd, y0), at(xd, y0, True), at(vx + 0.25 * vw, y0, True), at(vx + 0.25 * vw, y0))
    assert app.state.divider == pytest.approx(0.25)
    assert app.state.orbit.yaw == pytest.approx(-50 * ORBIT_RADIANS_PER_PIXEL)   # that drag did not orbit
    # a drag that starts on the panel is the panel's
    play(at(10, 200), at(10, 200, True), at(300, 200, True), at(300, 200))
    assert app.state.orbit.yaw == pytest.approx(-50 * ORBIT_RADIANS_PER_PIXEL)


def test_named_screenshots_are_the_picture_their_name_says(app_for, tmp_path):
    from PIL import Image

    app = app_for()
    run_frames(app, 1)
    view = app.canvas.read(app.layout.view_pixels)
    for name in ("v.webp", "v.tiff", "v.jpg"):
        app.state.request_screenshot("view", tmp_path / name)
    run_frames(app, 1)
    assert [p.name for p in app.state.saved] == ["v.webp", "v.tiff", "v.jpg"]
    for name, kind in (("v.webp", "WEBP"), ("v.tiff", "TIFF")):
        with Image.open(tmp_path / name) as image:
            assert image.format == kind
            np.testing.assert_array_equal(np.asarray(image), view)  # lossless, alpha kept
    with Image.open(tmp_path / "v.jpg") as image:
        assert image.format == "JPEG" and image.mode == "RGB"
        jpeg = np.asarray(image).astype(float)
    a = view[..., 3:] / 255.0
    clear = np.asarray(app.state.base_scene.clear_color[:3]) * 255.0
    assert np.abs(jpeg - (view[..., :3] * a + clear * (1.0 - a))).mean() < 2.0
    assert "JPEG has no alpha" in app.state.message.text and not app.state.message.error


def test_switching_maps_frees_the_textures_of_the_set_shown_before(app_for, scene):
    """Browsing map sets keeps only the one shown (the renderer forgets the one before)."""
    app = app_for()
    run_frames(app, 1)
    held = lambda: {key[0] for key in app.renderer.resources.textures.keys()}  # noqa: E731
    assert held() == {id(scene.maps)}
    before = app.renderer.usage()["texture_bytes"]
    assert before > 0
    app.state.use_material("bricks")
    run_frames(app, 1)
    assert held() == {id(app.state.maps)} and app.state.maps is not scene.maps
    bricks = app.renderer.textures_for(app.state.maps, nz=scene.nz, normal_format=scene.normal_format)
    assert app.renderer.usage()["texture_bytes"] == bricks.nbytes
