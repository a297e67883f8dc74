// Dot3 bump mapping, fixed-function style (docs/lecture/05-bump-mapping.md#56-dot3-bump-mapping). The tangent-space light
// vector arrives interpolated and NOT normalised (f.light_raw); a normalisation cube map
// (unit 7: each texel holds the unit vector pointing at it) turns it into a unit vector
// by a lookup, as texture-combiner hardware did; N comes from the normal map; the two are
// combined by one dot product. Diffuse only, like the combiners: no normalize() of L here.
// DOT3_ALU replaces the cube lookup by normalize(), the shader-era path, for comparison.
// N is decoded as every normal map is (common/normal_decode.glsl: formats, Y convention).
// LIGHTING_PBR: the glTF core's diffuse lobe, c_diff E n.l / pi, instead of Blinn-Phong's,
// and the environment's diffuse light c_diff E_env(n) / pi in place of the ambient term.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/normal_decode.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif

vec4 shade_dot3(Surface s, ShadingFrame f)
{
    vec3 n = sample_normal_map(s.uv);
#ifdef DOT3_ALU
    vec3 light = normalize(f.light_raw);
#else
    vec3 light = texture(normalize_cube, f.light_raw).xyz;
#endif
    float ndotl = max(dot(n, light), 0.0);
#ifdef LIGHTING_PBR
    // the glTF core's Lambert share with the looked-up light: diffuse only, as Dot3 is
    vec3 color = pbr_lambert(pbr_diffuse_color(s), ndotl);
#ifdef ENVIRONMENT_LIGHT
    color += pbr_diffuse_color(s) * environment_irradiance(eye_to_world * normalize(tangent_to_eye(f) * n));
#endif
    return vec4(color, s.albedo.a);
#else
    return s.albedo * (ambient_term + ndotl * diffuse_factor);
#endif
}
#define STAGE_SHADE shade_dot3
