// Diffuse colour map: the texel is K_diff's (and K_amb's) colour (techniques.md §2).
// Reads the colour map (unit 0) at s.uv; writes s.albedo, whose alpha is the coverage.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

void apply_albedo_map(inout Surface s, ShadingFrame f)
{
    s.albedo = texture(color, s.uv);
}
#define STAGE_ALBEDO apply_albedo_map
