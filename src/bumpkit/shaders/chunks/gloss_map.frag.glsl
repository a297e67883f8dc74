// Gloss map, per pixel (docs/lecture/02-material-mapping.md, docs/lecture/04-per-pixel-shading.md): K_shi from the texel at s.uv (unit 3);
// under the glTF core, the roughness of that K_shi (common/pbr.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/gloss_map.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif

void apply_gloss_map(inout Surface s, ShadingFrame f)
{
    s.shininess = gloss_to_shininess(texture(gloss_map, s.uv).r);
#ifdef LIGHTING_PBR
    s.roughness = pbr_roughness_from_shininess(s.shininess);
#endif
}
#define STAGE_GLOSS apply_gloss_map
