// Normal mapping (docs/lecture/05-bump-mapping.md#55-normal-maps, docs/lecture/05-bump-mapping.md#57-normal-mapping-in-shaders): the tangent-space normal from a texture,
// decoded by common/normal_decode.glsl (8-bit or signed float, Y convention, scale).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/normal_decode.glsl"

void apply_normal_map(inout Surface s, ShadingFrame f)
{
    s.normal = sample_normal_map(s.uv);
}
#define STAGE_NORMAL apply_normal_map
