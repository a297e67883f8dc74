// Normal mapping (techniques.md §5.5, §5.7): the tangent-space normal from a texture,
// decoded by common/normal_decode.glsl (8-bit or signed float, Y convention, scale).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/normal_decode.glsl"

void apply_normal_map(inout Surface s, ShadingFrame f)
{
    s.normal = sample_normal_map(s.uv);
}
#define STAGE_NORMAL apply_normal_map
