"""Beyond bump mapping (docs/lecture/index.md#beyond-bump-mapping, §6-§9): parallax mapping in both forms, steep
parallax, parallax occlusion mapping with soft self-shadows and a level-of-detail fade,
relief mapping with binary refinement, shadows and depth write, and displacement by
tessellation or on a dense mesh.

One height model for all of them (``shaders/chunks/height_field.glsl``, and the numpy
ground truth in :mod:`bumpkit.analysis`): the surface point of texture coordinate uv lies
``e = height_scale * h(uv) + height_bias`` texture units above the polygon. The default
bias ``-height_scale`` puts ``h = 1`` flush with the polygon and carves ``1 - h`` into it.
Displacement moves real vertices, so its scale is in object-space units instead.
"""

from bumpkit.techniques.chunks import ALBEDO, HEIGHT_SHADOW as SHADOW, NORMAL_MAP as NORMAL, Chunk
from bumpkit.techniques.classic_bump import Y_CONVENTION
from bumpkit.techniques.model import Choice, Parameter, Preset, Technique
from bumpkit.techniques.outputs import EXPLAIN, EXPLAIN_CHUNK, HIT_UV, HIT_UV_CHUNK, output_choice
from bumpkit.i18n import N_

POM = Chunk("chunks/parallax_occlusion.frag.glsl", "STAGE_PARALLAX", ("height_map",))

HEIGHT_SCALE = Parameter("height_scale", 0.05, 0.0, 1.0, "depth of the relief in texture units (1 = the texture's width on the surface)")
HEIGHT_BIAS = Parameter("height_bias", -0.05, -1.0, 1.0,
                        "elevation of h = 0 in texture units: -height_scale carves into the polygon, -height_scale/2 centres")
OUTPUT = output_choice(HIT_UV, EXPLAIN)
LOOKUP = Choice("march_lookup", {"lod": {"MARCH_TEXTURE_LOD": 1}, "grad": {}}, "lod",
                "height lookups in the march: lod = textureLod at the level the gradients give (fastest on llvmpipe), "
                "grad = textureGrad with the gradients taken before the loop; the same trilinear result",
                same_picture="both sample the same mip level with the same trilinear weights; only the speed differs")
SHADOWS = {"off": {}, "hard": {"HEIGHT_SHADOW_HARD": 1}, "soft": {"HEIGHT_SHADOW_SOFT": 1}}
SHADOW_PARAMETERS = (
    Parameter("shadow_steps", 16.0, 1.0, 256.0, "samples along the ray towards the light"),
    Parameter("shadow_softness", 0.05, 0.001, 0.5, "soft shadows: the light's angular radius in radians (penumbra width)"),
)
TANGENT_FRAME = Choice(
    "tangent_frame", {"vertex": {"TANGENT_SPACE_SHADING": 1}, "pixel": {}}, "vertex",
    "on a mesh with its own tangents: vertex = march and shade in the tangent space the vertex stage sets up "
    "(light and eye vectors interpolated, as the lecture and LearnOpenGL do; cheaper), pixel = rebuild the frame "
    "per pixel and shade in eye space (MikkTSpace's normals exactly on curved meshes)",
    same_picture="on a flat face the interpolated vectors are the per-pixel frame's (the eye vector arrives "
                 "unnormalised, h is formed per pixel); they differ only on curved meshes with their own tangents")
DEPTH_WRITE = Choice("depth_write", {"off": {}, "on": {"RELIEF_DEPTH_WRITE": 1}}, "off",
                     "on: write the hit's depth (pixel depth offset) so relief meets other geometry where the displaced surface would")
LAYERS = (
    Parameter("pom_min_layers", 8.0, 1.0, 256.0, "layers when the surface is seen head-on"),
    Parameter("pom_max_layers", 32.0, 1.0, 256.0, "layers at grazing angles"),
)
LOD_FADE = (
    Parameter("lod_fade_start", 4.0, 0.0, 16.0, "height-map mip level where the fade to plain normal mapping begins"),
    Parameter("lod_fade_range", 1.0, 0.001, 16.0, "mip levels over which it fades out completely"),
)
DISPLACEMENT = (
    Parameter("displacement_scale", 0.1, 0.0, 10.0, "how far h = 1 moves a vertex along its normal, object-space units"),
    Parameter("displacement_bias", 0.0, -10.0, 10.0, "displacement of h = 0, object-space units"),
)
TESSELLATION = (
    Parameter("tess_edge_pixels", 8.0, 0.25, 256.0, "target length of a tessellated edge on screen, pixels"),
    Parameter("tess_max_level", 64.0, 1.0, 64.0, "most pieces an edge is split into"),
)

TECHNIQUES = (
    Technique(
        name="parallax",
        title=N_("Parallax mapping"),
        section="§6",
        summary="one height lookup, the sample point moved by e v.xy / v.z (or e v.xy, offset-limited) with height scale and bias",
        chunks=(Chunk("chunks/parallax.frag.glsl", "STAGE_PARALLAX", ("height_map",)), ALBEDO, NORMAL, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        parameters=(
            HEIGHT_SCALE, HEIGHT_BIAS,
            Choice("parallax_form", {"vz": {}, "limited": {"PARALLAX_OFFSET_LIMITED": 1}}, "vz",
                   "vz: offset = e v.xy / v.z; limited: offset = e v.xy, which cannot run away at grazing angles"),
            TANGENT_FRAME, Y_CONVENTION, OUTPUT,
        ),
        family="parallax",
    ),
    Technique(
        name="steep-parallax",
        title=N_("Steep parallax mapping"),
        section="§8",
        summary="a linear search in layers down the view ray; the first layer below the surface is the hit",
        chunks=(POM, ALBEDO, NORMAL, SHADOW, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        features=("LOD_FADE",),
        parameters=(HEIGHT_SCALE, HEIGHT_BIAS, *LAYERS, *LOD_FADE, LOOKUP,
                    Choice("shadow", SHADOWS, "off", "self-shadowing by marching towards the light"), *SHADOW_PARAMETERS,
                    TANGENT_FRAME, Y_CONVENTION, OUTPUT),
        family="parallax",
    ),
    Technique(
        name="pom",
        title=N_("Parallax occlusion mapping"),
        section="§8",
        summary="layers adapted to the view angle, the last two samples interpolated, soft self-shadows, LOD fade to normal mapping",
        chunks=(POM, ALBEDO, NORMAL, SHADOW, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        features=("LOD_FADE", "POM_INTERPOLATE"),
        parameters=(HEIGHT_SCALE, HEIGHT_BIAS, *LAYERS,
                    Choice("pom_refine", {"off": {}, "on": {"POM_REFINE": 1}}, "off",
                           "on: one regula-falsi step after the two-sample interpolation, one lookup (about one layer) "
                           "for 0.5 to 2 dB closer to the ground truth"),
                    *LOD_FADE, LOOKUP,
                    Choice("shadow", SHADOWS, "soft", "self-shadowing by marching towards the light"), *SHADOW_PARAMETERS,
                    DEPTH_WRITE, TANGENT_FRAME, Y_CONVENTION, OUTPUT),
        family="parallax",
    ),
    Technique(
        name="relief",
        title=N_("Relief mapping"),
        section="§7",
        summary="linear search then binary refinement of the ray-height-field intersection, self-shadowing, optional depth write",
        chunks=(Chunk("chunks/relief.frag.glsl", "STAGE_PARALLAX", ("height_map",)), ALBEDO, NORMAL, SHADOW, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        parameters=(
            HEIGHT_SCALE, HEIGHT_BIAS,
            Parameter("relief_linear_steps", 32.0, 1.0, 256.0, "equal steps of the linear search"),
            Parameter("relief_binary_steps", 6.0, 0.0, 32.0, "halvings of the last step (each halves the error)"),
            LOOKUP, Choice("shadow", SHADOWS, "hard", "self-shadowing by marching towards the light"), *SHADOW_PARAMETERS,
            DEPTH_WRITE, TANGENT_FRAME, Y_CONVENTION, OUTPUT,
        ),
        family="parallax",
    ),
    Technique(
        name="pom-learnopengl",
        title=N_("Baseline: POM as the LearnOpenGL tutorial writes it"),
        section="§8",
        summary="the benchmark's baseline, the tutorial's algorithm step for step: 8-32 layers by |v.z|, depth 1 - h, "
                "texture() inside the loop, last two layers interpolated, uv outside [0, 1] discarded, Blinn-Phong in "
                "tangent space, no shadows",
        chunks=(Chunk("chunks/pom_learnopengl_baseline.frag.glsl", "STAGE_PARALLAX", ("height_map",)), ALBEDO, NORMAL, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        features=("TANGENT_SPACE_SHADING",),
        parameters=(HEIGHT_SCALE, *LAYERS, Y_CONVENTION, OUTPUT),
        family="parallax",
    ),
    Technique(
        name="displacement",
        title=N_("Displacement mapping by tessellation"),
        section="§9",
        summary="triangles split to about tess_edge_pixels on screen (equal levels on shared edges), vertices moved by the height map, shaded from the normal map",
        chunks=(ALBEDO, NORMAL, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        vertex="programs/displacement.vert.glsl",
        tess_control="programs/displacement.tesc.glsl",
        tess_evaluation="programs/displacement.tese.glsl",
        parameters=(*DISPLACEMENT, *TESSELLATION, Y_CONVENTION, OUTPUT),
        family="parallax",
        height_levels="base",  # textureLod(height_map, ..., 0.0) only
    ),
    Technique(
        name="displacement-vertex",
        title=N_("Displacement mapping in the vertex stage (dense mesh)"),
        section="§9",
        summary="the fallback without tessellation: each vertex of a densely subdivided mesh moved by the height map",
        chunks=(Chunk("chunks/displacement_vertex.vert.glsl", "STAGE_POSITION", ("height_map",)), ALBEDO, NORMAL, HIT_UV_CHUNK, EXPLAIN_CHUNK),
        parameters=(*DISPLACEMENT, Y_CONVENTION, OUTPUT),
        family="parallax",
        height_levels="base",  # textureLod(height_map, ..., 0.0) only
    ),
)

_GRAZING_LIGHT = (-3.0, 2.0, 1.0)  # eye space: about 35 degrees over the grazing plane, from the left
_LOW_LIGHT = (-1.0, 0.25, 0.1)      # about 13 degrees over it: long shadows
_LIMITS = {"height_scale": 0.16, "height_bias": -0.16}
_BRICKS = {"height_scale": 0.05, "height_bias": -0.05, "light_eye": _GRAZING_LIGHT}

PRESETS = (
    Preset("parallax", "parallax", N_("bricks at a grazing view: parallax mapping against plain bump mapping (§6)"),
           material="bricks", mesh="plane-grazing", params=_BRICKS, compare_with="parallax-bump", phase=0.0),
    Preset("parallax-bump", "normal-map", N_("the same grazing view with normal mapping only: the bricks look flat (§5.5)"),
           material="bricks", mesh="plane-grazing", params={"light_eye": _GRAZING_LIGHT}, phase=0.0),
    Preset("parallax-limits", "parallax", N_("exaggerated height: parallax mapping's errors at steep edges and no occlusion (§6)"),
           material="bricks", mesh="plane-grazing", params={**_BRICKS, **_LIMITS}, compare_with="parallax-limits-relief",
           phase=0.0),
    Preset("parallax-limits-relief", "relief", N_("the same exaggerated height relief-mapped: bricks hide the mortar behind them (§7)"),
           material="bricks", mesh="plane-grazing", params={**_BRICKS, **_LIMITS, "shadow": "off"}, phase=0.0),
    Preset("parallax-forms", "parallax", N_("parallax with the v.z division: offsets run away towards the horizon (§6)"),
           material="bricks", mesh="plane-grazing", params={**_BRICKS, "height_scale": 0.08, "height_bias": -0.04},
           compare_with="parallax-limited", phase=0.0),
    Preset("parallax-limited", "parallax", N_("the offset-limited form, e v.xy: bounded offsets, flatter at grazing angles (§6)"),
           material="bricks", mesh="plane-grazing",
           params={**_BRICKS, "height_scale": 0.08, "height_bias": -0.04, "parallax_form": "limited"}, phase=0.0),
    Preset("relief", "relief", N_("relief mapping with self-shadows against parallax mapping at the same view (§7)"),
           material="bricks", mesh="plane-grazing", params=_BRICKS, compare_with="parallax", phase=0.0),
    Preset("steep-parallax", "steep-parallax", N_("steep parallax mapping: the layers show as steps at grazing angles (§8)"),
           material="bricks", mesh="plane-grazing", params={**_BRICKS, "pom_max_layers": 12.0}, compare_with="pom-no-shadows",
           phase=0.0),
    Preset("pom-shadows", "pom", N_("parallax occlusion mapping with soft self-shadows under a low light (§8, the Toy Shop)"),
           material="bricks", mesh="plane-grazing", params={**_BRICKS, "shadow": "soft", "light_eye": _LOW_LIGHT}, compare_with="pom-no-shadows", phase=0.0),
    Preset("pom-no-shadows", "pom", N_("parallax occlusion mapping without self-shadows"), material="bricks", mesh="plane-grazing",
           params={**_BRICKS, "shadow": "off", "light_eye": _LOW_LIGHT}, phase=0.0),
    Preset("relief-depth", "relief", N_("relief-mapped plane crossed by a polygon: with depth write they meet at the relief (§7)"),
           material="bricks", mesh="relief-crossing",
           params={**_BRICKS, "height_scale": 0.1, "height_bias": -0.1, "depth_write": "on", "light_eye": (2.0, 3.0, 4.0)},
           compare_with="relief-depth-off", phase=0.0),
    Preset("relief-depth-off", "relief", N_("the same without depth write: the polygon cuts the relief at the flat plane"),
           material="bricks", mesh="relief-crossing",
           params={**_BRICKS, "height_scale": 0.1, "height_bias": -0.1, "light_eye": (2.0, 3.0, 4.0)}, phase=0.0),
    Preset("bump-vs-displacement", "displacement", N_("the planet displaced by tessellation: mountains on the silhouette (§9)"),
           params={"displacement_scale": 0.12}, compare_with="bump-vs-displacement-bump"),
    Preset("bump-vs-displacement-bump", "normal-map", N_("the planet normal-mapped: a perfectly round silhouette (§5.5)"), params={}),
    Preset("displacement-vertex", "displacement-vertex", N_("the planet displaced in the vertex stage of a dense 256 x 128 sphere (§9)"),
           mesh="sphere-dense", params={"displacement_scale": 0.12}, compare_with="bump-vs-displacement"),
    Preset("brick-wall", "pom", N_("a brick wall over a cobblestone street, both parallax-occlusion mapped with soft shadows (§8)"),
           material="bricks", mesh="wall", params={**_BRICKS, "light_eye": (3.0, 3.0, -1.0), "height_scale": 0.04,
                                                   "height_bias": -0.04}, phase=0.0),
)
