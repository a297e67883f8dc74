#version 410 core
// Vertex stage of bumpkit's surface programs. The interface is ggsample09's:
// attributes pv, nv, tv; uniforms mw (model-view), mc (projection * model-view),
// mg (normal matrix). Outputs the tangent-space light and half vectors (§5.7), so the
// normal itself is not sent to the fragment stage.
#include "common/tangent_space.glsl"

uniform mat4 mw;
uniform mat4 mc;
uniform mat4 mg;
uniform vec3 light_eye = vec3(4.0, 5.0, 6.0);  // directional light, eye space

layout (location = 0) in vec4 pv;
layout (location = 1) in vec4 nv;
layout (location = 2) in vec2 tv;

out vec3 l;   // tangent-space light vector
out vec3 h;   // tangent-space half vector
out vec2 tc;

void main()
{
    vec3 n = normalize((mg * nv).xyz);
    mat3 m = sphere_tangent_basis(n);
    vec4 p = mw * pv;
    vec3 v = -m * normalize(p.xyz / p.w);
    l = normalize(m * light_eye);
    h = normalize(l + v);
    tc = tv;
    gl_Position = mc * pv;
}
