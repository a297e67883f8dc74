"""The classic bump-mapping family (docs/lecture/05-bump-mapping.md): each method is the method named."""

from bumpkit.techniques.chunks import ALBEDO, NORMAL_MAP, Chunk
from bumpkit.techniques.model import Choice, Parameter, Pass, Preset, Technique
from bumpkit.techniques.outputs import EXPLAIN, EXPLAIN_CHUNK, output_choice
from bumpkit.validation import DEFAULT_NZ
from bumpkit.i18n import N_

Y_CONVENTION = Choice("normal_y", {"up": {}, "down": {"NORMAL_MAP_FLIP_Y": 1}}, "up",
                      "up: green points up the image (OpenGL, glTF, Blender, and every map bumpkit makes); down: DirectX")
TEXTURE_SCALE_LIMIT = 10.0
"""The largest ``|scale|`` of a normal texture bumpkit draws (``normal_scale``,
``clearcoat_normal_scale``): glTF allows any number, negative turning the relief inside
out; Blender's Normal Map strength, which its exporter writes there, goes to 10. A file's
scale beyond it is drawn at the end of the range, with a note (bumpkit.scenes.file_values).
Here, not beside the loader, so that a command's parser reads it without numpy."""
NORMAL_SCALE = Parameter("normal_scale", 1.0, -TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT,
                         "scales the normal map's x and y before renormalising (strength; negative: the relief inside out)")
OUTPUT = output_choice(EXPLAIN)

TECHNIQUES = (
    Technique(
        name="height-bump",
        title=N_("Bump mapping from the height field"),
        section="§5.1",
        summary="the slope from neighbouring height texels at run time, no normal map",
        chunks=(ALBEDO, Chunk("chunks/height_bump.frag.glsl", "STAGE_NORMAL", ("height_map",)), EXPLAIN_CHUNK),
        parameters=(
            Parameter("bump_nz", DEFAULT_NZ, 0.1, 1000.0, "z share against height differences in 0..255 units (ggsample09's nz)"),
            Choice("height_y", {"up": {}, "down": {"HEIGHT_BUMP_Y_DOWN": 1}}, "up", "sign of the vertical slope: up (correct for the frame) or ggsample09's"),
            Parameter("height_blur", 0.0, 0.0, 16.0, "Gaussian pre-blur of the height map at load time, sigma in texels", texture="height_map", uniform=False),
            OUTPUT,
        ),
        family="classic-bump",
        height_levels="base",  # textureLod(height_map, ..., 0.0) only
    ),
    Technique(
        name="emboss",
        title=N_("Emboss bump mapping (multi-pass)"),
        section="§5.2",
        summary="height minus height shifted towards the light, plus the untextured shaded surface; diffuse only",
        chunks=(Chunk("chunks/emboss.frag.glsl", "STAGE_SHADE", ("height_map",)),),  # the untextured surface (§5.2)
        parameters=(Parameter("emboss_scale", 4.0, 0.0, 64.0, "scales the height difference"),),
        passes=(Pass({"EMBOSS_PASS": 1}), Pass({"EMBOSS_PASS": 2}, blend="subtract"), Pass({"EMBOSS_PASS": 3}, blend="add")),
        family="classic-bump",
        height_levels="base",  # textureLod(height_map, ..., 0.0) only
    ),
    Technique(
        name="blinn",
        title=N_("Blinn's method"),
        section="§5.4",
        summary="N' = N + b_u u + b_v v from a two-channel offset map, renormalised",
        chunks=(ALBEDO, Chunk("chunks/blinn.frag.glsl", "STAGE_NORMAL", ("offset_map",)), EXPLAIN_CHUNK),
        parameters=(Parameter("blinn_scale", 1.0, 0.0, 16.0, "scales the offsets (b_u, b_v)"), OUTPUT),
        family="classic-bump",
    ),
    Technique(
        name="normal-map",
        title=N_("Normal mapping"),
        section="§5.5, §5.7",
        summary="the tangent-space normal from an 8-bit (x 2 - 1) or signed float texture; L and H moved to tangent space per vertex",
        chunks=(ALBEDO, NORMAL_MAP, EXPLAIN_CHUNK),
        parameters=(NORMAL_SCALE, Y_CONVENTION, OUTPUT),
        family="classic-bump",
    ),
    Technique(
        name="dot3",
        title=N_("Dot3 bump mapping with a normalisation cube map"),
        section="§5.6",
        summary="interpolated unnormalised L normalised by a cube-map lookup, N from the normal map, one dot product (diffuse)",
        chunks=(ALBEDO, Chunk("chunks/dot3.frag.glsl", "STAGE_SHADE", ("color", "normal", "normalize_cube"), decodes_normals=True), EXPLAIN_CHUNK),
        parameters=(
            Parameter("cube_size", 32.0, 1.0, 2048.0, "edge of the normalisation cube map in texels (a power of two)", texture="normalize_cube", uniform=False,
                      power_of_two=True),
            Choice("dot3_light", {"cube": {}, "alu": {"DOT3_ALU": 1}}, "cube", "cube: the cube-map lookup; alu: normalize(), for comparison"),
            NORMAL_SCALE, Y_CONVENTION, OUTPUT,
        ),
        family="classic-bump",
        lambert_only=True,  # pbr_lambert(pbr_diffuse_color(s), ...): no specular lobe
    ),
)

PLANE_NORMAL = (0.0, 0.479, 0.878)
"""The eye-space normal of the tilted "plane" stage: a light from there is head-on."""

PRESETS = (
    Preset("bump-none-vs-normal", "normal-map", N_("the planet without and with its normal map (§5.5)"),
           compare_with="phong"),
    Preset("height-bump", "height-bump", N_("bumps from height differences at run time, pre-blurred (§5.1)"), params={"height_blur": 1.0},
           compare_with="phong"),
    Preset("emboss", "emboss", N_("emboss bump mapping of the bricks under a grazing light (§5.2)"), material="bricks", mesh="plane",
           params={"light_eye": (6.0, 2.0, 1.5)}),
    Preset("emboss-limits", "emboss", N_("emboss with the light head-on: no shift, no relief (§5.2)"), material="bricks", mesh="plane",
           params={"light_eye": PLANE_NORMAL}, compare_with="emboss"),
    Preset("blinn", "blinn", N_("Blinn's perturbed normals from an offset map (§5.4)"), material="bricks", mesh="plane",
           params={"light_eye": (3.0, 3.0, 2.0)}),
    Preset("normal-map", "normal-map", N_("an 8-bit normal map on the bricks (§5.5)"), material="bricks", mesh="plane",
           params={"light_eye": (3.0, 3.0, 2.0)}),
    Preset("normal-map-float", "normal-map", N_("the same with a signed RGBA32F normal map: no x 2 - 1 (§5.7)"), material="bricks",
           mesh="plane", params={"light_eye": (3.0, 3.0, 2.0)}, compare_with="normal-map", normal_format="rgba32f"),
    Preset("dot3", "dot3", N_("Dot3 with a coarse 4x4 normalisation cube map, whose lookup error shows, against the ALU path (§5.6)"), material="bricks", mesh="plane",
           params={"cube_size": 4.0, "light_eye": (3.0, 3.0, 2.0)}),
    Preset("sphere-tangent-poles", "normal-map", N_("the lecture's sphere tangent at the north pole: undefined there (§5.3)"),
           mesh="sphere-pole"),
)
