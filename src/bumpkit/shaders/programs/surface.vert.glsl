#version 410 core
// Vertex stage of bumpkit's surface programs. The interface is ggsample09's:
// attributes pv, nv, tv; uniforms mw (model-view), mc (projection * model-view),
// mg (normal matrix). As the lecture's shader does (§5.7), it builds the tangent basis
// (t b n)^T and outputs the light, half and view vectors in tangent space, so the
// normal itself need not be sent. Eye-space position and frame go out as well, for the
// chunks that need them (per-vertex Gouraud shading, MikkTSpace per-pixel frames).
#include "common/tangent_space.glsl"
#include "common/material.glsl"

uniform mat4 mw;
uniform mat4 mc;
uniform mat4 mg;

layout (location = 0) in vec4 pv;
layout (location = 1) in vec4 nv;
layout (location = 2) in vec2 tv;
#ifdef USE_VERTEX_TANGENT
layout (location = 3) in vec4 tangent;
#endif

out vec3 l;             // tangent-space light vector (unit at the vertex)
out vec3 h;             // tangent-space half vector
out vec3 view_ts;       // tangent-space vector from the surface to the eye (unit at the vertex)
out vec3 light_ts_raw;  // tangent-space light vector, not normalised (Dot3's cube-map lookup)
out vec2 tc;
out vec3 position_eye;
out vec3 normal_eye;
out vec4 tangent_eye;   // xyz tangent, w handedness (zero without mesh tangents)
#pragma bumpkit chunks

void main()
{
    vec4 position = pv;
#ifdef STAGE_POSITION
    position = STAGE_POSITION(pv, nv, tv);  // displacement: move the vertex by the height map (§9)
#endif
    vec3 n = normalize((mg * nv).xyz);
#ifdef USE_VERTEX_TANGENT
    tangent_eye = vec4(mat3(mw) * tangent.xyz, tangent.w);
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
    view_ts = v;
    tc = tv;
    position_eye = p.xyz / p.w;
    normal_eye = n;
#ifdef STAGE_VERTEX
    STAGE_VERTEX(l, h, tv);  // per-vertex work of a technique (Gouraud's intensities, §2)
#endif
    gl_Position = mc * position;
}
