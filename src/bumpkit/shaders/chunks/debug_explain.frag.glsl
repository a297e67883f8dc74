// Debug output for bumpkit explain (output=explain): instead of the shaded colour, one
// group of four values of what this very program computed at the fragment, chosen by
// the uniform explain_group, drawn into a float target (no clamping, no 8-bit rounding).
// bumpkit.explain draws once per group it needs; the table below is its list of groups
// (bumpkit.explain.groups reads the "case N: ... // name: four fields" lines, so keep one
// group per line). Tangent-space vectors are those the shading used (ShadingFrame); the
// eye-space frame is the one the vertex stage builds (common/tangent_space.glsl), or the
// interpolated mesh frame of the MikkTSpace path; march and shadow values come from the
// parallax chunks through chunks/explain_record.glsl (zero where a technique has none).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/normal_decode.glsl"
#include "common/tangent_space.glsl"
#include "chunks/explain_record.glsl"

#ifdef DEBUG_EXPLAIN
uniform int explain_group = 0;

// The eye-space tangent frame at the fragment: columns t, b, n (unit).
mat3 explain_eye_frame(ShadingFrame f)
{
#ifdef USE_VERTEX_TANGENT
    return mat3(normalize(f.tbn[0]), normalize(f.tbn[1]), normalize(f.tbn[2]));
#else
    return transpose(sphere_tangent_basis(normalize(normal_eye)));
#endif
}

vec4 output_explain(Surface s, ShadingFrame f, vec4 shaded)
{
    mat3 frame = explain_eye_frame(f);
    vec3 l_eye = normalize(light_eye);
    vec3 v_eye = normalize(-position_eye);
    vec4 texel = normal_map_texel(s.uv);
    float front = gl_FrontFacing ? 1.0 : 0.0;
    switch (explain_group) {
    case 0: return vec4(s.uv, tc);                                     // uv: u, v, polygon_u, polygon_v
    case 1: return shaded;                                             // shaded: r, g, b, a
    case 2: return vec4(f.l, s.light);                                 // light_ts: x, y, z, lit
    case 3: return vec4(f.h, s.shininess);                             // half_ts: x, y, z, shininess
    case 4: return vec4(f.view, s.specular_mask);                      // view_ts: x, y, z, specular_mask
    case 5: return vec4(s.normal, front);                              // normal_ts: x, y, z, front_facing
    case 6: return vec4(frame[0], tangent_eye.w);                      // tangent_eye: x, y, z, handedness
    case 7: return vec4(frame[1], 0.0);                                // bitangent_eye: x, y, z, -
    case 8: return vec4(frame[2], 0.0);                                // normal_eye: x, y, z, -
    case 9: return vec4(l_eye, 0.0);                                   // light_eye: x, y, z, -
    case 10: return vec4(v_eye, 0.0);                                  // view_eye: x, y, z, -
    case 11: return vec4(normalize(l_eye + v_eye), 0.0);               // half_eye: x, y, z, -
    case 12: return vec4(position_eye, 1.0);                           // position_eye: x, y, z, drawn
    case 13: return texel;                                             // normal_texel: r, g, b, a
    case 14: return vec4(decode_normal_texel(texel), normal_scale);    // normal_decoded: x, y, z, normal_scale
    case 15: return s.albedo;                                          // albedo: r, g, b, a
    case 16: return s.specular;                                        // specular_color: r, g, b, a
    case 17: return vec4(float(explain_march_samples), float(explain_shadow_samples), explain_march_hit.w, explain_march_fade);  // march: samples, shadow_samples, lod, fade
    case 18: return explain_march_ray;                                 // march_ray: du_de, dv_de, step, layers
    case 19: return explain_march_hit;                                 // march_hit: u, v, elevation, lod
    case 20: return explain_march_at;                                  // march_sample: u, v, ray, surface
    case 21: return vec4(explain_march_kind, float(explain_march_samples), 0.0, 0.0);  // march_sample_kind: kind, samples, -, -
    case 22: return explain_shadow_ray;                                // shadow_ray: du_dd, dv_dd, run_per_rise, rise_step
    case 23: return explain_shadow_light;                              // shadow_light: theta, radius, horizon, start
    case 24: return explain_shadow_at;                                 // shadow_sample: u, v, ray, surface
    }
    return vec4(0.0);
}
#define STAGE_OUTPUT output_explain
#endif
