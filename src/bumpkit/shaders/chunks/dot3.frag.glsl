// Dot3 bump mapping, fixed-function style (techniques.md §5.6). The tangent-space light
// vector arrives interpolated and NOT normalised (f.light_raw); a normalisation cube map
// (unit 7: each texel holds the unit vector pointing at it) turns it into a unit vector
// by a lookup, as texture-combiner hardware did; N comes from the normal map; the two are
// combined by one dot product. Diffuse only, like the combiners: no normalize() of L here.
// DOT3_ALU replaces the cube lookup by normalize(), the shader-era path, for comparison;
// NORMAL_MAP_FLIP_Y reads a map whose +Y points down the image (see normal_map.frag.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

vec4 shade_dot3(Surface s, ShadingFrame f)
{
    vec3 n = texture(normal, s.uv).xyz * 2.0 - 1.0;
#ifdef NORMAL_MAP_FLIP_Y
    n.y = -n.y;
#endif
#ifdef DOT3_ALU
    vec3 light = normalize(f.light_raw);
#else
    vec3 light = texture(normalize_cube, f.light_raw).xyz;
#endif
    float ndotl = max(dot(n, light), 0.0);
    return s.albedo * (ambient_term + ndotl * diffuse_factor);
}
#define STAGE_SHADE shade_dot3
