// Blinn-Phong, the lighting core every technique shares (techniques.md §1):
//   I_amb  = K_amb (x) L_amb
//   I_diff = max(N.L, 0) K_diff (x) L_diff
//   I_spec = max(N.H, 0)^K_shi K_spec (x) L_spec
// written term for term as ggsample09.frag does, so its frames are reproduced exactly.
#include "common/surface.glsl"

uniform vec4 lamb = vec4(0.2, 0.2, 0.2, 1.0);   // L_amb
uniform vec4 ldiff = vec4(1.0, 1.0, 1.0, 0.0);  // L_diff
uniform vec4 lspec = vec4(1.0, 1.0, 1.0, 0.0);  // L_spec
uniform vec4 kamb = vec4(0.6, 0.6, 0.6, 1.0);   // K_amb
uniform vec4 kdiff = vec4(0.6, 0.6, 0.6, 1.0);  // K_diff
uniform vec4 kspec = vec4(0.4, 0.4, 0.4, 1.0);  // K_spec
uniform float kshi = 40.0;                      // K_shi

// nl, nh: unit light and half vectors in the same space as s.normal (tangent space).
vec4 shade_blinn_phong(Surface s, vec3 nl, vec3 nh)
{
    vec3 nn = s.normal;
    vec4 iamb = kamb * lamb;
    vec4 idiff = max(dot(nn, nl), 0.0) * kdiff * ldiff;
    vec4 ispec = pow(max(dot(nn, nh), 0.0), kshi) * (kspec * s.specular) * lspec;
    return s.albedo * (iamb + idiff) + s.specular_mask * ispec;
}
