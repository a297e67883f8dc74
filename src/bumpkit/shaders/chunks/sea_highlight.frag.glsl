// ggsample09's highlight rule: specular only where the filtered height is exactly 0
// (the seas), step(height, 0). The height is the normal map's alpha (docs/lecture/10-ggsample09.md).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

void apply_sea_highlight(inout Surface s, ShadingFrame f)
{
    s.specular_mask = step(texture(normal, s.uv).w, 0.0);
}
#define STAGE_HIGHLIGHT apply_sea_highlight
