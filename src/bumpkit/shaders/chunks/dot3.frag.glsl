// Dot3 bump mapping, fixed-function style (docs/lecture/05-bump-mapping.md#56-dot3-bump-mapping). The tangent-space light
// vector arrives interpolated and NOT normalised (f.light_raw); a normalisation cube map
// (unit 7: each texel holds the unit vector pointing at it) turns it into a unit vector
// by a lookup, as texture-combiner hardware did; N comes from the normal map; the two are
// combined by one dot product. Diffuse only, like the combiners: no normalize() of L here.
// DOT3_ALU replaces the cube lookup by normalize(), the shader-era path, for comparison.
// N is decoded as every normal map is (common/normal_decode.glsl: formats, Y convention).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/normal_decode.glsl"

vec4 shade_dot3(Surface s, ShadingFrame f)
{
    vec3 n = sample_normal_map(s.uv);
#ifdef DOT3_ALU
    vec3 light = normalize(f.light_raw);
#else
    vec3 light = texture(normalize_cube, f.light_raw).xyz;
#endif
    float ndotl = max(dot(n, light), 0.0);
    return s.albedo * (ambient_term + ndotl * diffuse_factor);
}
#define STAGE_SHADE shade_dot3
