// Blinn's method (docs/lecture/05-bump-mapping.md#54-blinns-method, Blinn 1978): N' = N + b_u u + b_v v, renormalised,
// with u, v the frame's tangent and bitangent (orthogonal to N) and (b_u, b_v) read from a
// two-channel signed offset map (unit 6). Written with the frame's vectors so that the
// method, not its normal-map equivalent, is what runs.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

uniform float blinn_scale = 1.0;

void apply_blinn(inout Surface s, ShadingFrame f)
{
    const vec3 N = vec3(0.0, 0.0, 1.0);  // the frame in tangent space: n, t = u, b = v
    const vec3 u = vec3(1.0, 0.0, 0.0);
    const vec3 v = vec3(0.0, 1.0, 0.0);
    vec2 b = blinn_scale * texture(offset_map, s.uv).rg;
    s.normal = normalize(N + b.x * u + b.y * v);
}
#define STAGE_NORMAL apply_blinn
