// Diffuse colour map: the texel is K_diff (and K_amb) (techniques.md §2).
// Reads the colour map (unit 0) at s.uv, writes s.albedo.
#include "common/surface.glsl"
#include "common/samplers.glsl"

void apply_albedo_map(inout Surface s)
{
    s.albedo = texture(color, s.uv);
}
