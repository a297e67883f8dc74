"""The homework program's two techniques (docs/lecture/10-ggsample09.md)."""

from bumpkit.techniques.chunks import ALBEDO, NORMAL_MAP, Chunk
from bumpkit.techniques.classic_bump import TEXTURE_SCALE_LIMIT
from bumpkit.techniques.model import Parameter, Preset, Technique
from bumpkit.techniques.outputs import EXPLAIN, EXPLAIN_CHUNK, output_choice
from bumpkit.i18n import N_

NORMAL_SCALE = Parameter("normal_scale", 1.0, -TEXTURE_SCALE_LIMIT, TEXTURE_SCALE_LIMIT,
                         "scales the normal map's x and y before renormalising; negative: the relief inside out")
OUTPUT = output_choice(EXPLAIN)
SEA_HIGHLIGHT = Chunk("chunks/sea_highlight.frag.glsl", "STAGE_HIGHLIGHT", ("normal",))  # the height in its alpha

TECHNIQUES = (
    Technique(
        name="ggsample09",
        title=N_("ggsample09 as shipped"),
        section="§10",
        summary="the homework program before the homework: per-pixel Blinn-Phong with a flat normal, highlights only where the height is 0",
        chunks=(ALBEDO, SEA_HIGHLIGHT, EXPLAIN_CHUNK),
        parameters=(OUTPUT,),
        material_normal_map="ggsample09",
    ),
    Technique(
        name="ggsample09-bump",
        title=N_("ggsample09 with bump mapping (the homework answer)"),
        section="§5.5, §5.7, §10",
        summary="the tangent-space normal from the normal map made from the height map (nz = 10), highlights only where the height is 0",
        chunks=(ALBEDO, SEA_HIGHLIGHT, NORMAL_MAP, EXPLAIN_CHUNK),
        parameters=(NORMAL_SCALE, OUTPUT),
        material_normal_map="ggsample09",  # the original's map, quirk included (docs/conventions.md#the-ggsample09-exception)
    ),
)

PRESETS = (
    Preset("ggsample09", "ggsample09", N_("the homework program as shipped: textured planet, flat normal, highlights on the seas")),
    Preset("ggsample09-bump", "ggsample09-bump", N_("the homework answer: the planet bump-mapped from its height map (nz = 10)"),
           compare_with="ggsample09"),
)
