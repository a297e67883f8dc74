// Gloss map, per pixel (docs/lecture/02-material-mapping.md, docs/lecture/04-per-pixel-shading.md): K_shi from the texel at s.uv (unit 3).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/gloss_map.glsl"

void apply_gloss_map(inout Surface s, ShadingFrame f)
{
    s.shininess = gloss_to_shininess(texture(gloss_map, s.uv).r);
}
#define STAGE_GLOSS apply_gloss_map
