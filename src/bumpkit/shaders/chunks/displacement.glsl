// Displacement mapping (docs/lecture/09-displacement-mapping.md): the geometry itself moves along its normal by
// the height map, so silhouettes and occlusion are real (bump mapping changes only the
// shading normal):
//   p' = p + normalize(n) * (displacement_scale * h(uv) + displacement_bias)
// in object-space units (a sphere of radius 1 with scale 0.1 grows to 1.1 where h = 1).
// The height is read from mip level 0 with textureLod (there are no derivatives in the
// vertex and tessellation stages); shared vertices read the same texel, so shared edges
// stay closed. Used by the tessellation program (programs/displacement.*.glsl) and the
// vertex-stage fallback (chunks/displacement_vertex.vert.glsl).
#include "common/samplers.glsl"

uniform float displacement_scale = 0.1;
uniform float displacement_bias = 0.0;

vec3 displaced_position(vec3 p, vec3 n, vec2 uv)
{
    float e = displacement_scale * textureLod(height_map, uv, 0.0).r + displacement_bias;
    return p + normalize(n) * e;
}
