// What every stage before the fragment stage hands to common/shading_frame.glsl: the
// tangent-space light, half and view vectors (§5.7) and the eye-space frame. Written once
// here for the vertex stage (programs/surface.vert.glsl) and tessellation evaluation
// (programs/displacement.tese.glsl).
#include "common/tangent_space.glsl"
#include "common/material.glsl"

uniform mat4 mw;
uniform mat4 mc;
uniform mat4 mg;

out vec3 l;             // tangent-space light vector (unit at the vertex)
out vec3 h;             // tangent-space half vector
out vec3 view_ts;       // tangent-space vector from the surface to the eye (unit at the vertex;
                        // with mesh tangents and TANGENT_SPACE_SHADING the vector itself, exact
                        // when interpolated across a flat triangle)
out vec3 light_ts_raw;  // tangent-space light vector, not normalised (Dot3's cube-map lookup)
out vec2 tc;
out vec3 position_eye;
out vec3 normal_eye;
out vec4 tangent_eye;   // xyz tangent, w handedness (zero without mesh tangents)
#ifdef USE_VERTEX_COLOR
out vec4 surface_color; // the vertex colour, written by the stage itself (chunks/albedo_map.frag.glsl reads it)
#endif

// n: the eye-space unit normal; object_tangent: xyz tangent + w sign in object space
// (ignored without USE_VERTEX_TANGENT, where the lecture's sphere formula is used).
void write_surface_outputs(vec4 position, vec3 n, vec4 object_tangent, vec2 uv)
{
#ifdef USE_VERTEX_TANGENT
    tangent_eye = vec4(mat3(mw) * object_tangent.xyz, object_tangent.w);
    mat3 m = mesh_tangent_basis(n, tangent_eye);
#else
    tangent_eye = vec4(0.0);
    mat3 m = sphere_tangent_basis(n);
#endif
    vec4 p = mw * position;
    vec3 v = -m * normalize(p.xyz / p.w);
    light_ts_raw = m * light_eye;
    l = normalize(m * light_eye);
    h = normalize(l + v);
#if defined(TANGENT_SPACE_SHADING) && defined(USE_VERTEX_TANGENT)
    view_ts = -m * (p.xyz / p.w);
#else
    view_ts = v;
#endif
    tc = uv;
    position_eye = p.xyz / p.w;
    normal_eye = n;
    gl_Position = mc * position;
}
