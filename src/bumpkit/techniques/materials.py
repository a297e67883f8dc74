"""Material mapping, alpha mapping and Gouraud vs Phong (docs/lecture/index.md#shading-and-materials, §1-§4)."""

from bumpkit.techniques.chunks import ALBEDO, ALPHA_CUTOUT, GLOSS_MAP, SPECULAR_MAP, Chunk
from bumpkit.techniques.model import Choice, Parameter, Preset, Technique
from bumpkit.i18n import N_

GOURAUD = (Chunk("chunks/gouraud.vert.glsl", "STAGE_VERTEX", ("gloss_map",)), Chunk("chunks/gouraud.frag.glsl", "STAGE_SHADE"))
UV_ANIMATION = Chunk("chunks/uv_animation.frag.glsl", "STAGE_UV")

GLOSS_PARAMETERS = (
    Parameter("gloss_min", 1.0, 1.0, 1024.0, "K_shi where the gloss map is 0"),
    Parameter("gloss_max", 128.0, 1.0, 1024.0, "K_shi where the gloss map is 1"),
    Choice("gloss_mapping", {"log": {}, "linear": {"GLOSS_LINEAR": 1}}, "log",
           "texel to exponent: log spends 8 bits evenly over highlight sizes, linear is mix(min, max, g)"),
)
THRESHOLD = Parameter("alpha_threshold", 0.5, 0.0, 1.0, "cutout threshold: texels with alpha below it are discarded",
                      texture="color")
BASE_COLOR_FACTOR = Parameter("base_color_factor", (1.0, 1.0, 1.0, 1.0), 0.0, 1.0,
                              "a model material's base colour factor (glTF baseColorFactor, MTL Kd and d): times the colour map",
                              components=4)
EMISSIVE_FACTOR = Parameter("emissive_factor", (0.0, 0.0, 0.0), 0.0, 65504.0,
                            "a glTF material's emissiveFactor x emissive strength: times the emission map "
                            "(65504: the largest half float, the old texels' limit)", components=3)
OCCLUSION_STRENGTH = Parameter("occlusion_strength", 1.0, 0.0, 1.0,
                               "a glTF material's occlusion strength: occlusion = 1 + strength (texel - 1)")
COVERAGE_MIPS = Parameter("coverage_mips", 1.0, 0.0, 1.0, "1: scale each mip level's alpha to keep the coverage (no thinning at distance)",
                          texture="color", uniform=False)

TECHNIQUES = (
    Technique(
        name="phong",
        title=N_("Phong shading (per pixel)"),
        section="§4",
        summary="Blinn-Phong evaluated per fragment with the interpolated frame; colour map as K_diff",
        chunks=(ALBEDO,),
        family="materials",
    ),
    Technique(
        name="gouraud",
        title=N_("Gouraud shading (per vertex)"),
        section="§2, §4",
        summary="the vertex stage computes diffuse and specular intensities dc, sc; the fragment stage outputs texture(dmap)*dc + texture(smap)*sc",
        chunks=(ALBEDO, SPECULAR_MAP, *GOURAUD),
        family="materials",
    ),
    Technique(
        name="gouraud-gloss",
        title=N_("Gouraud shading with a gloss map (read per vertex)"),
        section="§2, §4",
        summary="the gloss map sampled at the vertices only: its detail is lost, which is why gloss maps need per-pixel lighting",
        chunks=(ALBEDO, SPECULAR_MAP, *GOURAUD),
        features=("GOURAUD_GLOSS_MAP",),
        parameters=GLOSS_PARAMETERS,
        family="materials",
    ),
    Technique(
        name="specular-map",
        title=N_("Specular colour map"),
        section="§2",
        summary="a texture drives K_spec (grey for most materials, coloured for metals)",
        chunks=(ALBEDO, SPECULAR_MAP),
        family="materials",
    ),
    Technique(
        name="gloss-map",
        title=N_("Gloss (shininess) map"),
        section="§2, §4",
        summary="a texture drives K_shi per pixel through a linear or logarithmic mapping",
        chunks=(ALBEDO, SPECULAR_MAP, GLOSS_MAP),
        parameters=GLOSS_PARAMETERS,
        family="materials",
    ),
    Technique(
        name="decal",
        title=N_("Decal by alpha"),
        section="§3",
        summary="a decal texture over the shaded polygon by its alpha (GL_DECAL meaning; the slide's operand order as an option)",
        chunks=(ALBEDO, Chunk("chunks/decal.frag.glsl", "STAGE_OUTPUT", ("decal_map",))),
        parameters=(Choice("decal_order", {"gl": {}, "slide": {"DECAL_SLIDE_ORDER": 1}}, "gl",
                           "gl: alpha 1 shows the decal (GL_DECAL); slide: the slide's mix(), alpha 1 shows the polygon"),),
        family="materials",
    ),
    Technique(
        name="cutout",
        title=N_("Cutout (alpha test)"),
        section="§3",
        summary="discard where the colour map's alpha is below the threshold: no colour, no depth, what is behind shows",
        chunks=(ALBEDO, ALPHA_CUTOUT),
        parameters=(THRESHOLD, COVERAGE_MIPS),
        family="materials",
    ),
    Technique(
        name="cutout-a2c",
        title=N_("Cutout with alpha-to-coverage (4x MSAA)"),
        section="§3",
        summary="the sharpened alpha drives 4x MSAA coverage: smooth cutout edges; mip levels keep their coverage",
        chunks=(ALBEDO, ALPHA_CUTOUT),
        features=("ALPHA_TO_COVERAGE",),
        samples=4,
        parameters=(THRESHOLD, COVERAGE_MIPS),
        family="materials",
    ),
    Technique(
        name="alpha-blend",
        title=N_("Alpha blending"),
        section="§3",
        summary="straight alpha over what is behind; transparent objects after opaque ones, back to front, no depth writes",
        chunks=(ALBEDO,),
        family="materials",
        blend="alpha",
    ),
    Technique(
        name="dissolve",
        title=N_("Animated alpha threshold (dissolve / burn)"),
        section="§3",
        summary="a noise texture against a threshold that sweeps over the cycle, with a glowing edge",
        chunks=(ALBEDO, Chunk("chunks/dissolve.frag.glsl", "STAGE_ALPHA", ("height_map",))),
        parameters=(
            Parameter("dissolve_bias", -0.1, -1.0, 1.0, "threshold at the start of the cycle"),
            Parameter("dissolve_span", 1.2, 0.0, 4.0, "threshold change over one cycle"),
            Parameter("edge_width", 0.06, 0.0, 0.5, "width of the burning rim in noise units"),
            Parameter("edge_color", (1.0, 0.45, 0.05, 1.0), 0.0, 1.0, "colour of the rim (alpha = strength)", components=4),
        ),
        family="materials",
    ),
    Technique(
        name="flipbook",
        title=N_("Flip-book animation with alpha (flames, explosions)"),
        section="§3",
        summary="a sheet of rows x columns frames played at a frame rate, cut out by alpha and blended",
        chunks=(UV_ANIMATION, ALBEDO),
        features=("UV_FLIPBOOK",),
        parameters=(
            Parameter("flipbook_rows", 4.0, 1.0, 64.0, "rows of frames in the sheet"),
            Parameter("flipbook_columns", 4.0, 1.0, 64.0, "columns of frames in the sheet"),
            Parameter("flipbook_fps", 12.0, 0.1, 120.0, "frames per second"),
        ),
        family="materials",
        blend="alpha",
    ),
    Technique(
        name="uv-scroll",
        title=N_("UV scrolling"),
        section="§3",
        summary="texture coordinates move with time: flowing water, clouds, conveyor belts",
        chunks=(UV_ANIMATION, ALBEDO),
        features=("UV_SCROLL",),
        parameters=(Parameter("uv_velocity", (0.1, 0.0), -10.0, 10.0, "texture-coordinate units per second", components=2),),
        family="materials",
    ),
)

PRESETS = (
    Preset("phong", "phong", N_("per-pixel Blinn-Phong on the planet's colour map")),
    Preset("specular-map", "specular-map", N_("the planet with a specular map: shiny seas, matt land (§2)"), material="planet-specular",
           compare_with="phong", phase=0.175),
    Preset("gloss-map", "gloss-map", N_("glazed and matt tiles on the sphere: the gloss map makes the highlight sharp on one, broad on the other (§2)"),
           material="gloss-tiles", compare_with="specular-map-tiles", phase=0.02),
    Preset("specular-map-tiles", "specular-map", N_("the gloss-map scene with one K_shi everywhere"), material="gloss-tiles", phase=0.02),
    Preset("gouraud-vs-phong", "phong", N_("a low-resolution sphere: the highlight inside large triangles needs per-pixel shading (§4)"),
           material="white", mesh="sphere-low", compare_with="gouraud-low"),
    Preset("gouraud-low", "gouraud", N_("Gouraud shading on the low-resolution sphere"), material="white", mesh="sphere-low"),
    Preset("decal", "decal", N_("an emblem with alpha over the planet (§3)"), material="planet-decal", compare_with="ggsample09", phase=0.0),
    Preset("cutout", "cutout", N_("a lattice cut out by alpha in front of a backdrop: what is behind shows through (§3)"),
           material="lattice", mesh="plane-backdrop", compare_with="lattice-opaque"),
    Preset("lattice-opaque", "phong", N_("the lattice without the alpha test"), material="lattice", mesh="plane-backdrop"),
    Preset("cutout-a2c", "cutout-a2c", N_("the lattice cut out with alpha-to-coverage (4x MSAA): smooth edges"), material="lattice",
           mesh="plane-backdrop", compare_with="cutout"),
    Preset("alpha-blend", "alpha-blend", N_("a half-transparent glass planet in front of a backdrop (§3)"), material="planet-glass",
           mesh="sphere-backdrop"),
    Preset("alpha-animation", "dissolve", N_("the planet burning away over one cycle: an animated alpha threshold (§3)"),
           material="planet-noise", mesh="sphere-backdrop", phase=0.4),
    Preset("flames", "flipbook", N_("a flip-book flame sheet on a quad, blended (§3)"), material="flames", mesh="plane-backdrop", phase=0.1),
)
